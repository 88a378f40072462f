// N = 1: the simulator's single bead between the plates is core's one-bead problem. Its
// plate impacts (times, phases, velocities) must be core's BounceEngine's, started from
// the same initial state, to round-off, over many periods.
//
// The two codes round differently (edmd keeps a rebased clock and re-predicts at every
// reorder, core keeps (cycle, fraction)), so they agree to round-off only where the
// bead's motion is not chaotic: at the paper's drive (Γ = 0.1, f = 50) the bead locks
// onto an attracting periodic orbit for ε = 0.5 and 0.8, and at Γ = 0.05 it chatters and
// rides once per period. (At Γ = 0.02-0.03 with ε = 0.3-0.5 the motion is chaotic and
// the two runs part after ~50 impacts, as round-off grows by ~x3 per impact: not a bug.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::kTwoPi;

namespace {

// Tolerances, each the README's claim (or the measured figure where it claims none) with
// a margin of 3 for other compilers and math libraries. Times: compared as period counts
// (~2000), whose own representation is good to ulp(2000) = 2.3e-13 T; on an attracting
// orbit the per-impact contact brackets (4e-16 T) do not accumulate. Measured 2026-12-18:
// at most 2.27e-13 T (one ulp), the README's "3e-13 T".
constexpr double kPlatformMargin = 3.0;
constexpr double kTimeClaimPeriods = 3e-13;
constexpr double kTimeTolPeriods = kPlatformMargin * kTimeClaimPeriods;
// Phases are reduced (edmd: ωt on the rebased clock; core: 2π·fraction): both good to a
// few ulps of 2π, plus the contact brackets. Measured: up to 1.1e-13 rad (ε = 0.8).
constexpr double kPhaseTol = kPlatformMargin * 1.2e-13;
// Velocities relative to the velocity scale Γω + gT (plate speed, velocity gained in a
// period): measured differences up to 7.4e-14 of it.
constexpr double kVelocityRelTol = kPlatformMargin * 8e-14;

struct Impacts : Observer {
  bool wants_plates() const override { return true; }
  void on_plate(const PlateImpact& p) override { out.push_back(p); }
  std::vector<PlateImpact> out;
};

SystemParams one_bead(double gamma, double eps, double tc, std::uint64_t seed) {
  SystemParams p = paper_bilayer();
  p.drive.amplitude = gamma;
  p.box = 10.0;
  p.restitution = edmd::test::single_species(eps);
  p.counts = {1};
  p.tc = tc;
  p.seed = seed;
  return p;
}

struct Run {
  std::vector<PlateImpact> impacts;
  Counters counters;
  Simulation::BeadView start{};
};

Run run_edmd(const SystemParams& p, double periods) {
  Simulation sim(p);
  Run r;
  r.start = sim.bead(0);
  Impacts log;
  sim.add_observer(&log);
  REQUIRE(sim.run_until(periods * p.period()) == RunStatus::Completed);
  r.impacts = std::move(log.out);
  r.counters = sim.counters();
  return r;
}

std::vector<core::BounceEvent> run_core(const SystemParams& p, const Simulation::BeadView& b0, double periods) {
  const core::BounceEngine engine(bead_plate_params(p));
  core::BeadState state = engine.flying(b0.z, b0.vz, core::Instant{});
  core::RunSummary summary;
  const auto events = engine.events(state, periods, &summary);
  REQUIRE(summary.status == core::RunStatus::Completed);
  std::vector<core::BounceEvent> impacts;
  std::copy_if(events.begin(), events.end(), std::back_inserter(impacts),
               [](const core::BounceEvent& e) { return e.kind == core::EventKind::Impact; });
  return impacts;
}

void compare_with_core(const SystemParams& p, double periods, std::size_t min_impacts) {
  const Run r = run_edmd(p, periods);
  CHECK(r.counters.contact_failures == 0);
  CHECK(r.counters.pair == 0);
  CHECK(r.counters.tc_plate == 0);  // tc = 0 here: TC never acts
  const auto impacts = run_core(p, r.start, periods);
  REQUIRE(impacts.size() >= min_impacts);
  // The last impact may fall either side of the end by round-off.
  const std::size_t n = std::min(impacts.size(), r.impacts.size());
  REQUIRE(std::max(impacts.size(), r.impacts.size()) - n <= 1);

  const core::PlateMotion plates{p.drive.amplitude, p.drive.omega(), p.room};
  const double v_scale = plates.amplitude * plates.omega + p.gravity * p.period();
  const double eps = p.restitution.plate[0];
  double worst_t = 0, worst_phase = 0, worst_v = 0;
  std::int64_t rides = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const PlateImpact& e = r.impacts[k];
    const core::BounceEvent& c = impacts[k];
    INFO("impact " << k << " at t = " << e.time << " on the " << core::to_string(e.plate) << " plate");
    REQUIRE(e.plate == c.plate);
    CHECK_FALSE(e.tc_acted);
    const double dt = std::abs(e.time / p.period() - c.time.periods());
    const double dphase = std::abs(std::remainder(e.phase - c.phase(), kTwoPi));
    CHECK(dt <= kTimeTolPeriods);
    CHECK(dphase <= kPhaseTol);
    CHECK(std::abs(e.v_before - c.v_before) <= kVelocityRelTol * v_scale);
    CHECK(std::abs(e.plate_velocity - c.plate_velocity) <= kVelocityRelTol * v_scale);
    if (e.starts_riding) {
      // edmd rides from this impact; core chatters for the remaining (< 1e-7 T) sequence
      // first: its v_after exceeds the plate's by the leaving speed w, where the remaining
      // time 2w/(|a|(1-ε)) <= 1e-7 T and |a| <= g + Γω².
      ++rides;
      CHECK(e.v_after == e.plate_velocity);
      const double w_max = 1e-7 * p.period() * (p.gravity + plates.amplitude * plates.omega * plates.omega) *
                           (1.0 - eps) / 2.0;
      CHECK(std::abs(c.v_after - c.plate_velocity) <= w_max * (1.0 + 1e-12) + kVelocityRelTol * v_scale);
    } else {
      CHECK(std::abs(e.v_after - c.v_after) <= kVelocityRelTol * v_scale);
    }
    worst_t = std::max(worst_t, dt);
    worst_phase = std::max(worst_phase, dphase);
    worst_v = std::max({worst_v, std::abs(e.v_before - c.v_before) / v_scale});
  }
  CHECK(r.counters.ride_starts == rides);
  INFO("");
  WARN("Γ " << p.drive.amplitude << ", ε " << eps << ", seed " << p.seed << ": " << n << " impacts (" << rides
            << " rides); worst |Δt| " << worst_t << " T, |Δφ| " << worst_phase << " rad, |Δv|/scale " << worst_v);
}

}  // namespace

TEST_CASE("one bead at the paper's drive: plate impacts match core's BounceEngine", "[one_bead]") {
  const double eps = GENERATE(0.5, 0.8);
  const std::uint64_t seed = GENERATE(1u, 2u, 3u);
  // 2000 periods, ~4000 impacts (one on each plate per period once locked).
  compare_with_core(one_bead(0.1, eps, 0.0, seed), 2000.0, 3000);
}

TEST_CASE("one bead that chatters and rides every period: impacts match core's", "[one_bead]") {
  // Γω² = 4935 > g: the bead rides the bottom plate and is let go at sin φ = g/(Γω²)
  // each period (ε = 0: every impact ends the flight; ε = 0.3: a chattering sequence).
  const double eps = GENERATE(0.0, 0.3);
  compare_with_core(one_bead(0.05, eps, 0.0, 1), 500.0, 250);
}

TEST_CASE("one bead: the default TC duration never acts, the run is the tc = 0 run", "[one_bead]") {
  const double eps = GENERATE(0.5, 0.8);
  const Run with_tc = run_edmd(one_bead(0.1, eps, 1e-5, 4), 500.0);
  const Run without = run_edmd(one_bead(0.1, eps, 0.0, 4), 500.0);
  CHECK(with_tc.counters.tc_plate == 0);
  CHECK(with_tc.counters.ride_starts == 0);
  REQUIRE(with_tc.impacts.size() == without.impacts.size());
  REQUIRE(with_tc.impacts.size() > 500);
  for (std::size_t k = 0; k < with_tc.impacts.size(); ++k) {
    INFO("impact " << k);
    CHECK_FALSE(with_tc.impacts[k].tc_acted);
    CHECK(with_tc.impacts[k].time == without.impacts[k].time);
    CHECK(with_tc.impacts[k].v_after == without.impacts[k].v_after);
  }
}
