// SnapshotObserver: frames at the requested times, sorted by id, equal to the state of a
// run stopped at that time; times already past; validation; checkpointing.
#include <catch2/catch.hpp>

#include <sstream>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::kRound;

TEST_CASE("snapshots: frames at the requested times, sorted by id, as a stopped run sees them", "[snapshots]") {
  const SystemParams p = edmd::test::small_paper_bilayer(12.0, 100);
  const std::vector<double> times{0.0, 0.0137, 0.05, 0.2};
  SnapshotObserver obs(times);
  CHECK(obs.next_sample() == 0.0);
  Simulation sim(p);
  sim.add_observer(&obs);
  sim.run_until(0.3);
  REQUIRE(obs.frames().size() == times.size());
  CHECK(obs.next_sample() == std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < times.size(); ++f) {
    const Frame& frame = obs.frames()[f];
    INFO("frame at " << times[f]);
    // The rebased clock: the time is the requested one to a few ulps.
    CHECK(frame.time == Approx(times[f]).margin(8 * kRound));
    REQUIRE(frame.beads.size() == 100);
    for (std::uint32_t k = 0; k < 100; ++k) REQUIRE(frame.beads[k].id == k);
    // A run stopped there has the same beads, bit for bit (sampling does not perturb).
    Simulation stopped(p);
    stopped.run_until(times[f]);
    for (std::uint32_t i = 0; i < stopped.size(); ++i) {
      const auto b = stopped.bead(i);
      const auto& s = frame.beads[b.id];
      CHECK(s.x == b.x);
      CHECK(s.y == b.y);
      CHECK(s.z == b.z);
      CHECK(s.vx == b.vx);
      CHECK(s.vz == b.vz);
      CHECK(s.species == b.species);
    }
  }
}

TEST_CASE("snapshots: times already past are taken at the first chance", "[snapshots]") {
  const SystemParams p = edmd::test::small_paper_bilayer(12.0, 100);
  Simulation sim(p);
  sim.run_until(0.03);
  SnapshotObserver obs({0.01, 0.02, 0.05});
  sim.add_observer(&obs);
  sim.run_until(0.06);
  REQUIRE(obs.frames().size() == 3);
  CHECK(obs.frames()[0].time == Approx(0.03).margin(8 * kRound));
  CHECK(obs.frames()[1].time == Approx(0.03).margin(8 * kRound));
  CHECK(obs.frames()[2].time == Approx(0.05).margin(8 * kRound));
}

TEST_CASE("snapshots: validation and checkpoint", "[snapshots]") {
  CHECK_THROWS_AS(SnapshotObserver({0.2, 0.1}), core::ParameterError);
  try {
    SnapshotObserver obs({-1.0});
    FAIL("accepted a negative time");
  } catch (const core::ParameterError& e) {
    CHECK(e.name() == "observe.snapshots.times");
  }
  CHECK(SnapshotObserver({}).next_sample() == std::numeric_limits<double>::infinity());

  const SystemParams p = edmd::test::small_paper_bilayer(12.0, 100);
  Simulation sim(p);
  SnapshotObserver obs({0.01, 0.02, 0.5});
  sim.add_observer(&obs);
  sim.run_until(0.1);
  std::stringstream buf;
  obs.save(buf);
  SnapshotObserver copy({0.01, 0.02, 0.5});
  copy.load(buf);
  REQUIRE(copy.frames().size() == 2);
  CHECK(copy.next_sample() == 0.5);
  CHECK(copy.frames()[1].time == obs.frames()[1].time);
  CHECK(copy.frames()[1].beads[42].vy == obs.frames()[1].beads[42].vy);
  // A checkpoint with more frames than the scene asks for is refused.
  std::stringstream again;
  obs.save(again);
  SnapshotObserver fewer({0.01});
  CHECK_THROWS_AS(fewer.load(again), std::runtime_error);
}
