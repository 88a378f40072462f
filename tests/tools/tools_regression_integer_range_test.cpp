// Regression: an integer key's range was checked on the value converted to double, so
// --seed 9007199254740993 (2^53 + 1, which rounds to 2^53) passed a range ending at 2^53.

#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

using namespace syncseg::tools;

namespace {

constexpr std::int64_t kTwo53 = std::int64_t(1) << 53;

const TableSpec& seed_schema() {
  static const TableSpec schema = [] {
    TableSpec root;
    root.tables = {table_spec("system", "the system",
                              {integer_key("seed", 1, Range::between(0, 0x1p53), "", "a seed"),
                               integer_key("count", 1, Range::greater_than(0), "", "a count")})};
    return root;
  }();
  return schema;
}

std::string error_of(const std::string& text) {
  try {
    SceneDocument doc = SceneDocument::from_string(text, "s.toml");
    doc.check(seed_schema());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an integer just past a range's end is refused, though as a double it rounds onto the end") {
  CHECK(error_of("[system]\nseed = 9007199254740992\n").empty());
  CHECK_FALSE(error_of("[system]\nseed = 9007199254740993\n").empty());
  CHECK(error_of("[system]\nseed = 9007199254740993\n").find("9007199254740993") != std::string::npos);
  CHECK_FALSE(error_of("[system]\nseed = -1\n").empty());
}

TEST_CASE("integer ranges compare exactly at both kinds of ends and at the int64 extremes") {
  const Range closed = Range::between(0, 0x1p53);
  CHECK(closed.contains_integer(0));
  CHECK(closed.contains_integer(kTwo53));
  CHECK_FALSE(closed.contains_integer(kTwo53 + 1));
  CHECK_FALSE(closed.contains_integer(-1));

  const Range positive = Range::greater_than(0);
  CHECK_FALSE(positive.contains_integer(0));
  CHECK(positive.contains_integer(1));
  CHECK(positive.contains_integer(std::numeric_limits<std::int64_t>::max()));

  const Range below_half = Range::from_below(0, 2.5);  // [0, 2.5): 2 in, 3 out
  CHECK(below_half.contains_integer(2));
  CHECK_FALSE(below_half.contains_integer(3));
  CHECK(Range::open(-0.5, 0.5).contains_integer(0));
  CHECK_FALSE(Range::open(0, 1).contains_integer(1));

  CHECK(Range::any().contains_integer(std::numeric_limits<std::int64_t>::min()));
  CHECK(Range::between(-1e300, 1e300).contains_integer(std::numeric_limits<std::int64_t>::max()));
  CHECK_FALSE(Range::at_least(0x1p63).contains_integer(std::numeric_limits<std::int64_t>::max()));
}
