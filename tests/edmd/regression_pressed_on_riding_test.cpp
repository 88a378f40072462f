// Regressions: a bead pressed onto a riding bead (found by the ε = 0, Γω² < g scenes of
// the extreme-case runs: every bead ends on the bottom plate, and falling beads land on
// the riding ones).
//
// 1. A riding bead hit by a flyer was set flying into its plate, bounced off it (TC made
//    that bounce elastic) and rode again. The flyer had handed it nearly all of its
//    normal velocity, and the plate took it: a restitution near 0 for the flyer whatever ε,
//    TC included, so the pair collapsed. The chain of collisions then ran at the period
//    of riding_pair_time's pressed-contact probe, each up to kProbeOverlap deep, and the
//    overlap grew from bounce to bounce: 9e-9 for two beads at ε = 0.5, 1e-8 to 1e-7 at
//    ε = 0 in the bilayer, failing check_invariants at 1e-9 (as one in ~1000 fine checks
//    did even at the paper's parameters). Fixed: a riding bead is held by its plate in a
//    pair collision (core::pair_impact_held); the flyer rebounds from bead and plate.
// 2. A pair already overlapping by a probe's depth was met again only at contact depth 0
//    from below, one probe later and deeper: now it meets again at the depth it has.
// 3. check_invariants counted such a pressed contact, collided a little late by design,
//    as a missed event; it now checks its overlap instead (for a pair touching and closing
//    no faster than a probe's wait allows; any faster approach is still a missed event).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

// check_invariants' default: a pressed contact's overlap is bounded by kProbeOverlap
// (1e-10); the bug drifted to 1e-8 and beyond.
constexpr double kTolerance = 1e-9;
// Γ = 0.005 at f = 50: Γω² = 493 < g = 980, so beads ride the bottom plate for ever.
constexpr double kLowGamma = 0.005;

SystemParams two_beads(double eps) {
  SystemParams p = paper_bilayer();
  p.box = 5.0;
  p.counts = {2, 0};
  p.drive.amplitude = kLowGamma;
  p.restitution.plate = {eps, eps};
  p.restitution.pair = {{eps, eps}, {eps, eps}};
  return p;
}

// Bead 0 at rest just above the bottom plate (it lands and rides); bead 1 leaning on it
// from the side and above, 0.4 diameters higher, falling slowly.
std::vector<InitialBead> leaning_pair() {
  const double dz = 0.4, gap = 1e-3;
  InitialBead low{2.0, 2.5, gap, 0, 0, 0, 0};
  InitialBead high{2.0 + std::sqrt(1.0 - dz * dz) + gap, 2.5, gap + dz, 0, 0, -0.1, 0};
  return {low, high};
}

// The deepest overlap over `checks` evenly spaced checks, each of which must pass.
double deepest_over_checks(Simulation& sim, double until, int checks) {
  double deepest = 0.0;
  for (int k = 1; k <= checks; ++k) {
    REQUIRE(sim.run_until(until * k / checks) == RunStatus::Completed);
    const InvariantReport r = sim.check_invariants(kTolerance);
    INFO("t = " << sim.time() << ": " << r.report());
    REQUIRE(r.ok());
    deepest = std::max(deepest, r.max_overlap);
  }
  return deepest;
}

}  // namespace

TEST_CASE("regression: a bead leaning on a riding bead slides off without collapsing onto it", "[regression]") {
  Simulation sim(two_beads(0.5), leaning_pair());
  const double deepest = deepest_over_checks(sim, 0.1, 200);
  INFO(sim.report() << "; deepest overlap " << deepest);
  // Measured: 710 pair collisions (TC makes the late ones elastic) before it lands beside
  // the other bead; the collapse took 27,308. A tenth of that is the budget.
  CHECK(sim.counters().pair < 2700);
  CHECK(sim.counters().pair > 10);
  for (std::uint32_t i = 0; i < 2; ++i) CHECK(sim.bead(i).motion == Motion::RidingBottom);
}

TEST_CASE("regression: at ε = 0 a bead pressed onto a riding bead does not sink into it", "[regression]") {
  Simulation sim(two_beads(0.0), leaning_pair());
  const double deepest = deepest_over_checks(sim, 0.1, 200);
  INFO(sim.report());
  CHECK(deepest <= kTolerance);
}

TEST_CASE("regression: ε = 0 beads settling on riding ones keep every invariant", "[regression]") {
  // The small paper bilayer with species A at ε = 0, the plates below g: before the fix,
  // 53 of 100 checks failed by t = 0.04, overlaps reaching 1.1e-8.
  SystemParams p = edmd::test::small_paper_bilayer(15.0, 196);
  p.drive.amplitude = kLowGamma;
  p.restitution.plate[0] = 0.0;
  p.restitution.pair[0][0] = 0.0;
  Simulation sim(p);
  const double deepest = deepest_over_checks(sim, 0.04, 100);
  INFO(sim.report());
  CHECK(deepest <= kTolerance);
  CHECK(sim.counters().tc_pair > 1000);  // the pressed contacts were there
}

// What came after the fix: the collision-angle statistics (Fig. 4) must know which pair
// collisions had a bead held by its plate, whose energy ratio is not the two-bead law's.
TEST_CASE("regression: collisions with a riding bead are flagged held, and only those", "[regression]") {
  struct Tally : Observer {
    bool wants_pairs() const override { return true; }
    void on_pair(const PairCollision& c) override {
      ++all;
      held += c.held;
      // A held bead's vertical velocity is its plate's, untouched by the collision.
      if (c.held) unchanged_vz += c.vi_before[2] == c.vi_after[2] || c.vj_before[2] == c.vj_after[2];
    }
    std::int64_t all = 0, held = 0, unchanged_vz = 0;
  } tally;
  Simulation sim(two_beads(0.5), leaning_pair());
  sim.add_observer(&tally);
  REQUIRE(sim.run_until(0.1) == RunStatus::Completed);
  INFO(sim.report());
  CHECK(tally.all == sim.counters().pair);
  CHECK(tally.held == sim.counters().held_pair);
  CHECK(tally.held > 0);
  CHECK(tally.unchanged_vz == tally.held);
  // Bead 1 first falls onto bead 0 before bead 0 has landed: some collisions are free.
  CHECK(tally.held < tally.all);
}
