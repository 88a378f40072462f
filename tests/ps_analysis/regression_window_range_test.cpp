// Regression: find_windows refined its samples until Γ moved less than max_gamma_step
// relative to gamma_high between them, so with gamma_high = 100 a cell spanned Γ
// 0.0815..0.0835 and hid the narrow period-doubling gap there: the stable window jumped
// to 0.2928 instead of ending at 0.08147. Fixed in windows.cpp: the step is relative to
// the cell's own Γ. Parameters from the fuzz probe.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

TEST_CASE("regression: the window does not depend on the searched Gamma range", "[regression][windows]") {
  OrbitParams p;
  p.restitution = 0.9995099922353674;
  p.room = 0.6478870602269484;
  p.frequency = 60.573930381039794;
  p.gravity = 197.75879182692745;
  WindowOptions narrow, wide;
  narrow.gamma_low = 1e-6;
  narrow.gamma_high = 1.0;
  wide.gamma_low = 1e-6;
  wide.gamma_high = 100.0;
  const WindowReport a = find_windows(p, narrow), b = find_windows(p, wide);
  INFO(a.report() << b.report());
  REQUIRE(a.stable);
  REQUIRE(b.stable);
  for (const auto& [ea, eb] : {std::pair{a.stable->low, b.stable->low}, std::pair{a.stable->high, b.stable->high}}) {
    CHECK(std::abs(ea.gamma - eb.gamma) <= ea.error + eb.error);
    CHECK(ea.kind == eb.kind);
  }
  CHECK(b.stable->high.kind == BoundaryKind::PeriodDoubling);
  // Just past the high end the primary orbit is unstable in all_orbits too (λ < -1): no
  // stable orbit continues it there.
  const double past = b.stable->high.gamma * (1.0 + 1e-3);
  const OrbitSet set = all_orbits(p, past);
  INFO(set.report());
  const bool flipped = std::any_of(set.orbits.begin(), set.orbits.end(), [](const OrbitInfo& o) {
    return o.admissible() && o.multipliers.trace < -(1.0 + o.multipliers.det);  // past λ = -1
  });
  CHECK(flipped);
}
