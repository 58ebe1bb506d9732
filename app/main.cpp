// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/cli.hpp>
#include <glassgrind/app/exit_codes.hpp>
#include <glassgrind/geometry/error.hpp>

#include <exception>
#include <iostream>
#include <new>

int main(int argc, char** argv) {
  using glassgrind::app::ExitCode;
  using glassgrind::app::exit_status;
  try {
    return glassgrind::app::run_cli(argc, argv);
  } catch (const glassgrind::Error& e) {
    std::cerr << "glassgrind: error: " << e.what() << "\n";
    return exit_status(ExitCode::bad_input);
  } catch (const std::bad_alloc&) {
    std::cerr << "glassgrind: error: out of memory\n";
    return exit_status(ExitCode::internal);
  } catch (const std::exception& e) {
    std::cerr << "glassgrind: internal error: " << e.what() << "\n";
    return exit_status(ExitCode::internal);
  }
}
