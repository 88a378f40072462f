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

  /// Rename every staged file into place; returns the final paths in staging order.
  std::vector<std::filesystem::path> commit();

  const std::filesystem::path& directory() const noexcept { return directory_; }
  /// The final path `name` will have.
  std::filesystem::path final_path(const std::string& name) const { return directory_ / name; }

 private:
  std::filesystem::path temporary_for(const std::string& name);
  void discard() noexcept;

  std::filesystem::path directory_;
  std::vector<std::filesystem::path> created_directories_;  // outermost first
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temporary → final
  std::vector<std::filesystem::path> scratch_;
  bool committed_ = false;
};

}  // namespace syncseg::tools
