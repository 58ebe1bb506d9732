// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running the real `glassgrind` binary from a test: a scratch folder, the
// subprocess with a timeout, its exit, signal, stdout and stderr; optionally
// under a file-size limit (a full disk), as the unprivileged user nobody,
// or with something done to it while it runs (a signal).
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace glassgrind::test {

namespace fs = std::filesystem;

/// The binary under test; GLASSGRIND_TEST_BINARY overrides it (to show that a
/// test fails on an older build).
inline fs::path binary_path() {
  if (const char* b = std::getenv("GLASSGRIND_TEST_BINARY"); b && *b) return b;
#ifdef GLASSGRIND_BINARY
  return GLASSGRIND_BINARY;
#else
  // the build tree layout: <build>/tests/test_app and <build>/app/glassgrind
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() / "app" / "glassgrind";
#endif
}

/// A scratch folder for one test case (readable by everyone), removed at the end.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& tag = "cli") {
    static int counter = 0;
    dir = fs::temp_directory_path() / fmt::format("glassgrind-{}-{}-{}", tag, static_cast<long>(::getpid()), counter++);
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir, ec);
  }
  /// Writes a file below dir (making its folders) and returns its path.
  fs::path write(const std::string& rel, const std::string& content) const {
    const fs::path p = dir / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// How a run of the binary ended.
struct Outcome {
  bool timed_out = false;
  int signal = 0;      ///< the signal that ended it, 0 if it exited
  int exit_code = -1;  ///< its exit status, -1 if a signal ended it
  double seconds = 0.0;
  std::string out, err;
};

/// How to run it.
struct RunOptions {
  double timeout_s = 60.0;           ///< longest a run may take before it counts as a hang
  long file_size_limit_bytes = -1;   ///< RLIMIT_FSIZE (SIGXFSZ ignored: writes fail with EFBIG)
  bool as_nobody = false;            ///< drop to uid/gid 65534 when run as root
  fs::path stdin_file;               ///< its standard input (default: /dev/null)
  fs::path binary;                   ///< another copy of the binary (default: binary_path())
  /// Called with the child's pid once it runs (e.g. to send it a signal).
  std::function<void(pid_t)> while_running;
};

/// Runs the binary with args in cwd; stdout and stderr go to files in capture.
inline Outcome run_binary(const fs::path& cwd, const std::vector<std::string>& args, const fs::path& capture,
                          const RunOptions& o = {}) {
  std::vector<std::string> words{(o.binary.empty() ? binary_path() : o.binary).string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string out_file = (capture / "stdout").string(), err_file = (capture / "stderr").string();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: a signal sent to it reaches no test
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    const int in = ::open(o.stdin_file.empty() ? "/dev/null" : o.stdin_file.c_str(), O_RDONLY);
    if (out < 0 || err < 0 || in < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (o.file_size_limit_bytes >= 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit rl{static_cast<rlim_t>(o.file_size_limit_bytes), static_cast<rlim_t>(o.file_size_limit_bytes)};
      if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(126);
    }
    if (o.as_nobody && ::getuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Outcome r;
  REQUIRE(pid > 0);
  if (o.while_running) o.while_running(pid);
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > o.timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

}  // namespace glassgrind::test
