// Regression: a sample was stamped with the simulation's clock, base + offset (whole
// rebase intervals plus the time since), which rounds differently from the time it was
// scheduled for: segregation.csv said t = 0.05499999999999999 for the sample due at
// start + 11 * interval = 0.055. Samples are now stamped with their scheduled time.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

TEST_CASE("regression: samples carry the times they were scheduled for, not the clock's rounding of them",
          "[regression]") {
  const SystemParams params = test::small_paper_bilayer(8.0, 48);
  // Sample times that are not multiples of the rebase interval (one period, 0.02): each
  // is reached as k * 0.02 + offset, which for several of these is an ulp off.
  const double interval = GENERATE(0.005, 0.055, 0.011, 0.0037, 0.065);
  SegregationOptions options;
  options.tile = 2.0;
  options.relabellings = 19;
  options.interval = interval;
  options.start = 0.0;
  const std::vector<double> snapshot_times = {0.015, 0.055, 0.07, 0.13, 0.19};
  SegregationObserver segregation(params, options);
  SnapshotObserver snapshots(snapshot_times);
  Simulation sim(params);
  sim.add_observer(&segregation);
  sim.add_observer(&snapshots);
  // Chunks ending between samples and an ulp before them, as simulate's grids of progress
  // ticks and checks (k * (t_end / n)) make them: a sample due a rounding after a chunk's
  // end is taken at that end.
  for (double until : {0.0123, std::nextafter(0.055, 0.0), std::nextafter(0.07, 0.0), 0.1, std::nextafter(0.13, 0.0),
                       0.2})
    REQUIRE(sim.run_until(until) == RunStatus::Completed);

  const auto& samples = segregation.samples();
  REQUIRE(samples.size() == std::size_t((0.2 - options.start) / interval) + 1);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    INFO("sample " << k);
    CHECK(samples[k].time == options.start + double(k) * options.interval);
  }
  REQUIRE(snapshots.frames().size() == snapshot_times.size());
  for (std::size_t k = 0; k < snapshot_times.size(); ++k) CHECK(snapshots.frames()[k].time == snapshot_times[k]);
}

// Regression (review of the above): the sample due at the run's end, scheduled at
// start + k·interval = 7 · 0.1 = 0.7000000000000001 for t_end = 0.7, was taken at the end
// (a rounding after it) and stamped past it. The options' `end` puts that sample at t_end.
TEST_CASE("regression: the sample due at the run's end is stamped with the end, not a rounding past it",
          "[regression]") {
  const SystemParams params = test::small_paper_bilayer(8.0, 48);
  SegregationOptions options;
  options.tile = 2.0;
  options.relabellings = 19;
  options.interval = 0.1;
  REQUIRE(7.0 * options.interval > 0.7);  // the rounding this is about
  options.end = 0.7;
  SegregationObserver segregation(params, options);
  Simulation sim(params);
  sim.add_observer(&segregation);
  REQUIRE(sim.run_until(0.7) == RunStatus::Completed);
  const auto& samples = segregation.samples();
  REQUIRE(samples.size() == 8);  // t = 0, 0.1, ..., 0.7
  CHECK(samples.back().time == 0.7);
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) CHECK(samples[k].time == double(k) * options.interval);
}
