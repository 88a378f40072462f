// Regression: sample_basin started each sample at the bottom plate's height at the phase
// it drew, but handed the engine the instant Instant::from_phase(phase), whose own phase
// differs by a rounding. The start could then lie ~2e-17 below the plate at the engine's
// phase, and engine.flying() refused it: `syncseg window` aborted with "internal error:
// z = -0.0372... is out of range" on a 40 x 40 basin grid (found by a robustness probe).
// Fixed: the sample's phase is the instant's own.
#include <catch2/catch.hpp>

#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

using namespace syncseg;
using namespace syncseg::ps;

TEST_CASE("regression: every basin sample starts on the plate, whatever the grid", "[regression]") {
  const OrbitParams p;  // species A at the paper's parameters
  const double gamma = 0.1;
  const OrbitSet set = all_orbits(p, gamma);
  const OrbitInfo* primary = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable()) primary = &o;
  REQUIRE(primary != nullptr);
  // Many starts, each run only briefly: what is tested is that none is refused.
  BasinOptions o;
  o.velocity_samples = 20;
  o.phase_samples = 500;
  o.min_transient_periods = o.max_transient_periods = 1;
  o.record_periods = 2;
  o.max_period = 1;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    o.seed = seed;
    BasinResult r;
    REQUIRE_NOTHROW(r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus, o));
    CHECK(r.samples == o.velocity_samples * o.phase_samples);
  }
}
