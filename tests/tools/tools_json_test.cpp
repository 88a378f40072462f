// The small JSON value of the `--json` reports, and the scene keys added for the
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
  Json doc = Json::object();
  doc.set("b", 0.1).set("a", Json::numbers({1.0, 1e-16, -2.5})).set("text", "quote \" back\\slash\nline");
  doc.set("nan", std::numeric_limits<double>::quiet_NaN()).set("inf", std::numeric_limits<double>::infinity());
  doc.set("nested", Json::object().set("flag", true).set("none", Json()).set("list", Json::array()));
  const std::string text = doc.dump();
  CHECK_THAT(text, StartsWith("{\n  \"b\": 0.1,\n  \"a\": [1, 1e-16, -2.5],"));
  CHECK_THAT(text, Contains("\"nan\": null"));
  CHECK_THAT(text, Contains("\"inf\": null"));
  CHECK_THAT(text, Contains("\"text\": \"quote \\\" back\\\\slash\\nline\""));

  const Json back = parse_json(text);
  REQUIRE(back.is_object());
  CHECK(back.size() == 6);
  CHECK(back.find("b")->as_number() == 0.1);
  CHECK(back.find("a")->as_array().at(1).as_number() == 1e-16);
  CHECK(back.find("text")->as_string() == "quote \" back\\slash\nline");
  CHECK(back.find("nan")->is_null());
  CHECK(back.find("nested")->find("flag")->as_bool());
  CHECK(back.find("nested")->find("list")->size() == 0);
  CHECK(back.find("missing") == nullptr);
}

TEST_CASE("JSON: parse errors name the offset") {
  for (const char* bad : {"{", "[1,]", "{\"a\" 1}", "01", "1.", "\"unterminated", "[1] 2", "nul", "{\"a\":1,}"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_json(bad), std::runtime_error);
  }
  CHECK_THROWS_WITH(parse_json("[1, x]"), Contains("offset 4"));
  CHECK(parse_json(" [ -0, 2.5e3, \"\\u00e9\" ] ").as_array().at(2).as_string() == "\xc3\xa9");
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
