// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Output folders that never destroy what is not theirs. Single files are read
// and written by glassgrind::read_file and write_file_atomic
// (geometry/file.hpp).
#include <glassgrind/geometry/file.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::app {

/// Throws Error if writing `output` would overwrite or delete any of
/// `inputs`: the same file after resolving links (or a hard link to it), or
/// a folder that holds one of them.
void refuse_to_overwrite(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& inputs);

/// Whether an existing folder is a previous output of the kind being written.
using FolderTest = std::function<bool(const std::filesystem::path& dir)>;

/// What an output folder is, and how to recognise a previous one.
struct FolderKind {
  std::string what;  ///< for messages, e.g. "glassgrind report folder"
  FolderTest is_own;  ///< true for a previous output of this kind
};

/// Throws Error with the reason unless dir may be replaced by a new output
/// folder of this kind: it does not exist yet, or it is an empty folder, or
/// kind.is_own(dir); and it is neither the current folder nor one above it.
void check_replaceable_folder(const std::filesystem::path& dir, const FolderKind& kind);

/// A report folder built beside its final place and swapped in at the end,
/// so an interrupted run leaves the previous report intact. The staging
/// folder is removed if the process is ended by a catchable signal.
class StagedDir {
 public:
  /// Checks final_dir (check_replaceable_folder), removes staging folders
  /// that dead glassgrind processes left beside it, and creates
  /// <final>.tmp-<pid>. Throws Error on failure.
  StagedDir(std::filesystem::path final_dir, FolderKind kind);
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  /// Removes the staging folder unless commit() succeeded.
  ~StagedDir();
  /// Where to write the files.
  const std::filesystem::path& path() const { return staging_; }
  /// Checks the final folder again and swaps the staging folder into place
  /// atomically (renameat2 RENAME_EXCHANGE where a previous output exists),
  /// then removes the previous output.
  void commit();

 private:
  std::filesystem::path final_, staging_;
  FolderKind kind_;
  std::optional<InterruptCleanup> cleanup_;
  bool committed_ = false;
};

}  // namespace glassgrind::app
