// TimeScaleObserver: τ2 (mean free time) and τ1 (return to the period-1 orbit after a
// collision) from event sequences whose answers are chosen, the Enskog estimate against its
// one-species form, checkpointing, and a run whose collisions it counts against the
// simulation's own counters.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/time_scales.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using namespace syncseg::edmd::test;

namespace {
// Event times below are sums of a few doubles: exact comparisons would hold, but the
// estimates divide, so compare at a few ulps.
constexpr double kRelative = 1e-14;

SystemParams two_beads(double frequency) {
  SystemParams p = paper_bilayer();
  p.counts = {1, 1};
  p.drive.frequency = frequency;
  return p;
}

PairCollision pair(double t, std::uint32_t i, std::uint32_t j, std::uint8_t si = 0, std::uint8_t sj = 1) {
  PairCollision c;
  c.time = t;
  c.i = i;
  c.j = j;
  c.species_i = si;
  c.species_j = sj;
  return c;
}

PlateImpact impact(double t, std::uint32_t i, core::Plate plate, std::uint8_t species = 0) {
  PlateImpact p;
  p.time = t;
  p.i = i;
  p.plate = plate;
  p.species = species;
  return p;
}
}  // namespace

// A bead of species 0 locked on the period-1 orbit: bottom impacts at k T + 0.005, top ones
// at k T + 0.013 (f = 50).
void locked_bounces(TimeScaleObserver& obs, std::uint32_t bead, int from, int to, double shift = 0.0) {
  const double T = 0.02;
  for (int k = from; k < to; ++k) {
    obs.on_plate(impact(shift + k * T + 0.005, bead, core::Plate::Bottom));
    obs.on_plate(impact(shift + k * T + 0.013, bead, core::Plate::Top));
  }
}

TEST_CASE("time scales: a bead knocked off the period-1 orbit and back", "[time_scales]") {
  const double T = 0.02;
  TimeScaleObserver obs(two_beads(50.0), TimeScaleOptions{.start = 0.0, .interval = 1.0, .lock_tolerance = 0.02});
  locked_bounces(obs, 0, 0, 5);  // locked from its second bottom impact on
  // A collision at 0.1 that does not move it: the next impacts are still returns.
  obs.on_pair(pair(0.1, 0, 1));
  locked_bounces(obs, 0, 5, 8);
  // A collision at 0.17 knocks it off: its next bottom impact comes 0.004 late, then it bounces
  // period-1 from there: the first return is the top impact one period after the late top one.
  obs.on_pair(pair(0.17, 0, 1));
  locked_bounces(obs, 0, 8, 12, 0.004);
  const auto s = obs.species(0.3);
  REQUIRE(s.size() == 2);
  CHECK(s[0].collisions == 2);
  CHECK(s[0].knocked_off == 1);
  CHECK(s[0].knocked_by_collision == 1);
  CHECK(s[0].knock_off_fraction() == Approx(0.5).epsilon(kRelative));
  CHECK(s[0].recoveries == 1);
  // Knocked off at 0.17 (the collision), back at the 2nd bottom impact after it: 9 T + 0.009.
  CHECK(s[0].completed_time == Approx(9 * T + 0.009 - 0.17).epsilon(kRelative));
  CHECK(s[0].return_time() == Approx(9 * T + 0.009 - 0.17).epsilon(kRelative));
  // τ2: one bead over a window of 0.3 with two collisions.
  CHECK(s[0].mean_free_time() == Approx(0.15).epsilon(kRelative));
  // Bead 1 (species 1) was never locked: no episode, no return time.
  CHECK(s[1].collisions == 2);
  CHECK(s[1].knocked_off == 0);
  CHECK(std::isinf(s[1].return_time()));
}

TEST_CASE("time scales: what is not a return to the period-1 orbit", "[time_scales]") {
  const double T = 0.02;
  TimeScaleObserver obs(two_beads(50.0), TimeScaleOptions{.start = 0.0, .interval = 1.0, .lock_tolerance = 0.02});
  // One period apart but no top impact between (hopping on the bottom plate): not a return.
  obs.on_plate(impact(1.001, 0, core::Plate::Bottom));
  obs.on_plate(impact(1.001 + T, 0, core::Plate::Bottom));
  // Two top impacts between bottom ones: not period-1.
  obs.on_plate(impact(1.03, 0, core::Plate::Top));
  obs.on_plate(impact(1.035, 0, core::Plate::Top));
  obs.on_plate(impact(1.021 + T, 0, core::Plate::Bottom));
  // One between, but 5% of a period off: not a return at a 2% tolerance.
  obs.on_plate(impact(1.05, 0, core::Plate::Top));
  obs.on_plate(impact(1.041 + 1.05 * T, 0, core::Plate::Bottom));
  CHECK(obs.species(1.1)[0].locked_impacts == 0);
  CHECK(obs.species(1.1)[0].impacts == 7);
}

TEST_CASE("time scales: an episode still open at the end counts its time so far", "[time_scales]") {
  const double T = 0.02;
  TimeScaleObserver obs(two_beads(50.0), TimeScaleOptions{.start = 0.05, .interval = 1.0, .lock_tolerance = 0.02});
  obs.on_pair(pair(0.01, 0, 1));  // before start: not counted
  locked_bounces(obs, 0, 0, 5);
  // Knocked off without a collision (its bottom impact at 0.105 comes 0.003 late): the episode
  // runs from its previous impact (the top one at 4 T + 0.013), and is still open at 0.2.
  obs.on_plate(impact(5 * T + 0.008, 0, core::Plate::Bottom));
  const auto s = obs.species(0.2);
  CHECK(s[0].collisions == 0);
  CHECK(s[0].knocked_off == 1);
  CHECK(s[0].knocked_by_collision == 0);
  CHECK(std::isnan(s[0].knock_off_fraction()));
  CHECK(s[0].recoveries == 0);
  CHECK(s[0].recovering_time == Approx(0.2 - (4 * T + 0.013)).epsilon(kRelative));
  CHECK(std::isinf(s[0].return_time()));
  CHECK(s[0].window == Approx(0.15).epsilon(kRelative));
}

TEST_CASE("time scales: the Enskog estimate", "[time_scales]") {
  // One species: 1 / (2 n g sqrt(π T)), g Henderson's contact value.
  const double n = 0.8, T = 3.0, phi = 0.6;
  const double g = (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));
  CHECK(enskog_mean_free_time(0, {n}, {T}, phi) ==
        Approx(1.0 / (2 * n * g * std::sqrt(std::numbers::pi * T))).epsilon(kRelative));
  // Two species at one temperature: the total density's.
  CHECK(enskog_mean_free_time(1, {0.3, 0.5}, {T, T}, phi) == Approx(enskog_mean_free_time(0, {n}, {T}, phi)).epsilon(kRelative));
  // A hotter partner shortens the free time.
  CHECK(enskog_mean_free_time(0, {0.4, 0.4}, {1.0, 9.0}, phi) < enskog_mean_free_time(0, {0.4, 0.4}, {1.0, 1.0}, phi));
  CHECK(std::isinf(enskog_mean_free_time(0, {0.5}, {0.0}, phi)));
}

TEST_CASE("time scales: validation and checkpoint", "[time_scales]") {
  CHECK_THROWS_AS(TimeScaleObserver(two_beads(50), TimeScaleOptions{.lock_tolerance = 0.5}), core::ParameterError);
  CHECK_THROWS_AS(TimeScaleObserver(two_beads(50), TimeScaleOptions{.interval = 0.0}), core::ParameterError);
  CHECK_THROWS_AS(TimeScaleObserver(two_beads(50), TimeScaleOptions{.start = -1.0}), core::ParameterError);
  TimeScaleObserver a(two_beads(50.0), TimeScaleOptions{});
  a.on_pair(pair(1.0, 0, 1));
  a.on_plate(impact(1.01, 1, core::Plate::Top, 1));
  std::stringstream bytes;
  a.save(bytes);
  TimeScaleObserver b(two_beads(50.0), TimeScaleOptions{});
  b.load(bytes);
  const auto sa = a.species(3.0), sb = b.species(3.0);
  for (std::size_t s = 0; s < 2; ++s) {
    CHECK(sa[s].collisions == sb[s].collisions);
    CHECK(sa[s].recovering_time == sb[s].recovering_time);
  }
}

TEST_CASE("time scales: a run's collisions are the simulation's pair collisions", "[time_scales]") {
  SystemParams p = small_paper_bilayer(12.0, 124, 3);
  Simulation sim(p);
  TimeScaleObserver obs(p, TimeScaleOptions{.start = 0.0, .interval = 0.25});
  sim.add_observer(&obs);
  REQUIRE(sim.run_until(2.0) == RunStatus::Completed);
  const auto s = obs.species(sim.time());
  CHECK(s[0].collisions + s[1].collisions == 2 * sim.counters().pair);
  CHECK(s[0].temperature_samples == 9);  // t = 0, 0.25, ..., 2
  for (const auto& x : s) {
    CHECK(std::isfinite(x.temperature));
    CHECK(x.temperature > 0.0);
    CHECK(std::isfinite(x.mean_free_time()));
    CHECK(x.knocked_by_collision <= x.collisions);
    CHECK(x.recoveries <= x.knocked_off);
    CHECK(x.locked_impacts <= x.impacts);
  }
  // At Γ = 0.1, f = 50 (inside both windows) beads of A lock, are knocked off and get back.
  CHECK(s[0].locked_impacts > 0);
  CHECK(s[0].recoveries > 0);
}

TEST_CASE("time scales: the locked share of impacts and their phase", "[time_scales]") {
  const double T = 0.02;
  TimeScaleObserver obs(two_beads(50.0), TimeScaleOptions{});
  // Bead 0 bounces period-1 with its bottom impacts at phase 1.0 and 1.2 (chosen), after a
  // first impact that ends no return; bead 1 (species 1) hops on the bottom plate only.
  auto bottom = [&](double t, double phase, std::uint32_t i, std::uint8_t species) {
    PlateImpact p = impact(t, i, core::Plate::Bottom, species);
    p.phase = phase;
    obs.on_plate(p);
  };
  bottom(0.0, 1.0, 0, 0);
  obs.on_plate(impact(0.01, 0, core::Plate::Top));
  bottom(T, 1.0, 0, 0);
  obs.on_plate(impact(T + 0.01, 0, core::Plate::Top));
  bottom(2 * T, 1.2, 0, 0);
  bottom(0.0, 3.0, 1, 1);
  bottom(T, 3.0, 1, 1);
  const auto s = obs.species(1.0);
  // Bead 0: 5 impacts, 3 of them returns (the 2nd bottom, the 2nd top, the 3rd bottom).
  CHECK(s[0].impacts == 5);
  CHECK(s[0].locked_impacts == 3);
  CHECK(s[0].locked_fraction() == Approx(0.6).epsilon(kRelative));
  CHECK(s[0].locked_bottom == 2);
  CHECK(s[0].locked_phase() == Approx(1.1).epsilon(kRelative));
  CHECK(s[0].locked_phase_spread() == Approx(1.0 - std::cos(0.1)).epsilon(1e-10));
  // Bead 1 never hits the top plate: nothing locked.
  CHECK(s[1].impacts == 2);
  CHECK(s[1].locked_impacts == 0);
  CHECK(std::isnan(s[1].locked_phase()));
}
