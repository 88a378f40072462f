// edmd::kTrajectoryRevision against a pinned run: phase-diagram reuses finished runs across
// builds of one trajectory revision (its checkpoints carry the revision, not the program's
// version), so a change that moves any bit of a trajectory must bump it. This pins the final
// state of a short paper bilayer run (rough beads too, so the tangential noise's stream is
// covered) to the hash it had at this revision.
//
// When this fails after a deliberate change of the physics or its arithmetic: bump
// kTrajectoryRevision in edmd/simulation.hpp and set kPinned below to the new hashes the
// failure prints (for the new revision). When it fails otherwise, something moved the
// trajectories by accident.
#include <catch2/catch.hpp>

#include <cstring>

#include "edmd/support.hpp"
#include "syncseg/edmd/serialize.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using namespace syncseg::edmd::test;

namespace {
struct Pinned {
  std::uint32_t revision;
  std::uint64_t smooth, rough;
};
constexpr Pinned kPinned{1, 0x8d757d38cddd90ebull, 0x1550e46612781ea9ull};

std::uint64_t final_state_hash(double roughness) {
  SystemParams p = small_paper_bilayer(10.0, 80, 11);
  p.roughness = roughness;
  Simulation sim(p);
  REQUIRE(sim.run_until(1.5) == RunStatus::Completed);
  Fnv1a h;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const Simulation::BeadView b = sim.bead(i);
    for (const double x : {b.x, b.y, b.z, b.vx, b.vy, b.vz}) h.add_bytes(&x, sizeof x);
    h.add_bytes(&b.id, sizeof b.id);
  }
  const std::int64_t events = sim.counters().events();
  h.add_bytes(&events, sizeof events);
  return h.value();
}
}  // namespace

TEST_CASE("trajectory revision: a pinned run ends where it ended at this revision", "[trajectory_revision]") {
  const std::uint64_t smooth = final_state_hash(0.0), rough = final_state_hash(0.3);
  INFO("kTrajectoryRevision = " << kTrajectoryRevision << "; this build's hashes: smooth = 0x" << std::hex << smooth
                                << ", rough = 0x" << rough);
  CHECK(kPinned.revision == kTrajectoryRevision);
  CHECK(smooth == kPinned.smooth);
  CHECK(rough == kPinned.rough);
}
