// Regression: at g = 0 the unique-period-1 window ends where the asymmetric pair of stable
// orbits is born in the primary orbit's symmetry-breaking pitchfork, but find_windows
// labelled that end "a second stable orbit born in a fold on another branch". Fixed in
// windows.cpp (level 2 keeps the Pitchfork kind of the other piece's birth).
#include <catch2/catch.hpp>

#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

TEST_CASE("regression: at g = 0 the unique window ends in the pitchfork, not in a fold",
          "[regression][windows]") {
  for (const double eps : {0.5, 0.8}) {
    OrbitParams p;
    p.restitution = eps;
    p.gravity = 0.0;
    const WindowReport r = find_windows(p);
    INFO(r.report());
    REQUIRE(r.unique.size() == 1);
    CHECK(r.unique[0].high.kind == BoundaryKind::Pitchfork);
    // The README's closed-form claim, <= 8e-16 relative (measured 2.2e-16, 3.3e-16), margin 2.
    CHECK(r.unique[0].high.gamma == Approx(closed_form_window(eps, p.room).gamma_max).epsilon(2 * 8e-16));
  }
  // With g > 0 the other branch is born in its own fold, and is labelled so.
  OrbitParams p;
  const WindowReport r = find_windows(p);
  REQUIRE_FALSE(r.unique.empty());
  CHECK(r.unique.front().high.kind == BoundaryKind::OtherBranchFold);
}
