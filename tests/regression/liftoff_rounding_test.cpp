// Regression: BounceEngine::liftoff_time() had two rounding faults.
//  (a) A riding bead a few ulps past the lift-off phase α could still be judged pressed
//      by rounding; the wait fmod(α - φ, 2π) then wrapped to ~2π and the bead was held
//      a whole extra period.
//  (b) The lift-off instant is a sum of fractions (error ~1e-16 periods) but was nudged
//      forward by single ulps of the fraction (2e-19 periods near α = 0.01): 64 nudges
//      could not undo the rounding, the bead "lifted off" still pressed, and the flight
//      ended at once in a spurious zero-speed impact, an accumulation and a second lift-off.
// Fix: a "pressed" verdict just past the target is treated as rounding (let go now), and
// the nudges double from 1e-18 periods.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "syncseg/core/bounce_engine.hpp"

using namespace syncseg::core;

namespace {

BeadPlateParams with_ratio(double ratio) {
  BeadPlateParams p;
  p.drive.amplitude = p.gravity / (ratio * p.drive.omega() * p.drive.omega());
  return p;
}

BeadState riding(const BounceEngine& e, Plate plate, const Instant& t) {
  BeadState s;
  s.time = t;
  s.motion = Motion::Riding;
  s.plate = plate;
  s.z = e.plates().contact_height(plate, t.phase());
  s.v = e.plates().velocity(t.phase());
  return s;
}

// "Now": within the nudges' rounding (~1e-16 periods), far below the ~1 period of the bug.
constexpr double kImmediatePeriods = 1e-12;
// A real flight after a lift-off at g/(Γω²) = 0.01 lasts a good part of a period.
constexpr double kRealFlightPeriods = 1e-3;

}  // namespace

TEST_CASE("regression: a riding bead just past the lift-off phase is let go now, not a period later") {
  // Which ulps round to "pressed" depends on the exact ratio: try several.
  for (const double ratio : {0.1, 0.3, 0.5, 0.7, 0.7000000000000001, 0.9, 0.99})
  for (const Plate plate : {Plate::Bottom, Plate::Top}) {
    const BounceEngine engine(with_ratio(ratio));
    const double alpha = std::asin(engine.params().gravity_ratio());
    const Instant at = Instant::from_phase(plate == Plate::Bottom ? alpha : std::numbers::pi - alpha, 3);
    for (int k = 0; k <= 40; ++k) {
      Instant t = at;
      for (int j = 0; j < k; ++j) t.fraction = std::nextafter(t.fraction, 1.0);
      BeadState s = riding(engine, plate, t);
      RunSummary sum;
      REQUIRE(engine.step(s, t.plus_periods(2.0), nullptr, sum) == RunStatus::Completed);
      INFO("ratio " << ratio << ", " << to_string(plate) << ", " << k << " ulps past the lift-off phase");
      REQUIRE(sum.liftoffs == 1);
      REQUIRE(periods_between(t, s.time) < kImmediatePeriods);
    }
  }
}

TEST_CASE("regression: a lift-off leaves the plate for real: no spurious impact at the lift-off instant") {
  const BounceEngine engine(with_ratio(0.01));
  const PlateMotion m = engine.plates();
  const double g = engine.params().gravity;
  for (int i = 0; i < 100; ++i) {
    // Riding starts late in a period, so the lift-off instant is reached by adding a
    // fraction across the period boundary.
    BeadState s = riding(engine, Plate::Bottom, Instant{0, 0.5 + 0.0049 * i});
    const auto evs = engine.events(s, 0.75);
    INFO("start fraction " << 0.5 + 0.0049 * i);
    REQUIRE(evs.size() >= 2);
    REQUIRE(evs[0].kind == EventKind::LiftOff);
    REQUIRE(-g - m.acceleration(evs[0].phase()) >= 0.0);  // the plate has let go
    // The bead flies off: the next event is a real impact well after the lift-off.
    REQUIRE(evs[1].kind == EventKind::Impact);
    REQUIRE(periods_between(evs[0].time, evs[1].time) > kRealFlightPeriods);
  }
}
