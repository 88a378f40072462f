// Regression: unique_attractor_window bisected each end until it was narrower than the
// resolution, so a resolution below one ulp of Γ (1e-17 at Γ ~ 0.2) was never met and the
// call ran for ever. It now refuses such a resolution, naming the bound, and the bisection
// stops at adjacent doubles whatever it is asked.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

namespace {

BasinOptions small_basin() {  // enough to exercise the bisection, cheap enough for a test
  BasinOptions b;
  b.velocity_samples = 2;
  b.phase_samples = 2;
  return b;
}

}  // namespace

TEST_CASE("regression: a resolution finer than double precision is refused, naming the bound",
          "[regression][basin]") {
  const OrbitParams p;  // species A at the paper's parameters
  const WindowReport w = find_windows(p);
  REQUIRE_FALSE(w.unique.empty());
  try {
    unique_attractor_window(p, w, small_basin(), 0.05, 1e-17);
    FAIL("accepted a resolution below one ulp");
  } catch (const syncseg::core::ParameterError& e) {
    CHECK(e.name() == "attractor.resolution");
    CHECK(e.allowed().find("one ulp") != std::string::npos);
  }
}

TEST_CASE("regression: at one ulp the bisection ends, on adjacent doubles", "[regression][basin]") {
  const OrbitParams p;
  const WindowReport w = find_windows(p);
  REQUIRE_FALSE(w.unique.empty());
  double top = 0.0;
  for (const auto& u : w.unique) top = std::max(top, u.high.gamma);
  const double ulp = std::nextafter(top, 1.0) - top;
  const AttractorWindow a = unique_attractor_window(p, w, small_basin(), 0.05, ulp);
  REQUIRE_FALSE(a.intervals.empty());
  for (const auto& iv : a.intervals) {
    CHECK(std::isfinite(iv.low));
    CHECK(std::isfinite(iv.high));
    CHECK(iv.low < iv.high);
  }
}
