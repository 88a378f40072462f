// Regression: in a thin gap (H -> 0) a bead bounced between the plates for ever. Each flight
// across lasted ~H / v, shorter than tc, so the TC model made every impact elastic and the
// bead never lost its speed relative to the plates: 21 M impacts for 20 beads over 0.05 time
// units at H = 1e-6 (15 s), and at H = 1e-9 a run that would take hours (found by a
// robustness probe). Bounces across a gap cannot collapse (a flight lasts at least the gap
// over the speed, and the speed only shrinks), so TC now leaves an impact alone when the
// previous one was on the other plate; the bead loses its relative speed, then rides one
// plate and the other in turn, as a clamped bead should.
#include <catch2/catch.hpp>

#include <cmath>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

SystemParams thin_gap(double room) {
  SystemParams p = paper_bilayer();
  p.counts = {10, 10};
  p.room = room;
  return p;
}

}  // namespace

TEST_CASE("regression: beads in a thin gap move with the plates instead of bouncing for ever", "[regression]") {
  for (const double room : {1e-6, 1e-9}) {
    INFO("H = " << room);
    Simulation sim(thin_gap(room));
    // Measured after the fix: 1.4 k and 0.8 k collisions; the bug took 21 M at H = 1e-6.
    test::EventLog log(50'000);
    sim.add_observer(&log);
    REQUIRE(sim.run_until(0.05) == RunStatus::Completed);
    INFO(sim.report());
    const InvariantReport r = sim.check_invariants();
    INFO(r.report());
    CHECK(r.ok());
    CHECK(sim.counters().ride_starts >= 20);  // every bead ends up carried by a plate
    CHECK(sim.counters().contact_failures == 0);
    CHECK(log.backwards == 0);  // what the log collects, asserted
    CHECK(log.non_finite == 0);
    CHECK(log.bad_phase == 0);
    // Squeezed in a gap H, a bead's speed relative to the plates is at most sqrt(2 a H),
    // a = g + Γω² bounding the relative acceleration; twice that for rounding's sake.
    const auto& p = sim.params();
    const double omega = p.drive.omega();
    const double plate_speed = p.drive.amplitude * omega * std::cos(omega * sim.time());
    const double bound = 2.0 * std::sqrt(2.0 * (p.gravity + p.drive.amplitude * omega * omega) * room);
    for (std::uint32_t i = 0; i < sim.size(); ++i) CHECK(std::abs(sim.bead(i).vz - plate_speed) <= bound);
  }
}
