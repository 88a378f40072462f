// Regression: all_orbits missed the stable primary orbit born in the fold next to the pole
// of Γ(T1) at T1 = T/2 whenever that fold lies within ~1e-11 T of it (ε -> 1 or f -> ∞),
// though find_windows, which brackets there in ln|δ|, counted it: `orbit` printed only the
// unstable orbit (or none), and unique_attractor_window's basin check, which uses
// all_orbits, saw no primary orbit. all_orbits sampled T/2 ± T·2^-k and root-found in T1,
// whose tolerance (1e-15 T) and resolution (ulp(T/2)) are not small against such a fold.
// Fixed in orbit_solver.cpp: within 1e-3 T of the pole the family is sampled evenly in
// ln|δ|, δ = T1 - T/2 exact, and roots are bracketed in ln|δ|. Parameters from the fuzz
// probe (2026-12).
#include <catch2/catch.hpp>

#include <cmath>

#include "support.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

namespace {

// A stable orbit repeats in core's engine to its own rounding (README: < 1e-12 relative);
// so near the pole the family's rounding is larger (offset form, ~1e-13 measured), allowed
// 1e-9 in velocity (scaled) and phase.
constexpr double kRepeat = 1e-9;
// Probe Γ just inside the window, relative to its low end (the fold): close enough that
// the two orbits born there are ~sqrt(1e-3) of the fold's width apart.
constexpr double kAboveFold = 1e-3;

struct Case {
  double eps, H, f, g;
};

}  // namespace

TEST_CASE("regression: all_orbits finds the stable orbit born in a fold next to the pole", "[regression][orbit_solver]") {
  for (const Case c : {Case{0.5453779076146724, 1.2893314200571453, 34777.57641087527, 0.007480404569336545},
                       Case{0.9999939892315193, 1.7387671983369049, 3819.217149113331, 980.0},
                       Case{1.0 - 8e-10, 0.02258808106937402, 7743.4829917824, 144.3328301528104}}) {
    OrbitParams p;
    p.restitution = c.eps;
    p.room = c.H;
    p.frequency = c.f;
    p.gravity = c.g;
    WindowOptions wo;
    wo.gamma_low = 1e-14;  // the folds here lie far below the default 1e-4
    const WindowReport w = find_windows(p, wo);
    INFO("eps " << c.eps << " f " << c.f << "\n" << w.report());
    REQUIRE(w.stable);
    REQUIRE(w.stable->low.kind == BoundaryKind::Fold);
    const double low = w.stable->low.gamma, high = w.stable->high.gamma;
    for (const double gamma : {low * (1.0 + kAboveFold), std::sqrt(low * high), 0.5 * (low + high)}) {
      const OrbitSet set = all_orbits(p, gamma);
      INFO("Gamma " << gamma << "\n" << set.report());
      CHECK(set.stable_count() == 1);
      for (const auto& o : set.orbits) {
        if (!(o.admissible() && o.stable())) continue;
        // The independent route: core's engine returns to the orbit after one period.
        const auto r = syncseg::ps::test::engine_repeat(p, gamma, o.orbit.V, o.orbit.phi1);
        CHECK(r.ok);
        CHECK(r.dV <= kRepeat);
        CHECK(r.dphi <= kRepeat);
      }
    }
  }
}
