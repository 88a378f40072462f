// Regression: all_orbits missed the pair of orbits born in the fold at Γ_min whenever the
// fold lies within one grid cell of T1 = T/2 (where M(T1) is singular and Γ(T1) has a pole
// at g > 0), i.e. for f >~ 400 with species A: at f = 1600 it found no orbit at all for
// Γ < ~0.07, though the stable primary orbit exists from Γ_min = 0.0519. Two causes: the
// discrete-extremum search straddled the pole, and Brent's minimiser stops short of such a
// sharp minimum. Fixed in orbit_solver.cpp (geometric samples towards T/2 at g > 0, and a
// sampled zoom when Brent finds no crossing).
#include <catch2/catch.hpp>

#include <cmath>

#include "ps_analysis/global_residual_search.hpp"
#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

using namespace syncseg;
using namespace syncseg::ps;

TEST_CASE("regression: all_orbits finds the orbits born next to the pole of Gamma(T1)",
          "[regression][orbit_solver]") {
  for (const double f : {400.0, 800.0, 1600.0, 6400.0})
    for (const double gamma : {0.0519, 0.055, 0.06}) {
      OrbitParams p;
      p.frequency = f;
      const OrbitSet set = all_orbits(p, gamma);
      // The independent route (NLopt multistart) sees the pair.
      const auto other = test::global_residual_search(p, gamma);
      INFO("f " << f << " Gamma " << gamma << "\n" << set.report());
      CHECK(other.size() == 2);
      CHECK(set.orbits.size() == other.size());
      CHECK(set.stable_count() == 1);
      // And core's engine repeats the stable one, to the orbit's own accuracy: so close
      // to T1 = T/2 the family's 2x2 system is ill-conditioned, and at f = 6400 the
      // scaled residual is ~1e-10 (reported in `residual`; GSL's polish would reach
      // round-off, polish_residual).
      for (const auto& o : set.orbits) {
        if (!(o.admissible() && o.stable())) continue;
        CHECK(o.residual <= 1e-9);
        CHECK(o.polish_residual <= 1e-14);
        const double allowed = 1e-10 + 4.0 * o.residual;
        const core::BounceEngine engine(p.at(gamma));
        const auto r = engine.return_map(o.orbit.V, o.orbit.phi1);
        REQUIRE(r.ok());
        CHECK(std::abs(r.velocity - o.orbit.V) <= allowed * gamma * p.omega());
        CHECK(std::abs(r.phase - o.orbit.phi1 - 2.0 * std::numbers::pi) <= allowed);
      }
    }
}
