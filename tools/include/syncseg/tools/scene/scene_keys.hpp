#pragma once
// Shorthands for declaring scene keys (schema.hpp), shared by the scene schemas.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "syncseg/tools/scene/schema.hpp"

namespace syncseg::tools {

inline KeySpec number_key(std::string name, double fallback, Range range, std::string unit, std::string help,
                          bool checked_by_core = false) {
  return {std::move(name), ValueKind::Number, fallback, std::move(range), std::move(unit), std::move(help),
          checked_by_core};
}

inline KeySpec integer_key(std::string name, std::int64_t fallback, Range range, std::string unit, std::string help) {
  return {std::move(name), ValueKind::Integer, fallback, std::move(range), std::move(unit), std::move(help), false};
}

inline KeySpec string_key(std::string name, std::string fallback, Range range, std::string help) {
  return {std::move(name), ValueKind::String, std::move(fallback), std::move(range), "", std::move(help), false};
}

inline KeySpec boolean_key(std::string name, bool fallback, std::string help) {
  return {std::move(name), ValueKind::Boolean, fallback, Range::any(), "", std::move(help), false};
}

/// A list of numbers; `range` applies to every element.
inline KeySpec number_list_key(std::string name, std::vector<double> fallback, Range range, std::string unit,
                               std::string help) {
  return {std::move(name), ValueKind::NumberList, std::move(fallback), std::move(range), std::move(unit),
          std::move(help), false};
}

/// A table with keys (and no named entries).
inline TableSpec table_spec(std::string name, std::string help, std::vector<KeySpec> keys, bool optional = false) {
  TableSpec t;
  t.name = std::move(name);
  t.help = std::move(help);
  t.keys = std::move(keys);
  t.optional = optional;
  return t;
}

}  // namespace syncseg::tools
