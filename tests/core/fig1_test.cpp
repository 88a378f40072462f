// Fig. 1 of the paper: beads of one species (Γ = 0.1, f = 50, ε = 0.5, H = 0.5, g = 980)
// from spread-out initial conditions synchronize onto one n = 1 trajectory.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"

using namespace syncseg::core;

namespace {

constexpr int kBeads = 20;
constexpr int kPeriods = 400;          // "within a few hundred periods"
constexpr double kSyncSpread = 1e-8;   // radians: the brief's synchronization criterion
constexpr int kSteadyPeriods = 50;     // periods checked for the n = 1 pattern at the end
// The orbit is converged to rounding (~1e-15); one return-map step adds rounding of the
// contact times amplified by the map's Jacobian: 1e-9 is far above that and far below
// any real drift.
constexpr double kFixedPointTol = 1e-9;

// Smallest arc (radians) containing every phase: 2π minus the largest gap between
// consecutive phases around the circle.
double circular_spread(std::vector<double> phases) {
  for (double& p : phases) p = std::fmod(std::fmod(p, kTwoPi) + kTwoPi, kTwoPi);
  std::sort(phases.begin(), phases.end());
  double largest_gap = phases.front() + kTwoPi - phases.back();
  for (std::size_t i = 1; i < phases.size(); ++i) largest_gap = std::max(largest_gap, phases[i] - phases[i - 1]);
  return kTwoPi - largest_gap;
}

struct PerPeriod {
  std::vector<int> bottom, top;
  std::vector<double> bottom_phase;  // phase of the last bottom impact in the period (NaN if none)
};

}  // namespace

TEST_CASE("fig1: circular spread helper") {
  CHECK(circular_spread({0.1, 0.2, 0.15}) == Approx(0.1));
  CHECK(circular_spread({kTwoPi - 0.05, 0.05}) == Approx(0.1));  // across 0
  CHECK(circular_spread({1.0, 1.0}) == 0.0);
}

TEST_CASE("fig1: twenty beads synchronize onto one n = 1 orbit") {
  BeadPlateParams p;
  p.drive.amplitude = 0.1;
  p.drive.frequency = 50.0;
  p.restitution = 0.5;
  p.room = 0.5;
  p.gravity = 980.0;
  const BounceEngine engine(p);
  const PlateMotion m = engine.plates();
  const double gw = m.amplitude * m.omega;

  std::vector<PerPeriod> beads(kBeads);
  std::vector<BounceEvent> last_bottom(kBeads);
  for (int i = 0; i < kBeads; ++i) {
    // At t = 0 the plates are at 0 and H: heights spread across the gap, velocities over
    // ±3Γω in a shuffled order (7 is coprime with 20), so height and velocity are not tied.
    const double z = p.room * (i + 0.5) / kBeads;
    const double v = 3.0 * gw * (2.0 * double((7 * i) % kBeads) / (kBeads - 1) - 1.0);
    BeadState s = engine.flying(z, v);
    RunSummary sum;
    const auto evs = engine.events(s, kPeriods, &sum);
    INFO("bead " << i << ": " << sum.report());
    REQUIRE(sum.status == RunStatus::Completed);
    PerPeriod& b = beads[i];
    b.bottom.assign(kPeriods, 0);
    b.top.assign(kPeriods, 0);
    b.bottom_phase.assign(kPeriods, std::nan(""));
    for (const auto& ev : evs) {
      if (ev.kind != EventKind::Impact || ev.time.cycle >= kPeriods) continue;
      if (ev.plate == Plate::Bottom) {
        ++b.bottom[ev.time.cycle];
        b.bottom_phase[ev.time.cycle] = ev.phase();
        last_bottom[i] = ev;
      } else {
        ++b.top[ev.time.cycle];
      }
    }
  }

  // The initial spread is wide (the test would prove nothing otherwise)...
  std::vector<double> first_phase;
  for (const auto& b : beads)
    for (int c = 0; c < kPeriods; ++c)
      if (!std::isnan(b.bottom_phase[c])) {
        first_phase.push_back(b.bottom_phase[c]);
        break;
      }
  REQUIRE(circular_spread(first_phase) > 1.0);

  // ...and the first period from which every bead has a bottom impact in every period and
  // the spread stays below 1e-8 rad for good.
  int synced_from = -1;
  for (int c = kPeriods - 1; c >= 0; --c) {
    std::vector<double> ph;
    bool all = true;
    for (const auto& b : beads) {
      if (std::isnan(b.bottom_phase[c])) all = false;
      else ph.push_back(b.bottom_phase[c]);
    }
    if (!all || circular_spread(ph) >= kSyncSpread) break;
    synced_from = c;
  }
  std::printf("fig1: bottom-impact phases of %d beads within %.0e rad from period %d on\n", kBeads, kSyncSpread,
              synced_from);
  REQUIRE(synced_from >= 0);
  REQUIRE(synced_from <= kPeriods - kSteadyPeriods);

  // n = 1: exactly one bottom and one top impact per period, for every bead, once synchronized.
  for (int i = 0; i < kBeads; ++i)
    for (int c = kPeriods - kSteadyPeriods; c < kPeriods; ++c) {
      INFO("bead " << i << " period " << c);
      REQUIRE(beads[i].bottom[c] == 1);
      REQUIRE(beads[i].top[c] == 1);
    }

  // The common orbit is a fixed point of the one-period return map, and satisfies the
  // paper's constraints: V_n < 0 at the bottom impact, the bead hits the top plate while
  // approaching it.
  const BounceEvent& ev = last_bottom[0];
  REQUIRE(ev.v_before < 0.0);
  const ReturnMapResult r = engine.return_map(ev.v_before, ev.phase());
  REQUIRE(r.ok());
  REQUIRE(r.top_impacts == 1);
  CHECK(r.velocity == Approx(ev.v_before).epsilon(kFixedPointTol));
  CHECK(std::abs(std::remainder(r.phase - ev.phase(), kTwoPi)) <= kFixedPointTol);
  CHECK(r.phase - ev.phase() == Approx(kTwoPi).epsilon(kFixedPointTol));  // one period later
}
