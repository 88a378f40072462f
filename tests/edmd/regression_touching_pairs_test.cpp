// Regressions: pairs of beads in contact, found by the ε = 0 and riding-bead runs of
// simulation_test.
//
// 1. A pair that just collided with ε = 0 touches with a normal speed that is zero but
//    for rounding; half the time the rounding says "approaching", and the predictor
//    collided it again at once, at the same instant. With ε = 0 (tc = 0), or with TC's
//    ε = 1 on that zero speed, this repeated for ever: run_until never returned.
//    Fixed by a slop in pair_collision_time / riding_pair_time (kTouchSlop): a touching
//    pair collides at once only if it approaches faster than rounding.
// 2. A bead that collided and then began to ride its plate while touching its partner
//    was predicted never to meet it again (touching and receding now), but the plate
//    carries it along a curve and back into the partner: beads passed into each other
//    (overlaps ~1e-2 within 0.01 time units at ε = 0). Fixed in riding_pair_time: such a
//    pair is looked at again a little later.
// 3. (Found by reading; no run was found where it bit, so the second case below guards
//    it rather than reproduces it.) riding_pair_time's step budget could run out before
//    its horizon; it returned the time reached, which scan_cell took for a collision
//    with that partner: a collision between beads not in contact. Fixed: a Recheck.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/kernels.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

// Bead distance at every pair collision, read from the simulation during the event.
class ContactCheck : public Observer {
 public:
  explicit ContactCheck(const Simulation& sim) : sim_(sim) {}
  bool wants_pairs() const override { return true; }
  void on_pair(const PairCollision& c) override {
    const auto a = sim_.bead(index(c.i)), b = sim_.bead(index(c.j));
    const double L = sim_.params().box;
    const double dx = minimum_image(b.x - a.x, L), dy = minimum_image(b.y - a.y, L), dz = b.z - a.z;
    worst = std::max(worst, std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - 1.0));
    ++pairs;
  }
  double worst = 0.0;          ///< largest |distance - 1| at a collision
  std::int64_t pairs = 0;

 private:
  std::uint32_t index(std::uint32_t id) {
    auto it = where_.find(id);
    if (it == where_.end() || sim_.bead(it->second).id != id) {  // beads are re-sorted now and then
      where_.clear();
      for (std::uint32_t k = 0; k < sim_.size(); ++k) where_[sim_.bead(k).id] = k;
      it = where_.find(id);
    }
    return it->second;
  }
  const Simulation& sim_;
  std::unordered_map<std::uint32_t, std::uint32_t> where_;
};

// Contacts at a collision are within this of 1 diameter: collision times are exact to a
// few ulps of the rebased clock, times speeds ~60 (1e-14), plus the riding-pair root
// bracket 1e-15 T; a collision "at a distance" is off by ~1e-2 or more. A bead pressed
// onto a riding one (common at ε = 0) is resolved by a chain of TC-elastic collisions,
// each up to kProbeOverlap (1e-10) deep; since regression_pressed_on_riding_test's fix the
// chain keeps its depth (measured: 1.6e-11 deepest at ε = 0), so such contacts are held
// to kContactTol too, 1e7 below the bug's 1e-2. (The chain used to drift to 3e-8.)
constexpr double kContactTol = 1e-9;
constexpr double kPressedOverlapTol = kContactTol;

SystemParams inelastic_a(double tc) {
  SystemParams p = edmd::test::small_paper_bilayer();
  p.restitution.plate[0] = 0.0;
  p.restitution.pair[0][0] = 0.0;
  p.tc = tc;
  return p;
}

}  // namespace

TEST_CASE("regression: ε = 0 pairs do not collide again at the same instant, and do not overlap",
          "[regression]") {
  const double tc = GENERATE(1e-5, 0.0);
  const double until = tc > 0.0 ? 0.01 : 0.003;  // both hung before the fix (at t ≈ 0.0023 and 0.0016)
  Simulation sim(inelastic_a(tc));
  // A run that repeats one collision for ever fails on the budget instead of hanging.
  edmd::test::EventLog log(5'000'000);
  ContactCheck contacts(sim);
  sim.add_observer(&log);
  sim.add_observer(&contacts);
  for (int k = 1; k <= 10; ++k) {
    REQUIRE(sim.run_until(until * k / 10) == RunStatus::Completed);
    const InvariantReport r = sim.check_invariants(kPressedOverlapTol);
    INFO("tc = " << tc << ", t = " << sim.time() << ": " << r.report());
    REQUIRE(r.ok());
  }
  INFO(sim.report());
  CHECK(contacts.pairs > 100);
  CHECK(contacts.worst <= kPressedOverlapTol);
  CHECK(log.backwards == 0);
}

TEST_CASE("regression: every pair collision is between beads in contact (riding beads, thin gap)",
          "[regression]") {
  // H = 0.05: beads ride, chatter and collide within a thin gap; riding-pair predictions
  // run long and used to run out of steps.
  SystemParams p = edmd::test::small_paper_bilayer();
  p.room = 0.05;
  Simulation sim(p);
  ContactCheck contacts(sim);
  sim.add_observer(&contacts);
  REQUIRE(sim.run_until(0.5) == RunStatus::Completed);
  INFO(sim.report());
  CHECK(sim.counters().ride_starts > 1000);
  CHECK(contacts.pairs > 1000);
  CHECK(contacts.worst <= kContactTol);
  CHECK(sim.check_invariants().ok());
}
