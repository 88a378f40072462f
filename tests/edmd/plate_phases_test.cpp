// PlatePhaseObserver: phases binned over [0, 2π) per species and plate, the start time,
// validation, checkpointing, and a run whose impacts it counts.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <sstream>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {
using core::kTwoPi;

PlateImpact impact(double phase, std::uint8_t species, core::Plate plate, double time = 1.0) {
  PlateImpact p;
  p.phase = phase;
  p.species = species;
  p.plate = plate;
  p.time = time;
  return p;
}

std::int64_t sum(const std::vector<std::int64_t>& v) { return std::accumulate(v.begin(), v.end(), std::int64_t{0}); }
}  // namespace

TEST_CASE("plate phases: binning per species and plate", "[plate_phases]") {
  PlatePhaseObserver obs(2, 8, 0.0);  // 45° bins
  CHECK(obs.bins() == 8);
  const double bin = kTwoPi / 8;
  obs.on_plate(impact(0.0, 0, core::Plate::Bottom));                            // bin 0
  obs.on_plate(impact(2.5 * bin, 0, core::Plate::Bottom));                      // bin 2
  obs.on_plate(impact(2.5 * bin, 0, core::Plate::Top));                         // bin 2, top
  obs.on_plate(impact(std::nextafter(kTwoPi, 0.0), 1, core::Plate::Bottom));    // the last bin
  obs.on_plate(impact(7.5 * bin, 1, core::Plate::Top));
  obs.on_plate(impact(7.5 * bin, 1, core::Plate::Top));
  CHECK(obs.counts(0, core::Plate::Bottom) == std::vector<std::int64_t>{1, 0, 1, 0, 0, 0, 0, 0});
  CHECK(obs.counts(0, core::Plate::Top) == std::vector<std::int64_t>{0, 0, 1, 0, 0, 0, 0, 0});
  CHECK(obs.counts(1, core::Plate::Bottom) == std::vector<std::int64_t>{0, 0, 0, 0, 0, 0, 0, 1});
  CHECK(obs.counts(1, core::Plate::Top) == std::vector<std::int64_t>{0, 0, 0, 0, 0, 0, 0, 2});
}

TEST_CASE("plate phases: impacts before `start` are ignored", "[plate_phases]") {
  PlatePhaseObserver obs(1, 4, 0.5);
  obs.on_plate(impact(1.0, 0, core::Plate::Bottom, 0.4999));
  CHECK(sum(obs.counts(0, core::Plate::Bottom)) == 0);
  obs.on_plate(impact(1.0, 0, core::Plate::Bottom, 0.5));
  CHECK(sum(obs.counts(0, core::Plate::Bottom)) == 1);
}

TEST_CASE("plate phases: validation and checkpoint", "[plate_phases]") {
  CHECK_THROWS_AS(PlatePhaseObserver(2, 1, 0.0), core::ParameterError);
  try {
    PlatePhaseObserver obs(2, 10, -1.0);
    FAIL("accepted a negative start");
  } catch (const core::ParameterError& e) {
    CHECK(e.name() == "observe.plate_phases.start");
  }
  PlatePhaseObserver obs(2, 10, 0.0);
  for (int k = 0; k < 40; ++k)
    obs.on_plate(impact(0.15 * k, std::uint8_t(k % 2), k % 3 ? core::Plate::Bottom : core::Plate::Top));
  std::stringstream buf;
  obs.save(buf);
  PlatePhaseObserver copy(2, 10, 0.0);
  copy.load(buf);
  for (std::size_t s = 0; s < 2; ++s)
    for (const auto plate : {core::Plate::Bottom, core::Plate::Top}) CHECK(copy.counts(s, plate) == obs.counts(s, plate));
}

TEST_CASE("plate phases: a run's impacts are all counted, on the plate they hit", "[plate_phases]") {
  const SystemParams p = edmd::test::small_paper_bilayer(12.0, 100);
  Simulation sim(p);
  PlatePhaseObserver obs(2, 36, 0.0);
  sim.add_observer(&obs);
  sim.run_until(0.4);
  const Counters& c = sim.counters();
  const std::int64_t bottom = sum(obs.counts(0, core::Plate::Bottom)) + sum(obs.counts(1, core::Plate::Bottom));
  const std::int64_t top = sum(obs.counts(0, core::Plate::Top)) + sum(obs.counts(1, core::Plate::Top));
  CHECK(bottom == c.bottom);
  CHECK(top == c.top);
  CHECK(bottom > 100);
  CHECK(top > 100);
}
