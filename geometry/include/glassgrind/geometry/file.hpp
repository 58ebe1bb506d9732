// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Reading inputs and writing outputs safely: the one implementation every
// module uses. Inputs must be regular files of bounded size (a FIFO, a device
// or /dev/zero is refused before it is read). Outputs are written to a
// temporary name and renamed into place, never over a file that is not the
// output's own, never replacing a link or a special file by a regular one;
// temporaries are removed if the process is interrupted (SIGINT, SIGTERM,
// SIGHUP, SIGQUIT).
#include <glassgrind/geometry/error.hpp>

#include <cstdint>
#include <signal.h>  // sigset_t (POSIX)
#include <filesystem>
#include <string>
#include <string_view>

namespace glassgrind {

/// The largest input file read by default (bytes): part programs, scenarios
/// and report files. A 3 m panel with 100,000 moves is about 4 MiB of G-code.
inline constexpr std::uintmax_t max_input_file_bytes = std::uintmax_t{256} << 20;

/// Reads a whole regular file. Throws Error at the file ("F: cannot open
/// <what>: <why>") if it is missing, a folder, a FIFO, a device or socket,
/// larger than max_bytes, or unreadable.
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = max_input_file_bytes,
                      std::string_view what = "the file");

/// Which existing file an output may replace.
struct Replaceable {
  /// Text found in the first 4 KiB of every file of this kind that glassgrind
  /// writes (its own previous output). An existing regular file without it is
  /// refused. Empty: no existing regular file is replaced.
  std::string_view marker;
  /// What the output is, for messages ("wheel-centre program").
  std::string_view what = "output";
  /// Any existing regular file may be replaced: an input the user asked to
  /// rewrite in place (check --update).
  bool any_regular_file = false;
};

/// Writes content to path. A regular file (or a new one) is written to a
/// temporary file beside it, flushed to disk and renamed into place, keeping
/// the old file's permissions; a link is followed and its target replaced;
/// a character device or a FIFO with a reader is written directly; anything
/// else (a folder, a socket, a FIFO nobody reads) is refused. Throws Error if
/// the existing file is not replaceable or any step fails; the old file is
/// then left as it was and no temporary remains.
void write_file_atomic(const std::filesystem::path& path, std::string_view content,
                       const Replaceable& replaceable = {});

/// Whether the first 4 KiB of the regular file at path contain marker.
bool file_starts_with_marker(const std::filesystem::path& path, std::string_view marker);

/// Paths removed if the process is ended by a catchable signal: temporary
/// files and staging folders (a folder is emptied one level deep, then
/// removed). The registration lasts until the returned id is released.
class InterruptCleanup {
 public:
  /// Registers path; throws Error if the registry is full.
  explicit InterruptCleanup(const std::filesystem::path& path, bool folder);
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;
  ~InterruptCleanup();

 private:
  int slot_;
};

/// Holds back the catchable signals InterruptCleanup handles (SIGINT, SIGTERM,
/// SIGHUP, SIGQUIT) in this thread while it lives; one that arrives meanwhile
/// is delivered when it ends, and the handler, if another thread runs it,
/// waits (at most a second) until every DeferSignals has ended. Creating an
/// output and registering it for cleanup happen under one, or a signal
/// between the two would leave the output behind. Keep it that short.
class DeferSignals {
 public:
  DeferSignals();
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;
  ~DeferSignals();

 private:
  sigset_t previous_;
};

/// Registers a child process that is sent SIGTERM if this process is ended by
/// a catchable signal; released on destruction.
class InterruptChild {
 public:
  explicit InterruptChild(int pid);
  InterruptChild(const InterruptChild&) = delete;
  InterruptChild& operator=(const InterruptChild&) = delete;
  ~InterruptChild();

 private:
  int slot_;
};

}  // namespace glassgrind
