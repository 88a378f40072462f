#pragma once
// A scene file as read from disk and amended by command-line flags, checked against a
// schema (schema.hpp). Every problem is reported as one line that starts with where the
// offending value came from: "scene.toml:7: ..." for the file, "--gamma: ..." for a flag.
//
// Use: from_file (or empty) → set() for each flag given → check(schema) → typed reads,
// which return the scene's value or the schema's default.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "syncseg/core/params.hpp"
#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/scene/schema.hpp"

namespace syncseg::tools {

/// The most a scene file may hold: a scene is a few kilobytes (a grid of a hundred thousand
/// values still fits); more is the wrong file (a device such as /dev/zero would be read until
/// memory ran out).
inline constexpr std::size_t kMaxSceneBytes = std::size_t(4) << 20;

/// The bytes of a scene file, at most kMaxSceneBytes; InputError naming the file otherwise
/// (also for a directory or a file that cannot be opened).
std::string read_scene_text(const std::filesystem::path& file);

class SceneDocument {
 public:
  /// Parse a scene file; a missing file or a TOML syntax error throws InputError
  /// ("scene.toml:3: TOML syntax error: ...").
  static SceneDocument from_file(const std::filesystem::path& file);
  /// Parse scene text; `source_name` stands in for the file name in messages.
  static SceneDocument from_string(std::string_view text, std::string source_name);
  /// No scene: every value comes from flags or defaults.
  static SceneDocument empty();

  /// Set (or replace) the scalar at `path` ("drive.amplitude"), creating tables on the
  /// way, as a command-line flag does; messages about it then start with `origin`.
  void set(std::string_view path, ScalarValue value, std::string origin);
  /// Add an empty table at `path` if none is there (e.g. --observe impacts).
  void ensure_table(std::string_view path, std::string origin);

  /// Check every key of the document against `schema`: unknown keys (with the allowed
  /// keys of that table and the closest one), wrong types and out-of-range values.
  /// Throws InputError on the first problem in file order. `schema` must outlive *this.
  void check(const TableSpec& schema);

  /// Reads; valid after check(). A path the schema does not declare is a programming
  /// error (std::logic_error).
  bool has(std::string_view path) const;
  double number(std::string_view path) const;
  std::int64_t integer(std::string_view path) const;
  bool boolean(std::string_view path) const;
  std::string string(std::string_view path) const;
  std::vector<double> numbers(std::string_view path) const;  ///< a NumberList key
  /// Names of a named-entries table ([species.A], [species.B] → A, B), or its defaults.
  std::vector<std::string> entries(std::string_view path) const;

  /// Where the value at `path` came from: "scene.toml:7", "--gamma", or, for a value
  /// left to its default, the nearest enclosing table's line, "scene.toml" or "defaults".
  std::string origin(std::string_view path) const;

  /// InputError "<origin of path>: message".
  [[noreturn]] void fail(std::string_view path, const std::string& message) const;
  /// InputError "<origin>: key 'path' = value is out of range: allowed ..."; a path ending in
  /// "[i]" (0-based) is worded "key 'list' element i+1 = value".
  [[noreturn]] void fail_out_of_range(std::string_view path, const std::string& value,
                                      const std::string& allowed) const;
  /// Run `validate` (a core validate() call); a core::ParameterError it throws becomes an
  /// InputError at the scene key it names. `key_for` maps core's parameter names to
  /// scene paths where they differ (e.g. "restitution" → "species.B.restitution").
  void validate_with(const std::function<void()>& validate,
                     const std::map<std::string, std::string>& key_for = {}) const;

  /// Every declared key with its effective value (the scene's or the default) and unit,
  /// in schema order; named-entry tables list their entries. For output headers.
  Metadata effective_values() const;

  /// The scene file as given on the command line; empty for empty().
  const std::filesystem::path& file() const noexcept { return file_; }

 private:
  const toml::node* find(std::string_view path) const;
  const KeySpec& declared(std::string_view path) const;
  std::string location(const toml::source_region& where) const;
  void check_table(const toml::table& table, const TableSpec& spec, const std::string& path) const;
  void check_value(const toml::node& node, const KeySpec& spec, const std::string& path) const;

  toml::table root_;
  std::filesystem::path file_;
  std::string source_name_;  // file name for messages; "" when there is no file
  std::map<std::string, std::string, std::less<>> set_by_;  // path → the flag that set it
  const TableSpec* schema_ = nullptr;
};

}  // namespace syncseg::tools
