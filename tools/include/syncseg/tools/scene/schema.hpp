#pragma once
// The declared shape of a scene file: every table and key the program reads, with its
// type, default, allowed range, unit and meaning. The scene reader checks a file against
// it (unknown keys, wrong types, out-of-range values) and answers reads with the
// declared defaults; `syncseg <command> --scene-keys` prints it.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace syncseg::tools {

enum class ValueKind : std::uint8_t { Number, Integer, Boolean, String, NumberList };

/// "a number", "an integer", "a boolean", "a string", "a list of numbers"
const char* describe(ValueKind kind) noexcept;

/// A value as declared (a default) or read from a scene: a scalar, or a list of numbers
/// (each element range-checked).
using ScalarValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

/// The value as it would appear in a scene: 0.1, 8, true, "beads", [20, 50].
std::string format_value(const ScalarValue& value);

/// The allowed values of a key: an interval of numbers (finite only) or a set of strings.
class Range {
 public:
  static Range any();                            ///< any finite number (or any string)
  static Range greater_than(double lower);       ///< (lower, inf)
  static Range at_least(double lower);           ///< [lower, inf)
  static Range between(double lower, double upper);  ///< [lower, upper]
  static Range from_below(double lower, double upper);  ///< [lower, upper)
  static Range open(double lower, double upper);        ///< (lower, upper)
  static Range one_of(std::vector<std::string> choices);

  bool contains(double value) const noexcept;
  /// An integer key's value, compared exactly: 2^53 + 1 is above an upper end of 2^53,
  /// although as a double it would round onto it.
  bool contains_integer(std::int64_t value) const noexcept;
  bool contains(std::string_view value) const;
  const std::vector<std::string>& choices() const noexcept { return choices_; }
  /// "> 0 (finite)", ">= 1 (finite)", "[0, 1]", "[0, 1)", "(0, 1)", "one of \"beads\", \"species\"",
  /// "any finite number"; for integer keys without "(finite)", for strings and booleans "any".
  std::string describe(ValueKind kind) const;

 private:
  std::optional<double> lower_, upper_;
  bool lower_open_ = false;
  bool upper_open_ = false;
  std::vector<std::string> choices_;
};

struct KeySpec {
  std::string name;  ///< the key inside its table
  ValueKind kind = ValueKind::Number;
  ScalarValue fallback;  ///< the default when the scene leaves the key out
  Range range = Range::any();
  std::string unit;  ///< "bead diameters", "time units", "" for pure numbers
  std::string help;  ///< what it means
  /// The range is enforced by core's validate() (the single source of truth for physics
  /// parameters); `range` then only documents it and the reader checks the type alone.
  bool checked_by_core = false;
};

struct TableSpec {
  std::string name;  ///< the table's key in its parent ("" for the root)
  std::string help;
  std::vector<KeySpec> keys;
  std::vector<TableSpec> tables;
  /// When set, this table's keys are names the user chooses (e.g. [species.A]), each a
  /// table of shape `*entry`; `default_entries` are used when the scene names none.
  std::shared_ptr<const TableSpec> entry;
  std::vector<std::string> default_entries;
  /// The table's presence asks for something (an observable): it is left out of output
  /// headers when absent, and its keys' defaults then do not apply to anything.
  bool optional = false;

  const KeySpec* key(std::string_view key_name) const noexcept;
  const TableSpec* table(std::string_view table_name) const noexcept;
  /// Every key and sub-table name, sorted (for "allowed keys" messages).
  std::vector<std::string> allowed_names() const;
};

/// One line per key: "drive.amplitude  number  default 0.1  allowed >= 0  [bead diameters]  ...".
std::string format_schema(const TableSpec& root);

}  // namespace syncseg::tools
