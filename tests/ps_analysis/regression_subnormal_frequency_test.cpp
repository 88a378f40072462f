// Regression (issue 16, item 3's sweep): OrbitParams::validate took a subnormal frequency
// (f = 1e-310 > 0), whose period 1/f is infinite; `syncseg orbit -f 1e-310` then searched the
// orbit family over an infinite period and never finished. It is now refused as core's Drive
// refuses it: f > 0 with a finite period.

#include <catch2/catch.hpp>

#include <limits>

#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

using namespace syncseg;

TEST_CASE("OrbitParams refuses a frequency whose period is not finite") {
  for (const double f : {1e-310, 5e-324, std::numeric_limits<double>::denorm_min() * 1e6}) {
    ps::OrbitParams p;
    p.frequency = f;
    INFO("f = " << f);
    CHECK_THROWS_AS(p.validate(), core::ParameterError);
  }
}

TEST_CASE("OrbitParams still takes the smallest normal frequency") {
  ps::OrbitParams p;
  p.gravity = 0.0;  // the pole check scales with 1/f^2: g = 0 is the exact limit it leaves alone
  p.frequency = std::numeric_limits<double>::min();
  CHECK_NOTHROW(p.validate());
}
