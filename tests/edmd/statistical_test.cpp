// The paper's results on a smaller box (L = 30, 784 beads: the paper's density), one run
// per case. Slow (~10-25 s each in Release): tagged [long], to be left out under the
// sanitizers.
//  * Fig. 4: once the beads have synchronised with the plates, A-B collisions (beads out
//    of phase) happen at larger angles θ to the horizontal than A-A and B-B ones.
//  * Fig. 6: at Γ = 0.1 (f = 50) the mixture segregates; at Γ = 0.25 it stays mixed.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

constexpr double kAnglesUntil = 6.0;   // Fig. 4's angles: a short run
constexpr double kSegregateBy = 20.0;  // Fig. 6's two cases are told apart by then

SegregationOptions segregation_options() {
  SegregationOptions o;  // tiles of 3, M = 199 relabellings, threshold S/S_relabelled > 2
  o.interval = 5.0;
  return o;
}

}  // namespace

TEST_CASE("statistical: at Γ = 0.1, A-B collisions are steeper (Fig. 4) and the mixture segregates (Fig. 6)",
          "[statistical][long]") {
  const SystemParams p = edmd::test::small_paper_bilayer();
  REQUIRE(p.drive.amplitude == 0.1);
  Simulation sim(p);
  CollisionAngleOptions ao;
  ao.start = 1.0;  // after the initial transient (~50 periods): the beads have synchronised
  CollisionAngleObserver angles(2, ao);
  SegregationObserver seg(p, segregation_options());
  sim.add_observer(&angles);
  sim.add_observer(&seg);

  REQUIRE(sim.run_until(kAnglesUntil) == RunStatus::Completed);
  const double deg = 180.0 / std::numbers::pi;
  const double aa = angles.mean_angle(angles.pair_index(0, 0));
  const double bb = angles.mean_angle(angles.pair_index(1, 1));
  const double ab = angles.mean_angle(angles.pair_index(0, 1));
  WARN("Fig. 4 at t = " << kAnglesUntil << ": mean θ A-A " << aa * deg << "°, B-B " << bb * deg << "°, A-B "
                        << ab * deg << "° (" << angles.total(0) << ", " << angles.total(2) << ", " << angles.total(1)
                        << " collisions)");
  REQUIRE(angles.total(0) > 1000);
  REQUIRE(angles.total(1) > 1000);
  REQUIRE(angles.total(2) > 1000);
  CHECK(ab > aa);
  CHECK(ab > bb);

  REQUIRE(sim.run_until(kSegregateBy) == RunStatus::Completed);
  CHECK(sim.counters().contact_failures == 0);
  const Verdict v = seg.verdict();
  for (const auto& s : seg.samples())
    INFO("t = " << s.time << ": S = " << s.statistic << ", S_relabelled = " << s.relabelled_mean);
  WARN("Fig. 6, Γ = 0.1 at t = " << kSegregateBy << ": " << v.report() << "; " << sim.report());
  CHECK(v.segregated);
  CHECK(sim.check_invariants().ok());
}

TEST_CASE("statistical: at Γ = 0.25 the mixture stays mixed (Fig. 6)", "[statistical][long]") {
  SystemParams p = edmd::test::small_paper_bilayer();
  p.drive.amplitude = 0.25;
  Simulation sim(p);
  SegregationObserver seg(p, segregation_options());
  sim.add_observer(&seg);
  REQUIRE(sim.run_until(kSegregateBy) == RunStatus::Completed);
  CHECK(sim.counters().contact_failures == 0);
  const Verdict v = seg.verdict();
  WARN("Fig. 6, Γ = 0.25 at t = " << kSegregateBy << ": " << v.report() << "; " << sim.report());
  CHECK_FALSE(v.segregated);
  // Mixed: S near a random mixture's (the segregated case reaches ~3x it by then).
  CHECK(v.ratio < 1.5);
  CHECK(sim.check_invariants().ok());
}
