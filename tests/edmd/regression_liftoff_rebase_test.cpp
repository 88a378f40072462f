// Regression: a riding bead's lift-off instant, predicted before a rebase and shifted by
// -T at it, rounds; it could land an ulp before the plate lets go. The bead then flew
// from a plate still pressing it, and the contact solver (rightly) reported an impact at
// once: a phantom impact with zero approach speed at every such lift-off, reported to
// observers (a spike at the lift-off phase in the plate-phase histogram), counted, and
// followed by a new ride. At Γ = 0.05, ε = 0 it happened at most lift-offs.
// Fixed in Simulation::lift_off: a lift-off whose plate still presses is predicted again.
#include <catch2/catch.hpp>

#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {
struct Impacts : Observer {
  bool wants_plates() const override { return true; }
  void on_plate(const PlateImpact& p) override { out.push_back(p); }
  std::vector<PlateImpact> out;
};
}  // namespace

TEST_CASE("regression: no phantom zero-speed impact when a lift-off straddles a rebase", "[regression]") {
  const double eps = GENERATE(0.0, 0.3);
  SystemParams p = paper_bilayer();
  p.drive.amplitude = 0.05;  // Γω² ≈ 5g: the bead rides the bottom plate once a period
  p.box = 10.0;
  p.restitution = edmd::test::single_species(eps);
  p.counts = {1};
  p.tc = 0.0;
  Simulation sim(p);
  Impacts log;
  sim.add_observer(&log);
  constexpr double kPeriods = 200.0;
  REQUIRE(sim.run_until(kPeriods * p.period()) == RunStatus::Completed);
  const Counters& c = sim.counters();
  // The orbit rides once every two periods.
  REQUIRE(c.liftoff >= std::int64_t(kPeriods / 2) - 2);
  for (const PlateImpact& e : log.out) {
    INFO("impact at t = " << e.time << ", phase " << e.phase);
    // Every impact approaches its plate: a real one has a positive approach speed.
    const double approach = e.plate == core::Plate::Bottom ? e.plate_velocity - e.v_before : e.v_before - e.plate_velocity;
    CHECK(approach > 0.0);
  }
  // One ride per lift-off (the last ride may still go on at the end), not two.
  CHECK(c.ride_starts - c.liftoff <= 1);
  CHECK(c.ride_starts - c.liftoff >= 0);
}
