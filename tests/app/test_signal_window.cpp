// SPDX-License-Identifier: GPL-3.0-or-later
// A signal at any moment leaves no staging folder and no temporary file
// behind, even when it lands between an output's creation and its
// registration for cleanup, and in whichever thread the kernel delivers it.
#include <glassgrind/app/files.hpp>
#include <glassgrind/geometry/file.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace glassgrind;

namespace {

/// In a child: threads that create and drop staging folders and atomic files
/// as fast as they can, until the parent's signal ends the child.
[[noreturn]] void churn(const fs::path& dir) {
  // Catch2's own handlers came with the fork (the signals are held back
  // until they are gone); the program's take their place only over the
  // default action, as in the glassgrind binary
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGABRT}) std::signal(sig, SIG_DFL);
  const sigset_t none = [] {
    sigset_t set;
    sigemptyset(&set);
    return set;
  }();
  ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([dir, t] {
      const app::FolderKind kind{"scratch folder", [](const fs::path&) { return true; }};
      for (long i = 0;; ++i) {
        if (t == 0) {
          app::StagedDir staged(dir / "out", kind);  // dropped: removed without commit
        } else {
          write_file_atomic(dir / fmt::format("file-{}.txt", t), "x");
        }
      }
    });
  for (auto& th : threads) th.join();
  std::_Exit(0);
}

std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp-") != std::string::npos) names.push_back(n);
  }
  return names;
}

}  // namespace

TEST_CASE("a signal between an output's creation and its registration leaves nothing behind",
          "[app][files][signals]") {
  const fs::path dir = fs::temp_directory_path() / fmt::format("glassgrind-signal-window-{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 rng(20261216);
  std::uniform_int_distribution<int> delay_us(200, 3000);
  int ended_by_signal = 0;
  for (int round = 0; round < 60; ++round) {
    sigset_t held, previous;
    sigemptyset(&held);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&held, sig);
    ::pthread_sigmask(SIG_BLOCK, &held, &previous);
    const pid_t pid = ::fork();
    if (pid == 0) churn(dir);
    ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    REQUIRE(pid >= 0);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(pid, round % 2 ? SIGTERM : SIGINT);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    if (WIFSIGNALED(status)) ++ended_by_signal;
    INFO("round " << round << ", status " << status);
    CHECK(leftovers(dir) == std::vector<std::string>{});
  }
  CHECK(ended_by_signal == 60);
  fs::remove_all(dir);
}
