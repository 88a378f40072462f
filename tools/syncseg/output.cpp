#include "syncseg/output.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <system_error>

#include <fmt/format.h>

#include "syncseg/errors.hpp"

namespace fs = std::filesystem;

namespace syncseg::tools {
namespace {

// Temporaries of a run that was killed (".<name>.tmp-<pid>", that process gone) are removed
// when a batch next writes to the directory; a running process's are left alone.
void remove_orphaned_temporaries(const fs::path& directory) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(directory, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = pid_t(std::stol(digits));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno == EPERM) continue;  // ours, or still running
    std::error_code ignored;
    fs::remove(it->path(), ignored);
  }
}

}  // namespace

OutputBatch::OutputBatch(fs::path directory) : directory_(std::move(directory)) {
  if (directory_.empty()) directory_ = ".";
}

OutputBatch::~OutputBatch() { discard(); }

fs::path OutputBatch::temporary_for(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos)
    throw std::logic_error("output name '" + name + "' must be a plain file name");
  if (created_directories_.empty() && staged_.empty() && scratch_.empty()) {
    // Remember which directories this batch creates, so that a failed run removes them.
    std::vector<fs::path> missing;
    for (fs::path p = fs::absolute(directory_).lexically_normal(); !p.empty() && !fs::exists(p);
         p = p.parent_path())
      missing.push_back(p);
    std::error_code ec;
    fs::create_directories(directory_, ec);
    if (ec) throw RunError(fmt::format("cannot create output directory {}: {}", directory_.string(), ec.message()));
    created_directories_.assign(missing.rbegin(), missing.rend());
    remove_orphaned_temporaries(directory_);
  }
  // Hidden and unique to this process: never mistaken for (or clobbering) a finished output.
  return directory_ / fmt::format(".{}.tmp-{}", name, ::getpid());
}

fs::path OutputBatch::stage(const std::string& name) {
  for (const auto& [tmp, final] : staged_)
    if (final == directory_ / name) throw std::logic_error("output '" + name + "' staged twice");
  fs::path tmp = temporary_for(name);
  staged_.emplace_back(tmp, directory_ / name);
  return tmp;
}

fs::path OutputBatch::scratch(const std::string& name) {
  fs::path tmp = temporary_for(name + ".scratch");
  scratch_.push_back(tmp);
  return tmp;
}

std::vector<fs::path> OutputBatch::commit() {
  std::vector<fs::path> written;
  for (const auto& [tmp, final] : staged_) {
    std::error_code ec;
    fs::rename(tmp, final, ec);
    if (ec) throw RunError(fmt::format("cannot move {} into place: {}", final.string(), ec.message()));
    written.push_back(final);
  }
  committed_ = true;
  std::error_code ignored;
  for (const auto& p : scratch_) fs::remove(p, ignored);
  scratch_.clear();
  return written;
}

void OutputBatch::discard() noexcept {
  std::error_code ignored;
  for (const auto& p : scratch_) fs::remove(p, ignored);
  if (committed_) return;
  for (const auto& [tmp, final] : staged_) fs::remove(tmp, ignored);
  // Innermost first; fs::remove leaves a directory that is not empty alone.
  for (auto it = created_directories_.rbegin(); it != created_directories_.rend(); ++it) fs::remove(*it, ignored);
}

}  // namespace syncseg::tools
