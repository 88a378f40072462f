// Regression (issue 16): a window end's reported error did not bound its true error. It
// was the change of Γ across the final bracket of the family parameter (at least 4 ulps),
// which does not see the rounding of Γ(T1) itself (M(T1) loses digits towards the pole
// and as ε -> 1) nor that of the indicator defining the end. Against the precise
// reference, 89 of 788 ends on 200 random points were outside their reported error, by up
// to 6.7× (the first three below: 5.3×, 6.7×, 4.3×). The error now adds that rounding, measured
// from the scatter of Γ and of the indicator over neighbouring parameters; and, as ε -> 1,
// its floor grows as 1/(1 − ε), the systematic part of M's rounding that the scatter does
// not see (the fourth case, ε = 0.97, was still outside by 1.6× with the scatter alone).
#include <catch2/catch.hpp>

#include <cmath>

#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

TEST_CASE("a window end's reported error bounds its distance from the precise reference", "[windows][regression]") {
  struct Case {
    double eps, H, f;
    bool unique_high;  // the unique level's upper end, else the stable level's
  };
  // Full digits: three of the 200 random points of the survey that found the fault
  // (std::mt19937_64 seed 7, std::uniform_real_distribution over the same ranges).
  for (const Case& c : {Case{0.82988825984159109, 0.60846159049430815, 100.67300482447075, true},
                        Case{0.90511034115429523, 0.55354754733604794, 144.62228410252487, true},
                        Case{0.94720935655382965, 1.238063784398268, 116.28591608687856, false},
                        Case{0.9695201169459482, 1.1990904207902384, 47.047920642454933, false}}) {
    OrbitParams p;
    p.restitution = c.eps;
    p.room = c.H;
    p.frequency = c.f;
    WindowOptions options;
    options.gamma_high = 10.0;
    const WindowReport r = find_windows(p, options);
    REQUIRE(r.stable);
    REQUIRE_FALSE(r.unique.empty());
    const WindowEnd& end = c.unique_high ? r.unique.front().high : r.stable->high;
    const PreciseWindowEnd ref = precise_window_end(p, end.kind, end.orbit);
    REQUIRE(ref.converged);
    const double true_error = std::abs((end.gamma - ref.gamma) - ref.gamma_tail);
    INFO("eps " << c.eps << ": " << end.describe() << ", reference " << ref.gamma_digits << ", true error "
                << true_error);
    CHECK(true_error <= end.error);
  }
}
