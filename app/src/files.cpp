// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {

std::string errno_text() { return std::strerror(errno); }

/// absolute and normal, links resolved where the path exists
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

bool is_prefix(const fs::path& a, const fs::path& b) {  // a holds b, or is b
  const auto [i, j] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  return i == a.end();
}

/// <name>.tmp-<pid> of a process that no longer runs, holding files only.
bool is_stale_staging(const fs::directory_entry& e, const std::string& prefix) {
  const std::string n = e.path().filename().string();
  if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string digits = n.substr(prefix.size());
  if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  std::error_code ec;
  if (!e.is_directory(ec) || e.is_symlink(ec)) return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) return false;
  for (const auto& f : fs::directory_iterator(e.path(), ec))
    if (!f.is_regular_file(ec) || f.is_symlink(ec)) return false;
  return !ec;
}

}  // namespace

void refuse_to_overwrite(const fs::path& output, const std::vector<fs::path>& inputs) {
  if (output.empty()) throw Error("an output needs a name: an empty one was given");
  const fs::path out = resolved(output);
  for (const fs::path& in : inputs) {
    std::error_code ec;
    const bool same_file = fs::exists(output, ec) && fs::exists(in, ec) && fs::equivalent(output, in, ec);
    if (same_file || is_prefix(out, resolved(in)))
      throw Error(fmt::format("refusing to write {}: it would overwrite the input {}", output.string(),
                              in.string()));
  }
}

void check_replaceable_folder(const fs::path& dir, const FolderKind& kind) {
  if (dir.empty()) throw Error(fmt::format("the {} needs a name: an empty path was given", kind.what));
  if (dir.native().find('\0') != std::string::npos)
    throw Error(fmt::format("the {} name holds a NUL character", kind.what));
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw Error(fmt::format("refusing to write the {} {}: it exists and is not a folder", kind.what, dir.string()));
  const fs::path final_dir = resolved(dir);
  if (is_prefix(final_dir, resolved(fs::current_path(ec))))
    throw Error(fmt::format("refusing to replace {}: it is the current folder or holds it", dir.string()));
  if (fs::is_empty(dir, ec) || kind.is_own(final_dir)) return;
  throw Error(fmt::format("refusing to replace {}: it is not empty and is not a {} (choose a new or empty "
                          "folder, or remove it yourself)",
                          dir.string(), kind.what));
}

StagedDir::StagedDir(fs::path final_dir, FolderKind kind) : kind_(std::move(kind)) {
  check_replaceable_folder(final_dir, kind_);
  final_ = resolved(final_dir);  // a link to a folder: its target is replaced
  if (final_.filename().empty()) final_ = final_.parent_path();
  const fs::path parent = final_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error(fmt::format("cannot create the folder {}: {}", parent.string(), ec.message()));
  const std::string prefix = final_.filename().string() + ".tmp-";
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (is_stale_staging(e, prefix)) fs::remove_all(e.path(), ec);
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);  // our own, from an earlier attempt in this process
  // no signal between the folder's creation and its registration for cleanup
  const DeferSignals deferred;
  if (::mkdir(staging_.c_str(), 0777) != 0)
    throw Error(fmt::format("cannot create the {} {}: {}", kind_.what, staging_.string(), errno_text()));
  cleanup_.emplace(staging_, true);
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::commit() {
  check_replaceable_folder(final_, kind_);
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      throw Error(fmt::format("cannot move the new {} into {}: {}", kind_.what, final_.string(), errno_text()));
    // staging_ now holds the previous output, checked above to be ours
    fs::remove_all(staging_, ec);
  } else if (::rename(staging_.c_str(), final_.c_str()) != 0) {
    throw Error(fmt::format("cannot move the new {} into {}: {}", kind_.what, final_.string(), errno_text()));
  }
  committed_ = true;
  cleanup_.reset();
}

}  // namespace glassgrind::app
