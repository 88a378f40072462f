#include "syncseg/tools/scene/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {

const char* describe(ValueKind kind) noexcept {
  switch (kind) {
    case ValueKind::Number: return "a number";
    case ValueKind::Integer: return "an integer";
    case ValueKind::Boolean: return "a boolean";
    case ValueKind::String: return "a string";
    case ValueKind::NumberList: return "a list of numbers";
  }
  return "?";
}

std::string format_value(const ScalarValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& v) const {
      std::vector<std::string> items;
      for (const double x : v) items.push_back(format_number(x));
      return fmt::format("[{}]", join(items));
    }
  };
  return std::visit(Visitor{}, value);
}

Range Range::any() { return Range{}; }

Range Range::greater_than(double lower) {
  Range r;
  r.lower_ = lower;
  r.lower_open_ = true;
  return r;
}

Range Range::at_least(double lower) {
  Range r;
  r.lower_ = lower;
  return r;
}

Range Range::between(double lower, double upper) {
  Range r;
  r.lower_ = lower;
  r.upper_ = upper;
  return r;
}

Range Range::from_below(double lower, double upper) {
  Range r = between(lower, upper);
  r.upper_open_ = true;
  return r;
}

Range Range::open(double lower, double upper) {
  Range r = from_below(lower, upper);
  r.lower_open_ = true;
  return r;
}

Range Range::one_of(std::vector<std::string> choices) {
  Range r;
  r.choices_ = std::move(choices);
  return r;
}

bool Range::contains(double value) const noexcept {
  if (!std::isfinite(value)) return false;
  if (lower_ && (lower_open_ ? !(value > *lower_) : !(value >= *lower_))) return false;
  if (upper_ && (upper_open_ ? !(value < *upper_) : !(value <= *upper_))) return false;
  return true;
}

namespace {

// value >= bound, exactly (an int64 is not always a double, nor a double an int64).
bool at_least_exactly(std::int64_t value, double bound) noexcept {
  if (bound <= -0x1p63) return true;
  if (bound >= 0x1p63) return false;
  const double up = std::ceil(bound);  // in (-2^63, 2^63]: convertible unless 2^63
  return up >= 0x1p63 ? false : value >= std::int64_t(up);
}
// value <= bound, exactly.
bool at_most_exactly(std::int64_t value, double bound) noexcept {
  if (bound >= 0x1p63) return true;
  if (bound < -0x1p63) return false;
  return value <= std::int64_t(std::floor(bound));  // floor in [-2^63, 2^63): convertible
}

}  // namespace

bool Range::contains_integer(std::int64_t value) const noexcept {
  if (lower_) {
    const bool above = lower_open_ ? !at_most_exactly(value, *lower_) : at_least_exactly(value, *lower_);
    if (!above) return false;
  }
  if (upper_) {
    const bool below = upper_open_ ? !at_least_exactly(value, *upper_) : at_most_exactly(value, *upper_);
    if (!below) return false;
  }
  return true;
}

bool Range::contains(std::string_view value) const {
  return choices_.empty() || std::find(choices_.begin(), choices_.end(), value) != choices_.end();
}

std::string Range::describe(ValueKind kind) const {
  if (!choices_.empty()) {
    std::vector<std::string> quoted;
    for (const auto& c : choices_) quoted.push_back("\"" + c + "\"");
    return fmt::format("one of {}", join(quoted));
  }
  // fmt rather than "literal" + std::string&&, on which GCC 12 warns falsely (-Wrestrict).
  if (lower_ && upper_)
    return fmt::format("{}{}, {}{}", lower_open_ ? "(" : "[", format_number(*lower_), format_number(*upper_),
                       upper_open_ ? ")" : "]");
  // Unbounded above: say that infinity is not allowed either (as core's checks say it), where
  // a value can be infinite (a number, not an integer).
  const bool real = kind == ValueKind::Number || kind == ValueKind::NumberList;
  if (lower_) return fmt::format("{} {}{}", lower_open_ ? ">" : ">=", format_number(*lower_), real ? " (finite)" : "");
  return real ? "any finite number" : "any";
}

const KeySpec* TableSpec::key(std::string_view key_name) const noexcept {
  for (const auto& k : keys)
    if (k.name == key_name) return &k;
  return nullptr;
}

const TableSpec* TableSpec::table(std::string_view table_name) const noexcept {
  for (const auto& t : tables)
    if (t.name == table_name) return &t;
  return nullptr;
}

std::vector<std::string> TableSpec::allowed_names() const {
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.name);
  for (const auto& t : tables) names.push_back(t.name);
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

void format_table(const TableSpec& table, const std::string& prefix, std::string& out) {
  if (!prefix.empty() && !table.help.empty())
    out += fmt::format("[{}]  {}{}\n", prefix, table.optional ? "(optional: present = on) " : "", table.help);
  for (const auto& k : table.keys) {
    const std::string path = prefix.empty() ? k.name : prefix + "." + k.name;
    std::string kind = describe(k.kind);
    kind = k.kind == ValueKind::NumberList ? "list" : kind.substr(kind.find(' ') + 1);
    out += fmt::format("  {:<40} {:<8} default {:<12} allowed {}{}{}  {}\n", path, kind, format_value(k.fallback),
                       k.range.describe(k.kind), k.checked_by_core ? " (core)" : "",
                       k.unit.empty() ? "" : "  [" + k.unit + "]", k.help);
  }
  for (const auto& t : table.tables)
    format_table(t, prefix.empty() ? t.name : prefix + "." + t.name, out);
  if (table.entry) {
    const std::string entry_prefix = prefix + ".<name>";
    std::string defaults = table.default_entries.empty() ? "none" : join(table.default_entries);
    out += fmt::format("[{}]  {} (default entries: {})\n", entry_prefix, table.entry->help, defaults);
    TableSpec copy = *table.entry;
    copy.help.clear();
    format_table(copy, entry_prefix, out);
  }
}

}  // namespace

std::string format_schema(const TableSpec& root) {
  std::string out = "Scene keys (TOML). Every key is optional; \"(core)\": the range is enforced by core's validate().\n";
  format_table(root, "", out);
  return out;
}

}  // namespace syncseg::tools
