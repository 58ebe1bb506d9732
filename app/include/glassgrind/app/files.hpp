// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/error.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::app {

/// Writes content to path atomically: a temporary file in the same folder,
/// flushed, then renamed over path. Throws Error if any step fails (the old
/// file, if any, is left as it was).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file. Throws Error naming the file if it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Throws Error if writing `output` would overwrite or delete any of
/// `inputs` (the same file, or a folder that holds one of them).
void refuse_to_overwrite(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& inputs);

/// A report folder built beside its final place and swapped in at the end,
/// so an interrupted run leaves the previous report intact.
class StagedDir {
 public:
  /// Creates <final>.tmp-<pid> next to final_dir. Throws Error on failure.
  explicit StagedDir(std::filesystem::path final_dir);
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  /// Removes the staging folder unless commit() succeeded.
  ~StagedDir();
  /// Where to write the files.
  const std::filesystem::path& path() const { return staging_; }
  /// Swaps the staging folder into place atomically (renameat2 RENAME_EXCHANGE
  /// where a previous report exists) and removes the previous report.
  void commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

}  // namespace glassgrind::app
