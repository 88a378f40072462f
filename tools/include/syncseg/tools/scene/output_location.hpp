#pragma once
// A scene's name and output folder, and where a run will write, checked before any work:
// a name or folder that cannot be written (a component over NAME_MAX, a path over PATH_MAX,
// a folder that is not one or may not be written in) is bad input (exit 2, naming the key),
// not a run that fails at its first file.

#include <filesystem>
#include <optional>
#include <string>

#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::tools {

/// The scene's `name`, or the scene file's stem made safe (`fallback` without a file);
/// InputError at `name` for a name with other characters than letters, digits, '_', '-', '.',
/// or one too long for the file names made from it.
std::string scene_name(const SceneDocument& doc, const std::string& fallback);

/// The scene's output folder, `output.dir` or out/<name>, checked as the run will use it:
/// InputError at `output.dir` (or `name`, for out/<name>) for a component over the file
/// system's NAME_MAX, a path over PATH_MAX, or a folder that cannot be created or written in.
std::filesystem::path scene_output_dir(const SceneDocument& doc, const std::string& name);

/// A file a flag names (`bench --csv`), checked the same way: InputError "<origin>: ...".
void check_output_file(const std::string& origin, const std::filesystem::path& file);

/// Why files cannot be written in `folder` (nothing when they can, as far as can be told
/// before writing): the nearest folder on the way that exists is not a folder, or we may not
/// write in it. Nothing is created.
std::optional<std::string> unwritable_reason(const std::filesystem::path& folder);

}  // namespace syncseg::tools
