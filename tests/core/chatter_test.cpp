// Chattering, accumulation, riding and lift-off on either plate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"

using namespace syncseg::core;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Lift-off phase tolerance: 1e-12 rad (the brief's), widened by the conditioning of
// sin φ = r near φ = π/2 (64 ulps of error in sin φ move φ by 64 ulps/cos φ).
constexpr double kLiftoffPhaseTol = 1e-12;
constexpr double kSinUlps = 64.0;
double liftoff_tolerance(double ratio) {
  const double cos_alpha = std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
  return kLiftoffPhaseTol + kSinUlps * kEps / std::max(cos_alpha, std::numeric_limits<double>::min());
}
// "At once": a lift-off within rounding of the start (nudges of ~1e-16 periods), far
// below the ~1 period a wrong wait would take.
constexpr double kImmediatePeriods = 1e-12;
// A bead that has left a plate is not back within a millionth of a period.
constexpr double kLeftPlatePeriods = 1e-6;

double phase_distance(double a, double b) { return std::abs(std::remainder(a - b, kTwoPi)); }

BeadPlateParams with_ratio(double ratio, double eps) {
  BeadPlateParams p;  // f = 50, H = 0.5, g = 980
  p.restitution = eps;
  p.drive.amplitude = p.gravity / (ratio * p.drive.omega() * p.drive.omega());
  // Rounding must not move g/(Γω²) to the other side of the requested ratio (1 matters).
  while (p.gravity_ratio() < ratio) p.drive.amplitude = std::nextafter(p.drive.amplitude, 0.0);
  return p;
}

// A bead just off `plate` at phase φ, approaching it at relative speed w.
BeadState approaching(const BounceEngine& e, Plate plate, double phase, double w) {
  const PlateMotion m = e.plates();
  const Instant t = Instant::from_phase(phase);
  const double phi = t.phase();
  const double u = m.velocity(phi);
  return plate == Plate::Bottom ? e.flying(m.contact_height(Plate::Bottom, phi), u - w, t)
                                : e.flying(m.contact_height(Plate::Top, phi), u + w, t);
}

// Events per period over the events' cycles.
std::int64_t max_events_per_period(const std::vector<BounceEvent>& evs) {
  std::map<std::int64_t, std::int64_t> count;
  std::int64_t worst = 0;
  for (const auto& ev : evs) worst = std::max(worst, ++count[ev.time.cycle]);
  return worst;
}

}  // namespace

TEST_CASE("chatter: low restitution ends in riding on the bottom plate, then lifts off at sin φ = g/(Γω²)") {
  // A chattering sequence needs ~log(window)/log(ε) impacts before it is summed: a few
  // tens at most for ε <= 0.1. Allow 200 events in any period.
  constexpr std::int64_t kMaxEventsPerPeriod = 200;
  for (const double eps : {0.1, 0.01, 0.0}) {
    const BeadPlateParams p = with_ratio(0.3, eps);
    const BounceEngine engine(p);
    const double alpha = std::asin(p.gravity_ratio());
    // The bottom plate presses where sin φ < g/(Γω²): e.g. at φ = π.
    BeadState s = approaching(engine, Plate::Bottom, kPi, 0.3);
    RunSummary sum;
    const auto evs = engine.events(s, 3.0, &sum);
    INFO("eps=" << eps << ": " << sum.report());
    REQUIRE(sum.status == RunStatus::Completed);
    REQUIRE(max_events_per_period(evs) <= kMaxEventsPerPeriod);
    // First: impacts on the bottom plate only, then an accumulation, then a lift-off.
    std::size_t acc = 0;
    while (acc < evs.size() && evs[acc].kind == EventKind::Impact) {
      REQUIRE(evs[acc].plate == Plate::Bottom);
      ++acc;
    }
    REQUIRE(acc < evs.size());
    REQUIRE(acc >= 1);
    REQUIRE(evs[acc].kind == EventKind::Accumulation);
    REQUIRE(evs[acc].plate == Plate::Bottom);
    if (eps == 0.0) {
      // A perfectly plastic impact on a pressing plate sticks at once.
      REQUIRE(acc == 1);
      REQUIRE(evs[acc].time == evs[0].time);
    }
    REQUIRE(acc + 1 < evs.size());
    const BounceEvent& lift = evs[acc + 1];
    REQUIRE(lift.kind == EventKind::LiftOff);
    REQUIRE(lift.plate == Plate::Bottom);
    REQUIRE(phase_distance(lift.phase(), alpha) <= liftoff_tolerance(p.gravity_ratio()));
    REQUIRE(std::cos(lift.phase()) > 0.0);  // sin φ rising through g/(Γω²)
    REQUIRE(periods_between(evs[acc].time, lift.time) < 1.0);
  }
}

TEST_CASE("chatter: low restitution ends in riding on the top plate, then lifts off where sin φ falls through g/(Γω²)") {
  constexpr std::int64_t kMaxEventsPerPeriod = 200;
  for (const double eps : {0.1, 0.01, 0.0}) {
    const BeadPlateParams p = with_ratio(0.3, eps);
    const BounceEngine engine(p);
    const double alpha = std::asin(p.gravity_ratio());
    // The top plate presses where its downward acceleration exceeds g, sin φ > g/(Γω²):
    // e.g. at φ = π/2.
    BeadState s = approaching(engine, Plate::Top, kPi / 2, 0.05);
    RunSummary sum;
    const auto evs = engine.events(s, 1.0, &sum);
    INFO("eps=" << eps << ": " << sum.report());
    REQUIRE(sum.status == RunStatus::Completed);
    REQUIRE(max_events_per_period(evs) <= kMaxEventsPerPeriod);
    std::size_t acc = 0;
    while (acc < evs.size() && evs[acc].kind == EventKind::Impact) {
      REQUIRE(evs[acc].plate == Plate::Top);
      ++acc;
    }
    REQUIRE(acc + 1 < evs.size());
    REQUIRE(evs[acc].kind == EventKind::Accumulation);
    REQUIRE(evs[acc].plate == Plate::Top);
    const BounceEvent& lift = evs[acc + 1];
    REQUIRE(lift.kind == EventKind::LiftOff);
    REQUIRE(lift.plate == Plate::Top);
    REQUIRE(phase_distance(lift.phase(), kPi - alpha) <= liftoff_tolerance(p.gravity_ratio()));
    REQUIRE(std::cos(lift.phase()) < 0.0);  // sin φ falling
    // Then the bead falls away from the top plate: the next event is not on the top plate
    // at the same instant.
    if (acc + 2 < evs.size()) REQUIRE(periods_between(lift.time, evs[acc + 2].time) > kLeftPlatePeriods);
  }
}

TEST_CASE("chatter: lift-off phase from riding states, both plates, many ratios") {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> U(0, 1);
  for (const double ratio : {0.01, 0.1, 0.3, 0.7, 0.95, 0.999, 1 - 1e-6, 1 - 1e-9}) {
    const BeadPlateParams p = with_ratio(ratio, 0.5);
    const BounceEngine engine(p);
    const PlateMotion m = engine.plates();
    const double r = p.gravity_ratio();
    const double alpha = std::asin(r);
    for (int i = 0; i < 200; ++i) {
      for (const Plate plate : {Plate::Bottom, Plate::Top}) {
        BeadState s;
        s.time = Instant{std::int64_t(i), U(rng)};
        s.motion = Motion::Riding;
        s.plate = plate;
        s.z = m.contact_height(plate, s.time.phase());
        s.v = m.velocity(s.time.phase());
        const double sin0 = std::sin(s.time.phase());
        const bool pressed = plate == Plate::Bottom ? sin0 < r : sin0 > r;
        const Instant start = s.time;
        RunSummary sum;
        REQUIRE(engine.step(s, start.plus_periods(2.0), nullptr, sum) == RunStatus::Completed);
        INFO("ratio=" << ratio << " " << to_string(plate) << " start phase " << start.phase());
        REQUIRE(sum.liftoffs == 1);
        REQUIRE(s.motion == Motion::Flying);
        if (!pressed) {
          // Not pressed: let go at once (or within the few ulps of rounding at the edge).
          REQUIRE(periods_between(start, s.time) <= kImmediatePeriods);
          continue;
        }
        const double target = plate == Plate::Bottom ? alpha : kPi - alpha;
        REQUIRE(phase_distance(s.time.phase(), target) <= liftoff_tolerance(r));
        REQUIRE(periods_between(start, s.time) >= 0.0);
        REQUIRE(periods_between(start, s.time) < 1.0);
        // Let go: the plate no longer presses at the lift-off instant.
        const double away = (plate == Plate::Bottom ? 1.0 : -1.0) * (-p.gravity - m.acceleration(s.time.phase()));
        REQUIRE(away >= 0.0);
      }
    }
  }
}

TEST_CASE("chatter: a riding bead at the lift-off phase, to the ulp, is let go at once") {
  // Rounding of asin and of the plate acceleration decides "pressed" within a few ulps of
  // the lift-off phase; whichever way it goes, the bead must be let go there, not a
  // period later.
  for (const double ratio : {0.1, 0.3, 0.7, 0.99, 1 - 1e-6}) {
    const BeadPlateParams p = with_ratio(ratio, 0.5);
    const BounceEngine engine(p);
    const PlateMotion m = engine.plates();
    const double alpha = std::asin(p.gravity_ratio());
    for (const Plate plate : {Plate::Bottom, Plate::Top}) {
      const double target = plate == Plate::Bottom ? alpha : kPi - alpha;
      const Instant at = Instant::from_phase(target, 7);
      for (int k = -40; k <= 40; ++k) {
        Instant t = at;
        for (int j = 0; j < std::abs(k); ++j)
          t.fraction = std::nextafter(t.fraction, k > 0 ? 1.0 : 0.0);
        BeadState s;
        s.time = t;
        s.motion = Motion::Riding;
        s.plate = plate;
        s.z = m.contact_height(plate, t.phase());
        s.v = m.velocity(t.phase());
        RunSummary sum;
        REQUIRE(engine.step(s, t.plus_periods(2.0), nullptr, sum) == RunStatus::Completed);
        INFO("ratio=" << ratio << " " << to_string(plate) << " " << k << " ulps from the lift-off phase");
        REQUIRE(sum.liftoffs == 1);
        REQUIRE(std::abs(periods_between(t, s.time)) <= kImmediatePeriods);
      }
    }
  }
}

TEST_CASE("chatter: with Γω² <= g a bead ends riding for ever, and the run says so at once") {
  // Only beads that settle: a bouncing ball keeps a stable period-1 orbit whenever
  // Γω²/g > π(1 - ε)/(1 + ε) (0.08 for ε = 0.95), so high ε need not end riding. For the
  // ε used here that threshold is >= 1.05 > Γω²/g.
  for (const double ratio : {1.0, 1.0 + 1e-9, 2.0, 50.0}) {
    for (const double eps : {0.0, 0.3, 0.5}) {
      const BeadPlateParams p = with_ratio(ratio, eps);
      const BounceEngine engine(p);
      INFO("ratio=" << ratio << " eps=" << eps);
      REQUIRE(p.gravity_ratio() >= 1.0);
      // A short run first, so that a failure cannot turn the long one into a hang.
      BeadState probe = engine.flying(0.4, 3.0);
      REQUIRE(engine.run(probe, 200.0).status == RunStatus::RidingForever);
      BeadState s = engine.flying(0.4, 3.0);
      const Instant start = s.time;
      RunSummary sum;
      const auto evs = engine.events(s, 1e9, &sum);  // a billion periods: must not be simulated
      INFO(sum.report());
      REQUIRE(sum.status == RunStatus::RidingForever);
      REQUIRE(s.motion == Motion::Riding);
      REQUIRE(s.plate == Plate::Bottom);
      REQUIRE(sum.liftoffs == 0);
      REQUIRE(sum.accumulations == 1);
      // Bounded work: the bounces before the ride, far fewer than one per simulated period.
      REQUIRE(evs.size() < 100000);
      REQUIRE(s.time == start.plus_periods(1e9));
    }
  }
  // No vibration at all.
  BeadPlateParams still;
  still.drive.amplitude = 0.0;
  const BounceEngine engine(still);
  BeadState s = engine.flying(0.3, 0.0);
  REQUIRE(engine.run(s, 1e9).status == RunStatus::RidingForever);
}

TEST_CASE("chatter: impact intervals before an accumulation shrink geometrically with ratio -> ε") {
  // With a constant relative acceleration a the flights of a chattering sequence are
  // 2w ε^k/|a| exactly; the plate's jerk a' perturbs each ratio by O(|a'/a| Δ). Bound:
  // |Δ_{k+1}/Δ_k - ε| <= 2 |a'/a| Δ_k + time rounding (1e-15 T per event over Δ_k).
  constexpr double kJerkFactor = 2.0;          // observed coefficient ~0.4-0.5
  constexpr double kEventTimeRounding = 2e-15;  // periods, per pair of event times
  constexpr double kMinInterval = 1e-6;         // periods: below it time rounding dominates
  constexpr double kFinalRatioTol = 1e-3;       // the ratio has converged to ε by the end
  constexpr double kSeriesSumRel = 1e-3;        // the summed tail vs Δ_last ε/(1-ε): jerk O(ωΔ) << 1e-3
  for (const double eps : {0.3, 0.5, 0.8, 0.9}) {
    for (const Plate plate : {Plate::Bottom, Plate::Top}) {
      const BeadPlateParams p = with_ratio(0.4, eps);
      const BounceEngine engine(p);
      const PlateMotion m = engine.plates();
      const double T = p.drive.period();
      BeadState s = approaching(engine, plate, plate == Plate::Bottom ? 1.2 * kPi : 0.5 * kPi, 0.2);
      const auto evs = engine.events(s, 1.0);
      std::size_t acc = 0;
      while (acc < evs.size() && evs[acc].kind == EventKind::Impact) ++acc;
      INFO("eps=" << eps << " " << to_string(plate) << ", " << acc << " impacts before the accumulation");
      REQUIRE(acc < evs.size());
      REQUIRE(evs[acc].kind == EventKind::Accumulation);
      REQUIRE(acc >= 6);
      const double phi = evs[acc].phase();
      const double a = -p.gravity + p.drive.peak_acceleration() * std::sin(phi);        // bottom gap's d''
      const double jerk = p.drive.peak_acceleration() * m.omega * std::cos(phi);        // its derivative
      const double jerk_ratio = std::abs(jerk / a);
      double last_dev = 1.0;
      int checked = 0;
      for (std::size_t k = 2; k < acc; ++k) {
        const double d1 = periods_between(evs[k - 2].time, evs[k - 1].time) * T;
        const double d2 = periods_between(evs[k - 1].time, evs[k].time) * T;
        if (d1 < kMinInterval * T) break;
        const double ratio = d2 / d1;
        const double dev = std::abs(ratio - eps);
        INFO("interval " << k << ": " << d1 / T << " periods, ratio " << ratio);
        REQUIRE(dev <= kJerkFactor * jerk_ratio * d1 + kEventTimeRounding * T / d1);
        last_dev = dev;
        ++checked;
      }
      REQUIRE(checked >= 3);
      REQUIRE(last_dev < kFinalRatioTol);
      // The accumulation point is where the geometric series sums to, from the last impact.
      const double last = periods_between(evs[acc - 2].time, evs[acc - 1].time) * T;
      const double remaining = periods_between(evs[acc - 1].time, evs[acc].time) * T;
      REQUIRE(remaining == Approx(last * eps / (1 - eps)).epsilon(kSeriesSumRel));
    }
  }
}

TEST_CASE("chatter: natural runs with low restitution chatter and ride, never spin") {
  // Fig. 1 parameters with low ε: chattering occurs on its own; events per period stay
  // bounded and every accumulation is followed by a lift-off at α (Γω² > g here).
  constexpr std::int64_t kMaxEventsPerPeriod = 200;
  for (const double eps : {0.1, 0.01, 0.0}) {
    BeadPlateParams p;
    p.restitution = eps;
    const BounceEngine engine(p);
    BeadState s = engine.flying(0.3, -4.0);
    RunSummary sum;
    const auto evs = engine.events(s, 100.0, &sum);
    INFO("eps=" << eps << ": " << sum.report());
    REQUIRE(sum.status == RunStatus::Completed);
    REQUIRE(sum.accumulations > 0);
    REQUIRE(max_events_per_period(evs) <= kMaxEventsPerPeriod);
    const double alpha = std::asin(p.gravity_ratio());
    for (std::size_t i = 0; i + 1 < evs.size(); ++i) {
      if (evs[i].kind != EventKind::Accumulation) continue;
      REQUIRE(evs[i + 1].kind == EventKind::LiftOff);
      REQUIRE(evs[i + 1].plate == evs[i].plate);
      const double target = evs[i].plate == Plate::Bottom ? alpha : kPi - alpha;
      REQUIRE(phase_distance(evs[i + 1].phase(), target) <= liftoff_tolerance(p.gravity_ratio()));
    }
  }
}
