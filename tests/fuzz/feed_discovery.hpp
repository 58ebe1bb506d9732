// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What fuzz_discovery does with one input, shared with the test that replays
// its findings and seeds (tests/app/test_report_reader.cpp), so that both run
// the same code. glassgrind::Error is the one accepted failure and is
// swallowed; anything else escapes: another exception, or std::logic_error
// when discover_scenarios returned something it should not have.
//
// The input is a small script that builds a tree, one command
// a line, then discover_scenarios is called on it:
//
//   d PATH           folder (and its parents)
//   f PATH [TEXT]    regular file holding TEXT
//   l PATH TARGET    symbolic link (dangling, looping, to a folder, ...)
//   p PATH           FIFO
//   s PATH           Unix socket
//   m PATH OCTAL     chmod (meaningless as root)
//   c [PATH]         call discover_scenarios(root/PATH) (up to 4 calls; a
//                    trailing '/' is kept); without any c line, one call on
//                    the root
//
// PATH is relative to the scratch root: at most 8 components, none empty,
// "." or "..". A TARGET starting with '/' is taken from the root; otherwise
// its leading ".." may climb at most to the root and no ".." may follow a
// name, so that no link leads out of the scratch root (entries are only made
// in real folders, never through a link). Unknown or malformed lines are
// skipped.
#include "scratch.hpp"

#include <glassgrind/app/check.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/error.hpp>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::fuzz {

namespace detail {

/// The components of a script PATH, or nothing if it is not one.
inline std::optional<std::vector<std::string>> script_path(std::string_view text) {
  constexpr std::size_t max_components = 8;
  if (!text.empty() && text.back() == '/') text.remove_suffix(1);
  if (text.empty() || text.find('\0') != std::string_view::npos) return std::nullopt;
  std::vector<std::string> out;
  for (std::string_view c : split(text, '/')) {
    if (c.empty() || c == "." || c == ".." || out.size() == max_components) return std::nullopt;
    out.emplace_back(c);
  }
  return out;
}

/// Makes root/parts[0..n) as real folders (no link on the way). False if a
/// step is a link or not a folder, or cannot be made.
inline bool real_folders(const fs::path& root, const std::vector<std::string>& parts, std::size_t n) {
  fs::path p = root;
  for (std::size_t i = 0; i < n; ++i) {
    p /= parts[i];
    std::error_code ec;
    const fs::file_type t = fs::symlink_status(p, ec).type();
    if (t == fs::file_type::directory) continue;
    if (t != fs::file_type::not_found) return false;
    if (::mkdir(p.c_str(), 0755) != 0) return false;
  }
  return true;
}

/// A link target that stays inside the root for a link whose folder lies
/// `depth` levels below it; nothing if there is none.
inline std::optional<std::string> link_target(std::string_view target, std::size_t depth, const fs::path& root) {
  if (target.empty() || target.find('\0') != std::string_view::npos || target.size() > 1000) return std::nullopt;
  const bool absolute = target.front() == '/';
  std::size_t ups = 0;
  bool named = false;
  for (std::string_view c : split(absolute ? target.substr(1) : target, '/')) {
    if (c == "..") {
      if (named || absolute || ++ups > depth) return std::nullopt;
    } else if (!c.empty() && c != ".") {
      named = true;
    }
  }
  if (absolute) return root.string() + std::string(target);
  return std::string(target);
}

/// One line of a discovery script, applied to the tree under root; c lines
/// add to calls.
inline void run_command(std::string_view line, const fs::path& root, std::vector<fs::path>& calls) {
  if (line.empty()) return;
  const char op = line[0];
  if (line.size() > 1 && line[1] != ' ') return;
  std::string_view args = line.size() > 2 ? line.substr(2) : std::string_view();
  if (op == 'c') {
    if (calls.size() >= 4) return;
    if (args.empty()) {
      calls.push_back(root);
      return;
    }
    const auto parts = script_path(args);
    if (!parts) return;
    fs::path p = root;
    for (const auto& c : *parts) p /= c;
    if (args.back() == '/') p /= "";
    calls.push_back(p);
    return;
  }
  const std::size_t space = args.find(' ');
  const std::string_view path_text = args.substr(0, space);
  const std::string_view rest = space == std::string_view::npos ? std::string_view() : args.substr(space + 1);
  const auto parts = script_path(path_text);
  if (!parts) return;
  fs::path p = root;
  for (const auto& c : *parts) p /= c;
  switch (op) {
    case 'd': (void)real_folders(root, *parts, parts->size()); break;
    case 'f':
      if (real_folders(root, *parts, parts->size() - 1)) write_new_file(p, rest);
      break;
    case 'l':
      if (real_folders(root, *parts, parts->size() - 1))
        if (const auto t = link_target(rest, parts->size() - 1, root)) (void)::symlink(t->c_str(), p.c_str());
      break;
    case 'p':
      if (real_folders(root, *parts, parts->size() - 1)) (void)::mkfifo(p.c_str(), 0644);
      break;
    case 's': {
      if (!real_folders(root, *parts, parts->size() - 1)) break;
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      if (p.native().size() >= sizeof(addr.sun_path)) break;
      std::memcpy(addr.sun_path, p.c_str(), p.native().size() + 1);
      const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (fd < 0) break;
      (void)::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
      ::close(fd);
      break;
    }
    case 'm': {
      if (rest.empty() || rest.size() > 4 || rest.find_first_not_of("01234567") != std::string_view::npos) break;
      unsigned mode = 0;
      for (char ch : rest) mode = mode * 8 + static_cast<unsigned>(ch - '0');
      // through a link too: links stay inside the root
      (void)::chmod(p.c_str(), static_cast<mode_t>(mode & 0777));
      break;
    }
    default: break;
  }
}

}  // namespace detail

/// Builds the tree of a discovery script under root (emptied first; see the
/// format at the top) and returns the paths to call discover_scenarios on.
inline std::vector<std::filesystem::path> build_discovery_tree(std::string_view script,
                                                               const std::filesystem::path& root) {
  constexpr std::size_t max_commands = 64;
  detail::clear_folder(root);
  std::vector<std::filesystem::path> calls;
  std::size_t n = 0;
  for (std::string_view line : detail::split(script, '\n')) {
    if (n++ == max_commands) break;
    detail::run_command(line, root, calls);
  }
  if (calls.empty()) calls.push_back(root);
  return calls;
}

/// discover_scenarios (what `check` searches) on every path of a discovery
/// script. What it finds must be the path itself or a scenario.toml, each
/// once: links are followed, loops and duplicates are not listed twice.
inline void feed_discovery(std::string_view script, const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  for (const fs::path& p : build_discovery_tree(script, root)) {
    std::vector<fs::path> found;
    try {
      found = app::discover_scenarios({p});
    } catch (const Error&) {
      continue;
    }
    if (found.empty()) detail::inconsistent("discover_scenarios found nothing without an Error");
    std::vector<fs::path> sorted = found;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      detail::inconsistent("discover_scenarios listed a file twice");
    for (const fs::path& f : found)
      if (f != p && f.filename() != "scenario.toml")
        detail::inconsistent("discover_scenarios returned " + f.string() + " for " + p.string());
  }
  detail::clear_folder(root);  // no FIFO or mode 000 folder left behind
}

}  // namespace glassgrind::fuzz
