// Regression (issue 16, found by the precise reference): the unique period-1 level named
// every end where a second stable orbit appears or disappears "a second stable orbit born
// in a fold on another branch", whatever ended that orbit's stable piece. At ε = 0.4586,
// H = 1.3155, f = 3388 the second stable orbit disappears in a grazing at Γ = 0.7184894005;
// the unique interval that starts there said "fold", and the reference, solving a fold from
// that orbit, found the other piece's real fold at 0.519, 0.2 away. Fixed in windows.cpp:
// only a fold is named OtherBranchFold; other mechanisms keep their own kind.
#include <catch2/catch.hpp>

#include <cmath>

#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

TEST_CASE("a unique-level end where the other stable orbit grazes is a grazing and is one", "[windows][regression]") {
  OrbitParams p;
  p.restitution = 0.45864845985442737;  // a random point of a survey up to f = 5000
  p.room = 1.3154939116955415;
  p.frequency = 3388.460933956294;
  const WindowReport r = find_windows(p);
  INFO(r.report());
  REQUIRE(r.unique.size() == 2);
  // The first interval ends where the second orbit is born in its fold; the second starts
  // where that orbit grazes, just below the primary's own grazing end.
  CHECK(r.unique[0].high.kind == BoundaryKind::OtherBranchFold);
  CHECK(r.unique[1].low.kind == BoundaryKind::Grazing);
  for (const WindowEnd& end : {r.unique[0].high, r.unique[1].low}) {
    const PreciseWindowEnd ref = precise_window_end(p, end.kind, end.orbit);
    REQUIRE(ref.converged);
    INFO(end.describe() << ", reference " << ref.gamma_digits);
    CHECK(std::abs((end.gamma - ref.gamma) - ref.gamma_tail) <= end.error);
  }
}
