// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/cli.hpp>
#include <glassgrind/geometry/error.hpp>

#include <exception>
#include <iostream>
#include <new>

int main(int argc, char** argv) {
  try {
    return glassgrind::app::run_cli(argc, argv);
  } catch (const glassgrind::Error& e) {
    std::cerr << "glassgrind: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "glassgrind: error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "glassgrind: internal error: " << e.what() << "\n";
    return 3;
  }
}
