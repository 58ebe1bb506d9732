// SPDX-License-Identifier: GPL-3.0-or-later
// Safe file input and output (see file.hpp). The interrupt clean-up runs in a
// signal handler, so it uses only async-signal-safe calls (open, getdents64,
// unlinkat, rmdir, kill) on paths copied into fixed slots beforehand.
#include <glassgrind/geometry/file.hpp>

#include <fmt/format.h>

#include <atomic>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <mutex>
#include <optional>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace glassgrind {

namespace fs = std::filesystem;

namespace {

/// Bytes of an existing output searched for its marker.
constexpr std::size_t marker_window_bytes = 4096;
/// Registered clean-up paths at once: each writer thread's temporary file
/// and each staging folder.
constexpr int max_cleanup_slots = 64;
/// Registered child processes at once (check's scenario runs).
constexpr int max_child_slots = 64;
/// Passes over a staging folder in the signal handler (entries removed while
/// reading may be skipped by one pass).
constexpr int max_folder_passes = 4;

std::string errno_text(int e) { return std::strerror(e); }

/// The process's umask, read once at start-up (reading it means setting it).
const mode_t process_umask = [] {
  const mode_t m = ::umask(022);
  ::umask(m);
  return m;
}();

void refuse_nul(const fs::path& path) {
  if (path.native().find('\0') != std::string::npos)
    throw Error(fmt::format("the file name '{}' holds a NUL character", path.native().c_str()));
  if (path.empty()) throw Error("an empty file name was given");
}

std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

/// A file descriptor closed on scope exit.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

void write_all(int fd, std::string_view content, const fs::path& path) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void write_special(const fs::path& path, const struct stat& st, std::string_view content) {
  // a FIFO opened without a reader would block forever: ask without blocking
  const int flags = O_WRONLY | O_CLOEXEC | (S_ISFIFO(st.st_mode) ? O_NONBLOCK : 0);
  Fd fd(::open(path.c_str(), flags));
  if (fd.fd < 0) {
    if (errno == ENXIO) throw Error(fmt::format("cannot write {}: it is a FIFO that nobody reads", path.string()));
    throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
  }
  if (S_ISFIFO(st.st_mode)) ::fcntl(fd.fd, F_SETFL, ::fcntl(fd.fd, F_GETFL) & ~O_NONBLOCK);
  write_all(fd.fd, content, path);
  if (::close(fd.fd) != 0) {
    fd.fd = -1;
    throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
  }
  fd.fd = -1;
}

struct CleanupSlot {
  std::atomic<int> state{0};  ///< 0 free, 1 being filled, 2 active
  bool folder = false;
  char path[PATH_MAX] = {};
};
CleanupSlot cleanup_slots[max_cleanup_slots];
/// Threads inside a DeferSignals: creating an output not yet registered.
std::atomic<int> outputs_being_created{0};
/// Set by the handler on entry: from then on no output is created.
std::atomic<bool> interrupted{false};
/// How long the handler waits for them: 1000 × 1 ms at most (a creation is
/// one system call and a registration; a second means the thread is stuck).
constexpr int max_creation_waits = 1000;
constexpr long creation_wait_ns = 1'000'000;
std::atomic<int> child_slots[max_child_slots];

/// Empties a folder one level deep and removes it (async-signal-safe).
void remove_flat_folder(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    alignas(struct dirent64) char buf[4096];
    for (int pass = 0; pass < max_folder_passes; ++pass) {
      ::lseek(fd, 0, SEEK_SET);
      bool removed = false;
      for (;;) {
        const ssize_t n = ::getdents64(fd, buf, sizeof buf);
        if (n <= 0) break;
        for (ssize_t off = 0; off < n;) {
          const auto* d = reinterpret_cast<const struct dirent64*>(buf + off);
          off += d->d_reclen;
          const char* name = d->d_name;
          if (name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0))) continue;
          if (::unlinkat(fd, name, 0) == 0) removed = true;
        }
      }
      if (!removed) break;
    }
    ::close(fd);
  }
  ::rmdir(path);
}

extern "C" void on_interrupt(int sig) {
  // Another thread may be between creating an output and registering it
  // (DeferSignals keeps the signal from that thread itself): wait for it, a
  // bounded time, so that its output is registered and removed below.
  // interrupted and outputs_being_created are sequentially consistent, so
  // either that thread sees interrupted and stops, or this one sees it.
  interrupted.store(true);
  for (int i = 0; i < max_creation_waits && outputs_being_created.load() > 0; ++i) {
    const struct timespec pause {0, creation_wait_ns};
    ::nanosleep(&pause, nullptr);
  }
  for (auto& c : child_slots)
    if (const int pid = c.load(std::memory_order_acquire); pid > 0) ::kill(pid, SIGTERM);
  for (auto& s : cleanup_slots) {
    if (s.state.load(std::memory_order_acquire) != 2) continue;
    if (s.folder) remove_flat_folder(s.path);
    else ::unlink(s.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

/// Installs the handler once, for the signals whose action is the default
/// (a SIGHUP ignored under nohup stays ignored).
void install_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = on_interrupt;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

}  // namespace

namespace {
/// The signals on_interrupt handles.
sigset_t handled_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, sig);
  return set;
}
}  // namespace

DeferSignals::DeferSignals() {
  const sigset_t set = handled_signals();
  ::pthread_sigmask(SIG_BLOCK, &set, &previous_);
  outputs_being_created.fetch_add(1);
  if (interrupted.load()) {
    // the handler has begun in another thread and will end the process: no
    // new output may appear after its sweep
    outputs_being_created.fetch_sub(1);
    for (;;) ::pause();
  }
}

DeferSignals::~DeferSignals() {
  outputs_being_created.fetch_sub(1);
  ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

InterruptCleanup::InterruptCleanup(const fs::path& path, bool folder) : slot_(-1) {
  install_handler();
  const std::string abs = fs::absolute(path).string();
  if (abs.size() >= PATH_MAX) throw Error(fmt::format("the path {} is too long", abs));
  for (int i = 0; i < max_cleanup_slots; ++i) {
    int expected = 0;
    if (!cleanup_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(cleanup_slots[i].path, abs.c_str(), abs.size() + 1);
    cleanup_slots[i].folder = folder;
    cleanup_slots[i].state.store(2, std::memory_order_release);
    slot_ = i;
    return;
  }
  throw Error(fmt::format("too many outputs are being written at once (at most {})", max_cleanup_slots));
}

InterruptCleanup::~InterruptCleanup() {
  if (slot_ >= 0) cleanup_slots[slot_].state.store(0, std::memory_order_release);
}

InterruptChild::InterruptChild(int pid) : slot_(-1) {
  install_handler();
  for (int i = 0; i < max_child_slots; ++i) {
    int expected = 0;
    if (child_slots[i].compare_exchange_strong(expected, pid)) {
      slot_ = i;
      return;
    }
  }
  throw Error(fmt::format("too many child processes at once (at most {})", max_child_slots));
}

InterruptChild::~InterruptChild() {
  if (slot_ >= 0) child_slots[slot_].store(0, std::memory_order_release);
}

std::string read_file(const fs::path& path, std::uintmax_t max_bytes, std::string_view what) {
  refuse_nul(path);
  const SourceLocation at{path.string(), 0, 0};
  auto fail = [&](const std::string& why) { return Error(fmt::format("cannot open {}: {}", what, why), at); };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.fd < 0) throw fail(errno_text(errno));
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0) throw fail(errno_text(errno));
  if (S_ISDIR(st.st_mode)) throw fail("it is a directory");
  if (!S_ISREG(st.st_mode)) throw fail(fmt::format("it is {}; inputs must be regular files", kind_of(st.st_mode)));
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw fail(fmt::format("it is {} bytes, more than the {} bytes an input may have", st.st_size, max_bytes));
  ::fcntl(fd.fd, F_SETFL, ::fcntl(fd.fd, F_GETFL) & ~O_NONBLOCK);
  std::string out;
  // one byte more than the file holds, so the read that finds its end needs
  // no reallocation (a copy of the whole file)
  out.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t have = 0;
  for (;;) {
    if (have == out.size()) {  // the file has grown since fstat
      if (out.size() > max_bytes) throw fail(fmt::format("it grew beyond the {} bytes an input may have", max_bytes));
      out.resize(std::max<std::size_t>(2 * out.size(), 4096));
    }
    const ssize_t n = ::read(fd.fd, out.data() + have, out.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("cannot read {}: {}", what, errno_text(errno)), at);
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  out.resize(have);
  return out;
}

bool file_starts_with_marker(const fs::path& path, std::string_view marker) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  struct stat st {};
  if (fd.fd < 0 || ::fstat(fd.fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  std::string head(marker_window_bytes, '\0');
  std::size_t have = 0;
  while (have < head.size()) {
    const ssize_t n = ::read(fd.fd, head.data() + have, head.size() - have);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    have += static_cast<std::size_t>(n);
  }
  head.resize(have);
  return !marker.empty() && head.find(marker) != std::string::npos;
}

void write_file_atomic(const fs::path& path, std::string_view content, const Replaceable& replaceable) {
  refuse_nul(path);
  fs::path target = path;
  mode_t mode = 0666 & ~process_umask;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {  // follows links
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return write_special(path, st, content);
    if (!S_ISREG(st.st_mode))
      throw Error(fmt::format("refusing to write {}: it is {}", path.string(), kind_of(st.st_mode)));
    std::error_code ec;
    target = fs::canonical(path, ec);  // a link's target is replaced, not the link
    if (ec) throw Error(fmt::format("cannot resolve {}: {}", path.string(), ec.message()));
    if (!replaceable.any_regular_file &&
        (replaceable.marker.empty() || !file_starts_with_marker(target, replaceable.marker)))
      throw Error(fmt::format("refusing to replace {}: it exists and is not a {} that glassgrind wrote "
                              "(remove it or choose another name)",
                              path.string(), replaceable.what));
    mode = st.st_mode & 07777;
  } else if (errno != ENOENT) {
    throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
  } else if (struct stat lst {}; ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    throw Error(fmt::format("refusing to write {}: it is a link to a missing file", path.string()));
  }

  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::path tmp_name = dir / target.filename();
  tmp_name += ".tmp-XXXXXX";
  std::string tmpl = tmp_name.string();
  std::optional<DeferSignals> deferred(std::in_place);  // no signal between mkstemp and the registration
  Fd fd(::mkstemp(tmpl.data()));
  if (fd.fd < 0)
    throw Error(fmt::format("cannot create a temporary file in {}: {}", dir.string(), errno_text(errno)));
  std::optional<InterruptCleanup> cleanup;
  try {
    cleanup.emplace(tmpl, false);
    deferred.reset();
    write_all(fd.fd, content, path);
    if (::fchmod(fd.fd, mode) != 0 || ::fsync(fd.fd) != 0)
      throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
    const int closed = ::close(fd.fd);
    fd.fd = -1;
    if (closed != 0) throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text(errno)));
    if (::rename(tmpl.c_str(), target.c_str()) != 0)
      throw Error(fmt::format("cannot move the new {} into place: {}", path.string(), errno_text(errno)));
  } catch (...) {
    ::unlink(tmpl.c_str());
    throw;
  }
  // the rename itself is durable once the folder is flushed
  if (Fd d(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)); d.fd >= 0) ::fsync(d.fd);
}

}  // namespace glassgrind
