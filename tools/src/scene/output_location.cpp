#include "syncseg/tools/scene/output_location.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstring>
#include <string_view>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/output.hpp"

namespace fs = std::filesystem;

namespace syncseg::tools {
namespace {

// The longest name a run makes from the scene name is render_figure's log, <name>.gnuplot.log
// (fig3's <name>_spread.csv is shorter); its batch temporary adds OutputBatch's overhead.
constexpr std::size_t kLongestNameSuffix = std::string_view(".gnuplot.log").size();
// Where pathconf cannot tell: Linux's file systems' NAME_MAX.
constexpr long kDefaultNameMax = 255;

bool valid_file_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// The nearest folder on the way to `path` that exists ("." for a relative path with none).
fs::path nearest_existing(const fs::path& path) {
  std::error_code ec;
  fs::path up = fs::absolute(path, ec);
  while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) up = up.parent_path();
  return up;
}

std::size_t name_max_at(const fs::path& path) {
  const long limit = ::pathconf(nearest_existing(path).c_str(), _PC_NAME_MAX);
  return std::size_t(limit > 0 ? limit : kDefaultNameMax);
}

// A value in a message: a name of hundreds of bytes is shown by its start.
std::string shown(const std::string& value) {
  constexpr std::size_t kShownBytes = 40;
  return value.size() <= kShownBytes ? value : value.substr(0, kShownBytes) + "...";
}

// Why files of names up to `longest_name` bytes cannot be made in `folder`: a component of
// the folder, or such a name, over NAME_MAX, or the whole path over PATH_MAX.
std::optional<std::string> too_long(const fs::path& folder, std::size_t longest_name) {
  const std::size_t name_max = name_max_at(folder);
  for (const auto& component : folder)
    if (component.string().size() > name_max)
      return fmt::format("a folder name of {} bytes is too long: allowed at most {} bytes (the file system's NAME_MAX)",
                         component.string().size(), name_max);
  if (longest_name > name_max)
    return fmt::format("the file names written would be {} bytes (with their temporaries' {}), beyond the file "
                       "system's NAME_MAX of {} bytes",
                       longest_name, OutputBatch::kTemporaryNameOverhead, name_max);
  // The longest path written: the folder, '/', the longest name, and the terminating NUL.
  const std::size_t longest_path = folder.string().size() + 1 + longest_name + 1;
  if (longest_path > std::size_t(PATH_MAX))
    return fmt::format("the paths written would be {} bytes, beyond PATH_MAX ({} bytes with the terminating NUL)",
                       longest_path, PATH_MAX);
  return std::nullopt;
}

}  // namespace

std::string scene_name(const SceneDocument& doc, const std::string& fallback) {
  std::string name = doc.string("name");
  if (name.empty()) {
    // Derived from the file name: made safe rather than rejected, since the user never wrote it.
    name = doc.file().empty() ? fallback : doc.file().stem().string();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  }
  if (!valid_file_name(name))
    doc.fail("name", fmt::format("key 'name' = \"{}\" is out of range: allowed letters, digits, '_', '-' and '.', not "
                                 "\".\" or \"..\" (it names files)",
                                 shown(name)));
  const std::size_t name_max = name_max_at(".");
  const std::size_t longest = name_max - std::min(name_max, kLongestNameSuffix + OutputBatch::kTemporaryNameOverhead);
  if (name.size() > longest)
    doc.fail("name", fmt::format("key 'name' = \"{}\" ({} bytes) is too long: allowed at most {} bytes (the file "
                                 "names made from it, such as .<name>.gnuplot.log.scratch.tmp-<pid>, must fit the "
                                 "file system's {}-byte NAME_MAX)",
                                 shown(name), name.size(), longest, name_max));
  return name;
}

fs::path scene_output_dir(const SceneDocument& doc, const std::string& name) {
  const std::string dir = doc.string("output.dir");
  const fs::path out = dir.empty() ? fs::path("out") / name : fs::path(dir);
  const std::string key = dir.empty() ? "name" : "output.dir";
  const std::string value = dir.empty() ? name : dir;
  if (const auto why = too_long(out, name.size() + kLongestNameSuffix + OutputBatch::kTemporaryNameOverhead))
    doc.fail(key, fmt::format("key '{}' = \"{}\" ({} bytes): {}", key, shown(value), value.size(), *why));
  if (const auto why = unwritable_reason(out))
    doc.fail("output.dir", fmt::format("key 'output.dir' = \"{}\"{}: the outputs cannot be written there ({})",
                                       shown(out.string()), dir.empty() ? " (the default, out/<name>)" : "", *why));
  return out;
}

void check_output_file(const std::string& origin, const fs::path& file) {
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const std::string name = file.filename().string();
  std::optional<std::string> why = name.empty() ? std::optional<std::string>("no file name")
                                                : too_long(folder, name.size() + OutputBatch::kTemporaryNameOverhead);
  if (!why) why = unwritable_reason(folder);
  if (why)
    throw InputError(fmt::format("{}: \"{}\" ({} bytes) cannot be written: {}", origin, shown(file.string()),
                                 file.string().size(), *why));
}

std::optional<std::string> unwritable_reason(const fs::path& folder) {
  std::error_code ec;
  const fs::path up = nearest_existing(folder);
  if (!fs::is_directory(up, ec)) return fmt::format("{} is not a folder", up.string());
  if (::access(up.c_str(), W_OK | X_OK) != 0) return fmt::format("{}: {}", up.string(), std::strerror(errno));
  return std::nullopt;
}

}  // namespace syncseg::tools
