// Regression (issue 16, item 3's sweep): `simulate` with observe.segregation.start = 5e-324
// exited 1 with gnuplot's "empty x range": L(t)'s log axis was [x_lo / 1.25 : x_hi * 1.25],
// and around one sample at the smallest double both ends round back to 5e-324. Now
// log_axis_range doubles a range the widening left empty.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <limits>
#include <string>

#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/gnuplot.hpp"

using namespace syncseg::tools;

namespace {

// The two ends of the script's "set xrange [lo:hi]".
std::pair<double, double> x_range(const std::string& script) {
  const auto at = script.find("set xrange [");
  REQUIRE(at != std::string::npos);
  char* end = nullptr;
  const double lo = std::strtod(script.c_str() + at + 12, &end);
  REQUIRE(*end == ':');
  return {lo, std::strtod(end + 1, nullptr)};
}

}  // namespace

TEST_CASE("L(t)'s log axis around one sample at the smallest double is not empty") {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::string script = length_script(FigureOptions{}, "segregation.png", "t", {{tiny, 3.0, 0.1}}, "L(t)", std::nullopt);
  const auto [lo, hi] = x_range(script);
  INFO(script);
  CHECK(lo <= tiny);
  CHECK(hi > lo);
}

TEST_CASE("log_axis_range widens an ordinary range by the factor each way") {
  const auto [lo, hi] = log_axis_range(2.0, 8.0, 1.25);
  CHECK(lo == 1.6);
  CHECK(hi == 10.0);
  const auto [tiny_lo, tiny_hi] = log_axis_range(5e-324, 5e-324, 1.25);
  CHECK(tiny_hi > tiny_lo);
}
