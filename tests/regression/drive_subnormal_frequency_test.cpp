// Regression: Drive::validate() accepted a subnormal frequency (f > 0, finite) whose
// period 1/f is infinite; every time in periods then collapsed to 0 and the engine
// produced an impact at t = 0 for a bead resting mid-gap.
// Fix: the frequency must also have a finite period.
#include <catch2/catch.hpp>

#include <string>

#include "syncseg/core/params.hpp"

using namespace syncseg::core;

TEST_CASE("regression: a frequency whose period overflows is rejected") {
  Drive d;
  d.frequency = 1e-310;
  try {
    d.validate();
    FAIL("validate() accepted f = 1e-310");
  } catch (const ParameterError& e) {
    CHECK(e.name() == "drive.frequency");
    CHECK(e.value() == 1e-310);
    CHECK(std::string(e.what()).find("finite period") != std::string::npos);
  }
  // The smallest normal frequency still has a finite period and stays allowed.
  d.frequency = 1e-300;
  REQUIRE_NOTHROW(d.validate());
}
