#include "syncseg/tools/run/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace fs = std::filesystem;

namespace syncseg::tools {
namespace {

// Another process may unlink the lock file (its release) between our open() and flock():
// we then hold a lock on a file nobody else will open. Tries this many times before giving
// up; each retry means another run came and went in that instant.
constexpr int kLockAttempts = 100;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  return all.str();
}

// The holder's pid, from the first line of the lock file (0 when it has not written it yet).
pid_t holder_of(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return 0;
  return pid_t(std::strtol(text, nullptr, 10));
}

}  // namespace

std::string describe_process(pid_t pid) {
  std::string command = read_text(fs::path("/proc") / std::to_string(pid) / "cmdline");
  while (!command.empty() && command.back() == '\0') command.pop_back();
  for (char& c : command)
    if (c == '\0') c = ' ';
  return command.empty() ? std::to_string(pid) : fmt::format("{} ({})", pid, one_line(command));
}

FolderLock::FolderLock(fs::path directory, const std::string& key, const std::string& flag)
    : directory_(std::move(directory)) {
  if (directory_.empty()) directory_ = ".";
  std::error_code ec;
  std::vector<fs::path> missing;
  for (fs::path p = fs::absolute(directory_, ec).lexically_normal(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path())
    missing.push_back(p);
  fs::create_directories(directory_, ec);
  if (ec) throw RunError(fmt::format("cannot create output directory {}: {}", directory_.string(), ec.message()));
  created_.assign(missing.rbegin(), missing.rend());
  try {
    acquire(key, flag);
  } catch (...) {
    release();
    throw;
  }
}

void FolderLock::acquire(const std::string& key, const std::string& flag) {
  const fs::path file = directory_ / kFileName;
  for (int attempt = 0; attempt < kLockAttempts; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int cause = errno;
      throw RunError(fmt::format("cannot lock {}: {}", file.string(), std::strerror(cause)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int cause = errno;
      const pid_t holder = holder_of(fd);
      ::close(fd);
      if (cause != EWOULDBLOCK) {
        // A file system without flock (some network mounts): the run goes on unguarded, and says so.
        std::error_code ec;
        if (fs::file_size(file, ec) == 0 && !ec) fs::remove(file, ec);
        std::cerr << fmt::format("note: cannot lock {} ({}): another run writing to this folder would not be noticed\n",
                                 directory_.string(), std::strerror(cause));
        return;
      }
      throw InputError(fmt::format(
          "{} = {}: the folder is in use by another syncseg run, {}; allowed: a folder no other run is writing to "
          "(wait for that run to end, or give this run another {})",
          key, directory_.string(), holder > 0 ? "pid " + describe_process(holder) : "its pid not yet written",
          flag.empty() ? key : fmt::format("{} ({})", key, flag)));
    }
    // Still the file at that name (not one a releasing run unlinked meanwhile)?
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(file.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      fd_ = fd;
      // Best effort: without this note the lock holds all the same; a refused run then names no pid.
      const std::string holder = fmt::format("{}\n{}\n", ::getpid(), describe_process(::getpid()));
      if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, holder.data(), holder.size(), 0);
      return;
    }
    ::close(fd);
  }
  throw RunError(fmt::format("cannot lock {}: it was replaced {} times while locking", file.string(), kLockAttempts));
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : directory_(std::move(other.directory_)), created_(std::move(other.created_)), fd_(other.fd_) {
  other.fd_ = -1;
  other.created_.clear();
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() noexcept {
  std::error_code ignored;
  if (fd_ >= 0) {
    // Unlinked while still held, so that a run that opened it meanwhile sees it replaced.
    fs::remove(directory_ / kFileName, ignored);
    ::close(fd_);
    fd_ = -1;
  }
  // Innermost first; a folder that holds anything (outputs, a kept checkpoint) stays.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ignored);
  created_.clear();
}

std::vector<FolderLock> lock_folders(const std::vector<FolderToLock>& folders) {
  std::vector<FolderLock> locks;
  std::vector<fs::path> seen;
  for (const auto& [folder, key, flag] : folders) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(folder.empty() ? fs::path(".") : folder, ec), ec);
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) continue;
    seen.push_back(canonical);
    locks.emplace_back(folder, key, flag);
  }
  return locks;
}

std::vector<FolderLock> lock_folder_of(const fs::path& file, const std::string& key, const std::string& flag) {
  if (file.empty()) return {};
  return lock_folders({{file.parent_path(), key, flag}});
}

}  // namespace syncseg::tools
