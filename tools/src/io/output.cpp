#include "syncseg/tools/io/output.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/temporaries.hpp"

namespace fs = std::filesystem;

namespace syncseg::tools {
namespace {

// Temporaries of a run that was killed (".<name>.tmp-<pid>", that process gone) are removed
// when a batch next writes to the directory; a running process's are left alone.
void remove_orphaned_temporaries(const fs::path& directory) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(directory, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (temporary_owner(it->path().filename().string()) != TemporaryOwner::Gone) continue;  // ours, or still running
    std::error_code ignored;
    fs::remove(it->path(), ignored);
  }
}

// The manifest: one "producer<TAB>file name" line per file a tracked batch wrote.
using Manifest = std::vector<std::pair<std::string, std::string>>;

Manifest read_manifest(const fs::path& file) {
  Manifest entries;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (line.empty() || line[0] == '#' || tab == std::string::npos) continue;
    const std::string name = line.substr(tab + 1);
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") continue;
    entries.emplace_back(line.substr(0, tab), name);
  }
  return entries;
}

}  // namespace

void OutputBatch::track_as(std::string producer) {
  if (producer.find_first_of("\t\n") != std::string::npos) throw std::logic_error("producer with a tab or newline");
  producer_ = std::move(producer);
}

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
  if (!producer_.empty() && !written.empty()) update_manifest(written);
  return written;
}

// Best effort: the outputs are in place already, and a manifest that cannot be written only
// means that the next run cannot clean up after this one.
void OutputBatch::update_manifest(const std::vector<fs::path>& written) {
  const fs::path file = directory_ / kManifestName;
  std::vector<std::string> names;
  for (const auto& p : written) names.push_back(p.filename().string());
  const auto wrote = [&](const std::string& name) { return std::find(names.begin(), names.end(), name) != names.end(); };
  Manifest kept;
  std::error_code ec;
  for (const auto& [producer, name] : read_manifest(file)) {
    if (wrote(name)) continue;  // rewritten now: listed below under this producer
    const fs::path path = directory_ / name;
    if (producer == producer_) {
      if (fs::is_regular_file(fs::symlink_status(path, ec)) && fs::remove(path, ec)) removed_.push_back(path);
    } else if (fs::exists(fs::symlink_status(path, ec))) {
      kept.emplace_back(producer, name);
    }
  }
  for (const auto& name : names) kept.emplace_back(producer_, name);
  const fs::path tmp = directory_ / fmt::format("{}.tmp-{}", kManifestName, ::getpid());
  {
    std::ofstream out(tmp);
    out << "# Files syncseg wrote here, by the run that wrote them (subcommand and scene name). A later run\n"
           "# of the same one removes those it does not write again; nothing else is touched.\n";
    for (const auto& [producer, name] : kept) out << producer << '\t' << name << '\n';
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
}

void OutputBatch::discard() noexcept {
  std::error_code ignored;
  for (const auto& p : scratch_) fs::remove(p, ignored);
  if (committed_) return;
  for (const auto& [tmp, final] : staged_) fs::remove(tmp, ignored);
  // Innermost first; fs::remove leaves a directory that is not empty alone.
  for (auto it = created_directories_.rbegin(); it != created_directories_.rend(); ++it) fs::remove(*it, ignored);
}

void print_written(const std::vector<fs::path>& written, const OutputBatch& batch) {
  for (const auto& p : written) fmt::print("wrote {}\n", p.string());
  for (const auto& p : batch.removed())
    fmt::print("removed {} (an earlier run of this scene wrote it; this run did not)\n", p.string());
}

}  // namespace syncseg::tools
