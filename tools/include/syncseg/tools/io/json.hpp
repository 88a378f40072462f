#pragma once
// A small JSON value for the `--json` reports: built in order, printed with two-space
// indentation. Numbers are printed in the shortest form that reads back to the same
// double; NaN and infinities, which JSON cannot carry, are printed as null. parse_json
// reads a document back (the tests use it to check what the program prints).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace syncseg::tools {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;  ///< null
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(double x) : value_(x) {}
  Json(int x) : value_(double(x)) {}
  Json(std::int64_t x) : value_(double(x)) {}
  Json(std::size_t x) : value_(double(x)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(std::string_view s) : value_(std::string(s)) {}
  Json(const char* s) : value_(std::string(s)) {}

  static Json array() { return Json(Array{}); }
  static Json object() { return Json(Object{}); }
  /// An array of numbers.
  static Json numbers(const std::vector<double>& values);

  /// Append to an array; returns *this.
  Json& push(Json value);
  /// Add a key to an object (keys keep their order); returns *this.
  Json& set(std::string key, Json value);

  bool is_null() const noexcept { return std::holds_alternative<std::nullptr_t>(value_); }
  bool is_bool() const noexcept { return std::holds_alternative<bool>(value_); }
  bool is_number() const noexcept { return std::holds_alternative<double>(value_); }
  bool is_string() const noexcept { return std::holds_alternative<std::string>(value_); }
  bool is_array() const noexcept { return std::holds_alternative<Array>(value_); }
  bool is_object() const noexcept { return std::holds_alternative<Object>(value_); }

  bool as_bool() const { return std::get<bool>(value_); }
  double as_number() const { return std::get<double>(value_); }
  const std::string& as_string() const { return std::get<std::string>(value_); }
  const Array& as_array() const { return std::get<Array>(value_); }
  const Object& as_object() const { return std::get<Object>(value_); }
  /// The value at `key` of an object, or nullptr (also when this is not an object).
  const Json* find(std::string_view key) const;
  /// Elements of an array or keys of an object; 0 otherwise.
  std::size_t size() const noexcept;

  /// The document, indented by two spaces per level, ending without a newline.
  std::string dump() const;

 private:
  explicit Json(Array a) : value_(std::move(a)) {}
  explicit Json(Object o) : value_(std::move(o)) {}
  void dump_to(std::string& out, int depth) const;

  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value_{nullptr};
};

/// Parse a JSON document (RFC 8259); throws std::runtime_error naming the offset of the
/// first problem.
Json parse_json(std::string_view text);

}  // namespace syncseg::tools
