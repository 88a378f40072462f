#pragma once
// One run per folder at a time. Two runs writing into one folder would replace each other's
// outputs and checkpoints (and, before the lock, one run's clean-up removed the checkpoint
// another was writing). A run holds an advisory lock (flock) on a file in each folder it
// writes to, for its whole life; the kernel releases it when the process ends however it
// ends, so a run killed with SIGKILL never leaves a stale lock. A second run into a locked
// folder is refused before it writes anything, with the holder's pid and command line.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace syncseg::tools {

class FolderLock {
 public:
  static constexpr const char* kFileName = ".syncseg-lock";

  /// Lock `directory` (created if missing; what it creates is removed again at release if
  /// still empty). `key` (and `flag`, if any) name where the folder came from, for the
  /// refusal: "output.dir", "--out". Throws InputError when another process (or another
  /// FolderLock of this one) holds it, naming the folder, that process and what to do;
  /// RunError when the folder cannot be created or the lock file not opened. Where the file
  /// system has no flock (some network mounts): a note on stderr, and no lock.
  FolderLock(std::filesystem::path directory, const std::string& key, const std::string& flag = "");
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& directory() const noexcept { return directory_; }

 private:
  void acquire(const std::string& key, const std::string& flag);
  void release() noexcept;

  std::filesystem::path directory_;
  std::vector<std::filesystem::path> created_;  // outermost first
  int fd_ = -1;
};

struct FolderToLock {
  std::filesystem::path folder;
  std::string key, flag;  ///< as in FolderLock
};

/// The folders a run writes to, each locked once (a checkpoint in the output folder, the
/// usual case, is one lock).
std::vector<FolderLock> lock_folders(const std::vector<FolderToLock>& folders);

/// The lock of the folder that `file` goes to; none when `file` is "" (not written), e.g.
/// bench's --csv.
std::vector<FolderLock> lock_folder_of(const std::filesystem::path& file, const std::string& key,
                                       const std::string& flag = "");

/// "1234 (syncseg simulate fig5.toml --out o)", from /proc/<pid>/cmdline when readable,
/// else "1234".
std::string describe_process(pid_t pid);

}  // namespace syncseg::tools
