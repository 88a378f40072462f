// Regression: find_windows mislabelled the fold at the window's low end as "end of the
// searched Gamma range" for f >= 800 (species A). The refinement of the family scan split
// the cell around T1 = T/2 exactly at its midpoint, which is the singular point (the pole
// of Γ(T1)); the irregular sample stopped the refinement, so the fold next to the pole was
// only found by bisecting on goodness, and reported with the irregular neighbour's kind.
// Fixed in windows.cpp (Scanner::refine splits off-centre when the midpoint is singular).
#include <catch2/catch.hpp>

#include <cmath>

#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

TEST_CASE("regression: the low end of the window at high f is a fold, with a multiplier +1",
          "[regression][windows]") {
  for (const double f : {800.0, 1600.0, 3200.0}) {
    OrbitParams p;
    p.restitution = 0.5;
    p.frequency = f;
    const WindowReport r = find_windows(p);
    INFO(r.report());
    REQUIRE(r.stable);
    CHECK(r.stable->low.kind == BoundaryKind::Fold);
    REQUIRE_FALSE(r.unique.empty());
    CHECK(r.unique.front().low.kind == BoundaryKind::Fold);
    // The condition itself, from the end's orbit: D has the multiplier +1.
    const Multipliers m = multipliers(orbit_jacobian(p, r.stable->low.orbit));
    const double to_one = std::min(std::abs(m.lambda[0] - 1.0), std::abs(m.lambda[1] - 1.0));
    CHECK(to_one <= 1e-8);  // the fold is bracketed to 1e-15 T in T1
  }
}
