// The JSON conventions of the `--json` reports, and the scene keys added for the
// ps_analysis subcommands (lists of numbers, half-open ranges).

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/json.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

using namespace syncseg::tools;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

TEST_CASE("JSON: objects keep their order, numbers round-trip, non-finite numbers become null") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Json doc{{"b", 0.1},
                 {"a", Json::array({1.0, 1e-16, -2.5, 0.1 + 0.2})},
                 {"text", "quote \" back\\slash\nline"},
                 {"nan", nan},
                 {"inf", inf},
                 {"nested", Json{{"flag", true}, {"none", Json()}, {"list", Json::array()}}}};
  const std::string text = dump_json(doc);
  CHECK_THAT(text, StartsWith("{\n  \"b\": 0.1,\n  \"a\": [\n    1.0,\n    1e-16,"));
  CHECK_THAT(text, Contains("0.30000000000000004"));  // shortest form that reads back, not 0.3
  CHECK_THAT(text, Contains("\"nan\": null"));
  CHECK_THAT(text, Contains("\"inf\": null"));
  CHECK_THAT(text, Contains("\"text\": \"quote \\\" back\\\\slash\\nline\""));
  CHECK(text.back() == '}');  // no trailing newline: the caller ends the line

  const Json back = parse_json(text);
  REQUIRE(back.is_object());
  CHECK(back.size() == 6);
  CHECK(back.begin().key() == "b");  // insertion order, not sorted
  CHECK(back.at("b").get<double>() == 0.1);
  CHECK(back.at("a").at(1).get<double>() == 1e-16);
  CHECK(back.at("a").at(3).get<double>() == 0.1 + 0.2);
  CHECK(back.at("text").get<std::string>() == "quote \" back\\slash\nline");
  CHECK(back.at("nan").is_null());
  CHECK(back.at("nested").at("flag").get<bool>());
  CHECK(back.at("nested").at("list").empty());
  CHECK_FALSE(back.contains("missing"));
}

TEST_CASE("JSON: a malformed document is refused") {
  for (const char* bad : {"{", "[1,]", "{\"a\" 1}", "01", "1.", "\"unterminated", "[1] 2", "nul", "{\"a\":1,}"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_json(bad), std::exception);
  }
  CHECK(parse_json(" [ -0, 2.5e3, \"\\u00e9\" ] ").at(2).get<std::string>() == "\xc3\xa9");
}

namespace {

const TableSpec& list_schema() {
  static const TableSpec schema = [] {
    TableSpec root;
    root.tables = {table_spec("axis", "an axis",
                              {number_list_key("values", {1.0, 2.0}, Range::greater_than(0), "", "values"),
                               number_key("eps", 0.5, Range::from_below(0, 1), "", "a half-open range")})};
    return root;
  }();
  return schema;
}

std::string error_of(const std::string& text) {
  try {
    SceneDocument doc = SceneDocument::from_string(text, "s.toml");
    doc.check(list_schema());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a list-of-numbers key: read, defaulted, set by a flag, and checked element by element") {
  SceneDocument doc = SceneDocument::from_string("[axis]\nvalues = [20, 50.5, 1e3]\n", "s.toml");
  doc.check(list_schema());
  CHECK(doc.numbers("axis.values") == std::vector<double>{20.0, 50.5, 1000.0});
  CHECK(doc.effective_values().front().value == "[20, 50.5, 1000]");

  SceneDocument empty = SceneDocument::empty();
  empty.check(list_schema());
  CHECK(empty.numbers("axis.values") == std::vector<double>{1.0, 2.0});
  empty.set("axis.values", std::vector<double>{3.0, 4.0}, "--values");
  empty.check(list_schema());
  CHECK(empty.numbers("axis.values") == std::vector<double>{3.0, 4.0});

  CHECK(error_of("[axis]\nvalues = [1, -2]\n") ==
        "s.toml:2: key 'axis.values' element 2 = -2 is out of range: allowed > 0 (finite)");
  // An unbounded range says that infinity is excluded too (it used to say only "> 0").
  CHECK(error_of("[axis]\nvalues = [1, inf]\n") ==
        "s.toml:2: key 'axis.values' element 2 = inf is out of range: allowed > 0 (finite)");
  CHECK(error_of("[axis]\nvalues = [1, \"x\"]\n") ==
        "s.toml:2: key 'axis.values' element 2 has the wrong type: expected a number, got a string (\"x\")");
  CHECK_THAT(error_of("[axis]\nvalues = 3\n"), StartsWith("s.toml:2: key 'axis.values' has the wrong type: expected "
                                                          "a list of numbers, got an integer"));
}

TEST_CASE("a half-open range excludes its upper end") {
  CHECK(error_of("[axis]\neps = 0.999\n").empty());
  CHECK(error_of("[axis]\neps = 1\n") == "s.toml:2: key 'axis.eps' = 1 is out of range: allowed [0, 1)");
  CHECK(Range::from_below(0, 1).describe(ValueKind::Number) == "[0, 1)");
}

TEST_CASE("a range says '(finite)' only where a value can be infinite") {
  CHECK(Range::greater_than(0.0).describe(ValueKind::Number) == "> 0 (finite)");
  CHECK(Range::at_least(1.0).describe(ValueKind::NumberList) == ">= 1 (finite)");
  CHECK(Range::at_least(0.0).describe(ValueKind::Integer) == ">= 0");
  CHECK(Range::any().describe(ValueKind::Number) == "any finite number");
  CHECK(Range::any().describe(ValueKind::String) == "any");
  CHECK(Range::any().describe(ValueKind::Boolean) == "any");
  CHECK(Range::between(0.0, 1.0).describe(ValueKind::Number) == "[0, 1]");
}
