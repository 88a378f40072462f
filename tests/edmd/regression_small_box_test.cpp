// Regression: in a box narrower than four cells, pair collisions were missed and beads
// passed into each other (overlaps up to 0.31 diameters; found by a robustness probe: 2
// elastic beads, no gravity, static plates, box 3: 15 of 30 seeds failed their invariant
// checks at box 3, 5 of 30 at 3.5, none at 4). With three cells across, every cell
// neighbours every other, so a cell crossing brings no new cell to scan and a pair meeting
// through the periodic image it was not predicted with goes unseen. Such boxes are now
// refused (kMinBox); the smallest allowed box is exact.
#include <catch2/catch.hpp>

#include <string>

#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

// Elastic beads between static plates without gravity: nothing but free flight and
// collisions, so any failure is the scheduler's.
SystemParams elastic_small_box(double box, std::int64_t beads, std::uint64_t seed) {
  SystemParams p = paper_bilayer();
  p.box = box;
  p.restitution.species = {"A"};
  p.restitution.plate = {1.0};
  p.restitution.pair = {{1.0}};
  p.counts = {beads};
  p.gravity = 0.0;
  p.drive.amplitude = 0.0;
  p.tc = 0.0;
  p.initial_speed = 10.0;
  p.seed = seed;
  return p;
}

}  // namespace

TEST_CASE("regression: a box under four cells across is refused, naming the key and the bound", "[regression]") {
  for (const double box : {3.0, 3.5, 3.999}) {
    INFO("box = " << box);
    bool refused = false;
    try {
      elastic_small_box(box, 2, 1).validate();
    } catch (const core::ParameterError& e) {
      refused = true;
      CHECK(e.name() == "box");
      CHECK(std::string(e.what()).find(">= 4 (four cells across)") != std::string::npos);
    }
    CHECK(refused);
  }
  for (const Geometry g : {Geometry::Bilayer, Geometry::PeriodicCube}) {
    SystemParams p = elastic_small_box(3.5, 2, 1);
    p.geometry = g;
    CHECK_THROWS_AS(p.validate(), core::ParameterError);
  }
}

TEST_CASE("regression: at the smallest box no collision is missed and no beads overlap", "[regression]") {
  constexpr int kSeeds = 30;          // the probe's count; at box 3 half of them failed
  constexpr double kCheckEvery = 0.01;  // ~1 flight across the box at speed 10
  for (const std::int64_t beads : {2, 4}) {
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      Simulation sim(elastic_small_box(kMinBox, beads, seed));
      bool all_ok = true;
      for (int k = 1; k <= 200 && all_ok; ++k) {
        REQUIRE(sim.run_until(kCheckEvery * k) == RunStatus::Completed);
        const InvariantReport r = sim.check_invariants();
        if (!r.ok()) {
          INFO("beads " << beads << ", seed " << seed << ", t = " << sim.time() << ": " << r.report());
          all_ok = false;
        }
      }
      CHECK(all_ok);
    }
  }
}
