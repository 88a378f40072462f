// The elastic limit: elastic hard spheres (ε = 1, g = 0) in a periodic cube and in a
// bilayer whose plates stand still (Γ = 0). Kinetic energy and momentum are conserved to
// round-off over 10^6 events, and the cube's collision rate is Enskog's.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::kRound;

namespace {

struct Totals {
  double kinetic = 0, px = 0, py = 0, pz = 0, speed_sum = 0;
};

Totals totals(const Simulation& sim) {
  Totals t;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    t.kinetic += 0.5 * (b.vx * b.vx + b.vy * b.vy + b.vz * b.vz);
    t.px += b.vx, t.py += b.vy, t.pz += b.vz;
    t.speed_sum += std::abs(b.vx) + std::abs(b.vy) + std::abs(b.vz);
  }
  return t;
}

// Conservation bounds. Each elastic collision rounds the pair's new velocities (a few
// ulps of them, ~8ε of the pair's energy). The drift measured grows with the number of
// pair collisions and hardly with the seed (2026-12-18, seeds 11-13: cube 2.7-2.9e-14 over
// 1.4e5 collisions; bilayer 1.61-1.63e-13 over 5.7e5, whose static plates reflect
// exactly). The README claims these figures; each is held to its claim with a margin of 3
// for other compilers and math libraries.
constexpr double kPlatformMargin = 3.0;
constexpr double kCubeEnergyClaim = 3e-14;       // README: "3e-14 over 10^6 elastic events (cube)"
constexpr double kBilayerEnergyClaim = 1.6e-13;  // README: "1.6e-13 in the bilayer with standing plates"
// Momentum: ~4ε per collision of ~2 speeds, relative to the sum of all |v| components;
// measured 0.5-8e-17 (no README claim): held to 1e-15, over 10x the measured.
constexpr double kMomentumRel = 1e-15;
constexpr std::int64_t kEvents = 1'000'000;

// Runs until at least kEvents events, in steps of `dt`.
void run_events(Simulation& sim, double dt) {
  while (sim.counters().events() < kEvents) REQUIRE(sim.run_until(sim.time() + dt) == RunStatus::Completed);
}

}  // namespace

TEST_CASE("elastic cube: energy and momentum conserved over 10^6 events", "[elastic]") {
  const std::uint64_t seed = GENERATE(11u, 12u, 13u);
  Simulation sim(elastic_cube(1000, 0.05, seed));
  const Totals before = totals(sim);
  run_events(sim, 10.0);
  const Totals after = totals(sim);
  INFO(sim.report());
  const double drift = std::abs(after.kinetic - before.kinetic) / before.kinetic;
  const double mom = std::max({std::abs(after.px - before.px), std::abs(after.py - before.py),
                               std::abs(after.pz - before.pz)}) / before.speed_sum;
  WARN("elastic cube, seed " << seed << ", 10^6 events (" << sim.counters().pair << " collisions): relative energy drift " << drift
                                      << ", momentum change / sum|v| " << mom);
  CHECK(sim.counters().pair > 100'000);
  CHECK(drift <= kPlatformMargin * kCubeEnergyClaim);
  CHECK(mom <= kMomentumRel);
  CHECK(sim.check_invariants().ok());
}

TEST_CASE("elastic bilayer (Γ = 0, g = 0): energy and horizontal momentum conserved over 10^6 events",
          "[elastic]") {
  const std::uint64_t seed = GENERATE(11u, 12u, 13u);
  SystemParams p = edmd::test::small_paper_bilayer(30.0, 784, seed);
  p.drive.amplitude = 0.0;
  p.gravity = 0.0;
  p.restitution = edmd::test::single_species(1.0);
  p.counts = {784};
  p.tc = 0.0;
  Simulation sim(p);
  const Totals before = totals(sim);
  run_events(sim, 1.0);
  const Totals after = totals(sim);
  INFO(sim.report());
  const double drift = std::abs(after.kinetic - before.kinetic) / before.kinetic;
  const double mom = std::max(std::abs(after.px - before.px), std::abs(after.py - before.py)) / before.speed_sum;
  WARN("elastic bilayer, seed " << seed << ", 10^6 events (" << sim.counters().pair << " pair, "
                                         << sim.counters().bottom + sim.counters().top
                                         << " plate collisions): relative energy drift " << drift
                                         << ", horizontal momentum change / sum|v| " << mom);
  CHECK(sim.counters().pair > 100'000);
  CHECK(sim.counters().bottom + sim.counters().top > 100'000);
  CHECK(sim.counters().ride_starts == 0);  // static plates press nothing
  CHECK(drift <= kPlatformMargin * kBilayerEnergyClaim);
  CHECK(mom <= kMomentumRel);
  CHECK(sim.check_invariants().ok());
}

TEST_CASE("elastic cube: the collision rate at low density is Enskog's", "[elastic]") {
  const double phi = GENERATE(0.02, 0.05);
  constexpr std::int64_t kBeads = 2000;
  Simulation sim(elastic_cube(kBeads, phi, 21));
  const double L = sim.params().box;
  const double n = double(kBeads) / (L * L * L);
  const double chi = (1.0 - phi / 2.0) / std::pow(1.0 - phi, 3);  // Carnahan-Starling contact value
  auto enskog = [&](double kT) { return 4.0 * n * std::sqrt(std::numbers::pi * kT) * chi; };  // σ = m = 1

  // Relax the initial (uniform, not Maxwellian) velocities: ~20 collisions per bead.
  const double kT0 = 2.0 * totals(sim).kinetic / (3.0 * double(kBeads));
  sim.run_until(20.0 / enskog(kT0));
  // Measure over ~10^5 collisions.
  const double kT = 2.0 * totals(sim).kinetic / (3.0 * double(kBeads));
  const double t0 = sim.time();
  const std::int64_t c0 = sim.counters().pair;
  const double duration = 2.0 * 1.0e5 / (double(kBeads) * enskog(kT));
  REQUIRE(sim.run_until(t0 + duration) == RunStatus::Completed);
  const double collisions = double(sim.counters().pair - c0);
  const double rate = 2.0 * collisions / (double(kBeads) * (sim.time() - t0));  // per bead
  const double ratio = rate / enskog(kT);
  // Statistical tolerance: collisions are close to a Poisson count, relative error
  // 1/sqrt(C); allow 5 of those, plus 0.5% for what Enskog with the CS χ leaves out at
  // this density and for the finite system (fixed total momentum and energy: O(1/N)).
  constexpr double kSigmas = 5.0;
  constexpr double kSystematic = 0.005;
  const double tolerance = kSigmas / std::sqrt(collisions) + kSystematic;
  WARN("φ = " << phi << ": collision rate per bead " << rate << ", Enskog " << enskog(kT) << ", ratio " << ratio
              << " (tolerance ±" << tolerance << ", " << collisions << " collisions)");
  CHECK(std::abs(ratio - 1.0) <= tolerance);
  CHECK(sim.check_invariants().ok());
}
