// Regression: for ε -> 0 the window's grazing upper end depended on the searched Γ range
// far beyond its stated error (ε = 0: 0.1544747329 ± 7.5e-16 by default, 0.1544745875 and
// 0.1544747408 with other ranges; ~3e-11 relative at ε = 1e-6). A bead leaving the plate
// with relative speed εa (a: the approach speed) and relative curvature κ0 = Γω² sin φ1 - g
// has a gap εa s + κ0 s²/2 + Γω³ cos φ1 s³/6 + ...; for κ0 < 0 its minimum next to the
// departure is only ~Γ(Δφ)³ deep, below the rounding of core's FlightGap, which recomputes
// the start's gap (~1e-17) and rate (~1e-16 Γω) from rounded heights and velocities, and
// such minima closer than 1e-12 T to the start were skipped as "the impact itself". The
// clearance indicator was noise over ~1e-6 in φ1, and the end fell wherever the samples
// did. Fixed in orbit_solver.cpp (orbit_flight_clearance: the departure's gap exactly 0
// and its rate exactly ε·a, no exclusion at the start). Parameters from the fuzz probe.
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

namespace {

// At ε = 0 the end is where the bead can just leave the plate, sin φ1 = g/(Γω²) (2.4e-7
// here). The end is root-found to 1e-15 T in T1, which moves φ1 by ~1e-14; allowed 1e-13
// (the old ends missed it by 1e-12 to 1.4e-6).
constexpr double kDepartureCondition = 1e-13;
// At ε > 0 the gap's cubic model touches zero iff κ0 = -sqrt(8/3 · Γω³ cos φ1 · εa); its
// neglected terms are O(ωs) ~ |κ0|/(Γω²) ~ 1e-5 of κ0 at ε = 1e-12: 1e-11 relative to Γω².
constexpr double kCubicModel = 1e-11;

}  // namespace

TEST_CASE("regression: the grazing end at eps -> 0 is the departure condition, whatever the range",
          "[regression][windows]") {
  OrbitParams p;
  p.room = 0.48529648150906934;
  p.frequency = 33424.343753557376;
  p.gravity = 1604.5205014082264;
  const double w = p.omega();
  for (const double eps : {0.0, 1e-12, 1e-6}) {
    p.restitution = eps;
    std::vector<WindowEnd> ends;
    for (const auto& [low, high] : {std::pair{1e-4, 1.0}, std::pair{0.0013030920811980611, 15.395732343609927},
                                    std::pair{0.1, 0.2}}) {
      WindowOptions o;
      o.gamma_low = low;
      o.gamma_high = high;
      const WindowReport r = find_windows(p, o);
      INFO("eps " << eps << " range " << low << " " << high << "\n" << r.report());
      REQUIRE(r.stable);
      REQUIRE(r.stable->high.kind == BoundaryKind::Grazing);
      ends.push_back(r.stable->high);
    }
    for (const auto& e : ends) {
      INFO("eps " << eps << " end " << e.describe());
      CHECK(std::abs(e.gamma - ends.front().gamma) <= e.error + ends.front().error);
      const Orbit& o = e.orbit;
      const double accel = o.gamma * w * w;
      if (eps == 0.0) {
        CHECK(std::abs(std::sin(o.phi1) - p.gravity / accel) <= kDepartureCondition);
      } else if (eps < 1e-9) {
        const double kappa0 = accel * std::sin(o.phi1) - p.gravity;
        const double jerk = o.gamma * w * w * w * std::cos(o.phi1);
        const double approach = o.gamma * w * std::cos(o.phi1) - o.V;
        CHECK(std::abs(kappa0 + std::sqrt(8.0 / 3.0 * jerk * eps * approach)) <= kCubicModel * accel);
      }
    }
  }
}
