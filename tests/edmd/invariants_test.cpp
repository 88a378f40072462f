// check_invariants() is what every long-run test relies on, so it must itself be able to
// fail: each case breaks one invariant on purpose (by editing a checkpoint, as the
// simulator has no setters) and asks the checker to find it, next to the unbroken control.
#include <catch2/catch.hpp>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

// Offset of bead i's field `field` (0 x, 1 y, 2 z, 3 vx, 4 vy, 5 vz) in Simulation::save's
// layout: the header, then the size-prefixed bead array.
std::size_t bead_field(std::uint32_t i, int field) {
  return test::kCheckpointHeader + 8 + i * sizeof(Bead) + std::size_t(field) * sizeof(double);
}

// The checkpoint of `sim` with `edit` applied to its bytes, loaded into a fresh simulation.
template <class Edit>
InvariantReport check_edited(const SystemParams& p, const std::vector<InitialBead>& beads, Edit&& edit) {
  Simulation sim(p, beads);
  std::stringstream out;
  sim.save(out);
  std::string bytes = out.str();
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + test::kCheckpointHeader, 8);
  REQUIRE(n == beads.size());  // else the layout changed: update bead_field()
  edit(bytes);
  Simulation edited(p, beads);
  std::stringstream in(bytes);
  edited.load(in);
  return edited.check_invariants();
}

void set_double(std::string& bytes, std::size_t at, double value) { std::memcpy(bytes.data() + at, &value, 8); }

// Two beads in a periodic cube of side ~4.7 (cells of ~1.2), 0.23 apart along x, in
// neighbouring cells, moving apart at 0.1 each: nothing happens before t ~ 6.
SystemParams two_bead_cube() { return elastic_cube(2, 0.01); }
std::vector<InitialBead> moving_apart() {
  return {{1.77, 1.77, 1.77, -0.1, 0.0, 0.0, 0}, {3.0, 1.77, 1.77, 0.1, 0.0, 0.0, 0}};
}

}  // namespace

TEST_CASE("invariants: the unedited checkpoint passes", "[invariants]") {
  const InvariantReport r = check_edited(two_bead_cube(), moving_apart(), [](std::string&) {});
  INFO(r.report());
  CHECK(r.ok());
}

TEST_CASE("invariants: a collision the queue does not hold is a missed event", "[invariants]") {
  // Reversed velocities: the beads now meet at t = 0.23 / 0.2 = 1.15, before either
  // bead's queued cell crossing (~5.9), which was predicted for the old velocities.
  const InvariantReport r = check_edited(two_bead_cube(), moving_apart(), [](std::string& b) {
    set_double(b, bead_field(0, 3), 0.1);
    set_double(b, bead_field(1, 3), -0.1);
  });
  INFO(r.report());
  CHECK(r.missed == 2);  // each bead's fresh prediction finds it
  CHECK(r.overlaps == 0);
  CHECK_FALSE(r.ok());
}

TEST_CASE("invariants: overlapping beads are found, with their depth", "[invariants]") {
  // Bead 1 moved to 0.6 from bead 0, staying in its cell (cells are ~1.18 wide).
  const InvariantReport r = check_edited(two_bead_cube(), moving_apart(),
                                         [](std::string& b) { set_double(b, bead_field(1, 0), 1.77 + 0.6); });
  INFO(r.report());
  CHECK(r.overlaps == 1);
  CHECK(r.max_overlap == Approx(0.4).epsilon(1e-12));
  CHECK_FALSE(r.ok());
}

TEST_CASE("invariants: a bead beyond a plate is found, with its depth", "[invariants]") {
  SystemParams p = paper_bilayer();
  p.box = 5.0;
  p.counts = {2, 0};
  // z is the centre's height above where it touches the bottom plate at its mean position.
  const std::vector<InitialBead> beads = {{1.5, 2.5, 0.2, 0.0, 0.0, 0.0, 0}, {3.5, 2.5, 0.2, 0.0, 0.0, 0.0, 0}};
  const InvariantReport control = check_edited(p, beads, [](std::string&) {});
  INFO(control.report());
  REQUIRE(control.ok());
  // Bead 0 lowered by 0.25: 0.05 below the plate at t = 0 (phase 0: the plate at its mean).
  Simulation probe(p, beads);
  const double z0 = probe.bead(0).z;
  const InvariantReport r =
      check_edited(p, beads, [&](std::string& b) { set_double(b, bead_field(0, 2), z0 - 0.25); });
  INFO(r.report());
  CHECK(r.outside == 1);
  CHECK(r.max_plate_penetration == Approx(0.05).epsilon(1e-9));
  CHECK_FALSE(r.ok());
}
