// SPDX-License-Identifier: GPL-3.0-or-later
// check's scenario discovery: every scenario.toml below the folders given, at
// any depth, in a sorted order that every shard of a run computes alike.
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/runner.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <sys/stat.h>
#include <utility>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {

using FileId = std::pair<dev_t, ino_t>;

/// The file a path names, following links; nothing if it cannot be stat'ed.
std::optional<FileId> identity(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return std::nullopt;
  return FileId{st.st_dev, st.st_ino};
}

/// A scenario.toml of any kind is there (a dangling link or a FIFO too), or
/// looking for one failed otherwise than "no such file": list it, and loading
/// it says what is wrong.
bool scenario_file_there(const fs::path& f) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(f, ec);
  if (ec) return ec != std::errc::no_such_file_or_directory;
  return fs::exists(st) && !fs::is_directory(fs::status(f, ec));
}

class Walk {
 public:
  explicit Walk(fs::path root) : root_(std::move(root)) {}

  std::vector<fs::path> run() {
    if (const auto id = identity(root_)) folders_.insert(*id);
    folder(root_, 0);
    // then what only links lead to: a folder reached both ways is listed by its real path
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const auto [sub, depth] = links_[i];
      enter(sub, depth);
    }
    std::sort(found_.begin(), found_.end());
    return std::move(found_);
  }

 private:
  void folder(const fs::path& dir, int depth) {
    if (depth > max_discovery_depth)
      throw Error(fmt::format("{}: folders nest more than {} deep below {}; give a folder nearer the scenarios",
                              dir.string(), max_discovery_depth, root_.string()));
    // every call takes an error_code: a link loop, a dangling link or an
    // unreadable folder is passed over, never thrown as a filesystem_error
    std::error_code ec;
    fs::directory_iterator it(dir, ec), end;
    if (ec) {  // unreadable: its own scenario.toml may still be reachable
      if (scenario_file_there(dir / "scenario.toml")) found_.push_back(dir / "scenario.toml");
      return;
    }
    std::vector<fs::path> subfolders, links;
    for (; !ec && it != end; it.increment(ec)) {
      const fs::path p = it->path();
      const std::string name = p.filename().string();
      std::error_code e;
      const bool is_dir = it->is_directory(e);  // follows links
      if (name == "scenario.toml" && !is_dir) {
        if (scenario_file_there(p)) found_.push_back(p);
      } else if (is_dir && !name.empty() && name[0] != '.') {
        (it->is_symlink(e) ? links : subfolders).push_back(p);
      }
    }
    std::sort(subfolders.begin(), subfolders.end());
    std::sort(links.begin(), links.end());
    for (const fs::path& sub : links) links_.emplace_back(sub, depth + 1);
    for (const fs::path& sub : subfolders) enter(sub, depth + 1);
  }

  void enter(const fs::path& sub, int depth) {
    const auto id = identity(sub);
    if (!id || !folders_.insert(*id).second) return;  // a loop, or a folder seen by another way
    std::error_code e;
    if (fs::exists(fs::symlink_status(sub / "report.json", e)) && is_report_folder(sub)) return;
    folder(sub, depth);
  }

  fs::path root_;
  std::set<FileId> folders_;
  std::vector<std::pair<fs::path, int>> links_;  ///< linked folders, entered after the real ones
  std::vector<fs::path> found_;
};

}  // namespace

std::vector<fs::path> discover_scenarios(const std::vector<fs::path>& paths) {
  std::vector<fs::path> out;
  std::set<FileId> files;
  auto add = [&](const fs::path& f) {
    const auto id = identity(f);
    if (!id || files.insert(*id).second) out.push_back(f);  // each file once, however it is reached
  };
  for (const fs::path& path : paths) {
    if (path.empty() || path.native().find('\0') != std::string::npos)
      throw Error("a scenario file or folder needs a name (an empty one, or one with a NUL, was given)");
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) {
      add(path);
      continue;
    }
    if (!fs::is_directory(path, ec)) throw Error(fmt::format("no such scenario file or folder: {}", path.string()));
    const std::vector<fs::path> found = Walk(path).run();
    if (found.empty())
      throw Error(fmt::format("no scenario.toml found under {} (searched {} folders deep; hidden and report "
                              "folders are not searched)",
                              path.string(), max_discovery_depth));
    for (const fs::path& f : found) add(f);
  }
  return out;
}

}  // namespace glassgrind::app
