// Regression: at g = 0, just below the pitchfork Γ_max, all_orbits listed the symmetric
// orbit twice (once from the T1 family at T1 = T/2 - 3e-14 T, once from the symmetric
// line) and spurious "asymmetric" stable orbits with |T1 - T/2| < 1e-7 T. Near T1 = T/2
// the family's 2x2 system M(T1) is singular with a consistent right-hand side, and its
// solution there was rounding noise lying anywhere on the symmetric line. The asymmetric
// branch satisfies Γ(T1) >= Γ_max (1 + 6.5 ((T1 - T/2)/T)²) (fuzz probe, mpmath): there is
// none below Γ_max. Fixed in orbit_equations.cpp: at g = 0 the offset form's second row,
// divided by ωδ, is exact and regular through δ = 0. Parameters from the fuzz probe.
#include <catch2/catch.hpp>

#include <cmath>

#include "support.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

using namespace syncseg::ps;

namespace {

// Mirror images at g = 0: T1 - T/2 of the pair agree up to the root tolerance (1e-15 T)
// amplified by the family's flatness near its minimum at T/2; allowed 1e-9 T.
constexpr double kMirror = 1e-9;
// An orbit repeats in core's engine to its own rounding; allowed 1e-9.
constexpr double kRepeat = 1e-9;

}  // namespace

TEST_CASE("regression: no asymmetric orbit below the g = 0 pitchfork", "[regression][orbit_solver]") {
  struct Case {
    double eps, H, f;
  };
  for (const Case c : {Case{0.14715991816841778, 0.04052359900125778, 7178.398020428553},
                       Case{0.6294549122340242, 1.2623432310777203, 72.32407626524332}, Case{0.5, 0.5, 50.0}}) {
    OrbitParams p;
    p.restitution = c.eps;
    p.room = c.H;
    p.frequency = c.f;
    p.gravity = 0.0;
    const ClosedFormWindow cf = closed_form_window(c.eps, c.H);
    for (const double below : {1e-3, 3e-7, 1e-9}) {
      const double gamma = cf.gamma_max * (1.0 - below);
      const OrbitSet set = all_orbits(p, gamma);
      INFO("eps " << c.eps << " Gamma_max (1 - " << below << ")\n" << set.report());
      // Γ_min < Γ < Γ_max: the two symmetric orbits (one stable), nothing else.
      CHECK(set.orbits.size() == 2);
      CHECK(set.stable_count() == 1);
      for (const auto& o : set.orbits) CHECK(o.symmetric_line);
    }
    // Above Γ_max the mirror pair exists and is found, stable, on both sides of T/2.
    const double gamma = cf.gamma_max * (1.0 + 1e-6);
    const OrbitSet set = all_orbits(p, gamma);
    INFO("eps " << c.eps << " Gamma_max (1 + 1e-6)\n" << set.report());
    REQUIRE(set.orbits.size() == 4);
    double sum = 0.0;
    int asymmetric = 0;
    for (const auto& o : set.orbits) {
      if (o.symmetric_line) continue;
      ++asymmetric;
      sum += o.orbit.T1 - 0.5 * p.period();
      CHECK(o.stable());
      CHECK(o.orbit.T1 != 0.5 * p.period());
      const auto r = syncseg::ps::test::engine_repeat(p, gamma, o.orbit.V, o.orbit.phi1);
      CHECK(r.ok);
      CHECK(r.dV <= kRepeat);
      CHECK(r.dphi <= kRepeat);
    }
    CHECK(asymmetric == 2);
    CHECK(std::abs(sum) <= kMirror * p.period());
  }
}
