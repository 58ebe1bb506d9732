// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The scratch folders of the report and discovery fuzz targets (and of the
// test that replays their inputs): emptying one, writing a file into it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace glassgrind::fuzz::detail {

namespace fs = std::filesystem;

/// Empties dir (and creates it if needed), first making every real folder
/// below it (and dir itself) accessible again, in case a script chmodded one.
inline void clear_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  ::chmod(dir.c_str(), 0700);
  std::vector<fs::path> stack{dir};
  while (!stack.empty()) {
    const fs::path d = stack.back();
    stack.pop_back();
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path p = it->path();
      if (fs::symlink_status(p, ec).type() == fs::file_type::directory) {
        ::chmod(p.c_str(), 0700);
        stack.push_back(p);
      }
    }
    ec.clear();
  }
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    fs::remove_all(it->path(), ec2);
  }
}

/// Writes a regular file (never through a link, never over an existing entry).
inline void write_new_file(const fs::path& p, std::string_view content) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

inline std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

[[noreturn]] inline void inconsistent(const std::string& what) { throw std::logic_error("fuzz check: " + what); }

}  // namespace glassgrind::fuzz::detail
