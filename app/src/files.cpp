// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::path tmp_name = dir;
  tmp_name /= path.filename();
  tmp_name += ".tmp-XXXXXX";
  std::string tmpl = tmp_name.string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw Error(fmt::format("cannot create a temporary file in {}: {}", dir.string(), errno_text()));
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errno_text();
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw Error(fmt::format("cannot write {}: {}", path.string(), why));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ::fchmod(fd, 0644);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    throw Error(fmt::format("cannot write {}: {}", path.string(), errno_text()));
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmpl.c_str());
    throw Error(fmt::format("cannot move the new {} into place: {}", path.string(), why));
  }
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(fmt::format("{} is a folder, not a file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open {}: {}", path.string(), errno_text()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(fmt::format("cannot read {}", path.string()));
  return ss.str();
}

void refuse_to_overwrite(const fs::path& output, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(output), ec);
  for (const fs::path& in : inputs) {
    const fs::path inp = fs::weakly_canonical(fs::absolute(in), ec);
    const auto [o, i] = std::mismatch(out.begin(), out.end(), inp.begin(), inp.end());
    if (o == out.end())
      throw Error(fmt::format("refusing to write {}: it would overwrite the input {}", output.string(),
                              in.string()));
  }
}

StagedDir::StagedDir(fs::path final_dir) : final_(std::move(final_dir)) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  staging_ = final_;
  staging_ += fmt::format(".tmp-{}", ::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (final_.has_parent_path()) fs::create_directories(final_.parent_path(), ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw Error(fmt::format("cannot create the report folder {}: {}", staging_.string(), ec.message()));
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!fs::is_directory(final_, ec))
      throw Error(fmt::format("{} exists and is not a folder", final_.string()));
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      throw Error(fmt::format("cannot move the new report into {}: {}", final_.string(), errno_text()));
    // staging_ now holds the previous report
    fs::remove_all(staging_, ec);
  } else if (::rename(staging_.c_str(), final_.c_str()) != 0) {
    throw Error(fmt::format("cannot move the new report into {}: {}", final_.string(), errno_text()));
  }
  committed_ = true;
}

}  // namespace glassgrind::app
