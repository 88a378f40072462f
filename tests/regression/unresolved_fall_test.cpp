// Regression (issue 16, item 3): a frequency or a gap the engines cannot resolve against the
// fall across the gap was accepted. `simulate` at f <= 1e-12 broke the engine's own invariant
// check (exit 1), `phase-diagram` at f = 1e-300 never finished, and `bounce` with
// gap.H = 1e300 ended in "contact solver gave up" (exit 1). Every engine resolves times to
// about 1e-15 of a period, so the free fall across the gap, sqrt(2H/g), must span between
// 2^-32 and 2^32 periods. Fix: core::require_resolved_fall, in every validate() with a drive
// and a gap, refuses the rest with its bound.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "syncseg/core/params.hpp"

using namespace syncseg::core;

namespace {

// The fall across the paper's gap (H = 0.5, g = 980) and the frequency bound it gives.
const double kPaperFall = std::sqrt(2.0 * 0.5 / 980.0);
const double kPaperLowestFrequency = 1.0 / (kMaxFallPeriods * kPaperFall);

std::string refusal(const BeadPlateParams& p, const std::string& key) {
  try {
    p.validate();
  } catch (const ParameterError& e) {
    CHECK(e.name() == key);
    return e.what();
  }
  FAIL("validate() accepted " << key);
  return "";
}

}  // namespace

TEST_CASE("a frequency whose period swamps the fall across the gap is refused with its bound") {
  for (const double f : {1e-12, 1e-300, kPaperLowestFrequency * 0.99}) {
    INFO("f = " << f);
    BeadPlateParams p;
    p.drive.frequency = f;
    const std::string message = refusal(p, "drive.frequency");
    CHECK(message.find("2^-32 / sqrt(2 gap.H / g)") != std::string::npos);
  }
  BeadPlateParams p;
  p.drive.frequency = kPaperLowestFrequency * 1.01;
  CHECK_NOTHROW(p.validate());
  p.gravity = 0.0;  // no fall, no bound: g = 0 is the analytic limit
  p.drive.frequency = 1e-300;
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("a gap whose fall spans more periods than the phase resolves is refused with its bound") {
  for (const double room : {1e300, 1e240, 1e20}) {
    INFO("H = " << room);
    BeadPlateParams p;
    p.room = room;
    const std::string message = refusal(p, "gap.H");
    CHECK(message.find("(g / 2) (2^32 / f)^2") != std::string::npos);
  }
  BeadPlateParams p;
  p.room = 1e15;  // a fall of 1.4e6 time units at f = 50: 7e7 periods, below 2^32
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("the fall's bound names the factor out of its usual scale") {
  BeadPlateParams tiny_gap;
  tiny_gap.room = 1e-300;  // at f = 50: the fall is lost in the period's resolution
  tiny_gap.drive.amplitude = 0.0;  // (Γ = 0.1 would be refused first, beyond 2^32 H)
  CHECK(refusal(tiny_gap, "gap.H").find("(g / 2) (2^-32 / f)^2") != std::string::npos);
  BeadPlateParams weak_gravity;
  weak_gravity.gravity = 1e-300;  // a fall across the paper's gap of 1e150 time units
  CHECK(refusal(weak_gravity, "gravity").find("2 gap.H (f / 2^32)^2") != std::string::npos);
}
