#pragma once
// All-or-nothing outputs. A run writes each output under a temporary name in its
// output directory; commit() renames them into place once the run has succeeded. A
// batch destroyed without commit() (an exception, a failed run) removes its temporaries
// and any directory it created, so a failed run leaves nothing half-written behind.

#include <filesystem>
#include <string>
#include <vector>

namespace syncseg::tools {

class OutputBatch {
 public:
  explicit OutputBatch(std::filesystem::path directory);
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;

  /// The temporary path to write `name` to; it becomes directory/name on commit().
  /// Creates the directory on first use (throws RunError when it cannot).
  std::filesystem::path stage(const std::string& name);
  /// A temporary file that is never committed (e.g. a plotting script), removed at the end.
  std::filesystem::path scratch(const std::string& name);

  /// Record this batch's files in the directory's manifest (kManifestName) under `producer`
  /// (e.g. "simulate fig5"). Then commit() also removes the files the same producer wrote
  /// there before and this run did not write again, so that the directory never shows an
  /// earlier run's outputs beside this one's. Files of other producers, and files syncseg did
  /// not write, are never touched.
  void track_as(std::string producer);
  static constexpr const char* kManifestName = ".syncseg-outputs";
  /// The most bytes a batch's hidden temporary adds to a file's name: ".<name>.scratch.tmp-<pid>",
  /// the pid up to 7 digits (Linux's largest pid_max, 2^22).
  static constexpr std::size_t kTemporaryNameOverhead = 1 + 8 + 5 + 7;

  /// Rename every staged file into place; returns the final paths in staging order.
  std::vector<std::filesystem::path> commit();
  /// The stale files commit() removed (see track_as).
  const std::vector<std::filesystem::path>& removed() const noexcept { return removed_; }

  const std::filesystem::path& directory() const noexcept { return directory_; }
  /// The final path `name` will have.
  std::filesystem::path final_path(const std::string& name) const { return directory_ / name; }

 private:
  std::filesystem::path temporary_for(const std::string& name);
  void discard() noexcept;
  void update_manifest(const std::vector<std::filesystem::path>& written);

  std::filesystem::path directory_;
  std::vector<std::filesystem::path> created_directories_;  // outermost first
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temporary → final
  std::vector<std::filesystem::path> scratch_;
  std::string producer_;  // "" : no manifest
  std::vector<std::filesystem::path> removed_;
  bool committed_ = false;
};

/// "wrote <path>" for each written file, then "removed <path> (...)" for each stale one.
void print_written(const std::vector<std::filesystem::path>& written, const OutputBatch& batch);

}  // namespace syncseg::tools
