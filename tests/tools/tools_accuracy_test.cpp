// The error computations behind `syncseg report accuracy` (not its timings): each error
// shrinks as its setting tightens and ends below a bound set by double rounding, against
// references that share no code with the methods measured.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_attractor.hpp"
#include "syncseg/tools/commands/report/accuracy_core.hpp"
#include "syncseg/tools/commands/report/accuracy_ps.hpp"

using namespace syncseg;
using namespace syncseg::tools;

namespace {

// Contact times at the default tolerance: a few ulps of a period (4e-16 T is the default
// bracket; the gap's rounding over a typical approach speed adds ~1e-16 T).
constexpr double kContactTightest = 1e-14;
// Each tolerance decade swept must cut the median error by at least this factor (a solver
// that ignored its tolerance would not; Newton's squaring usually overshoots it by far).
constexpr double kPerStepReduction = 10.0;
// Engine impact times at the default tolerance, periods: a few ulps of the period-1 orbit's
// contact times, which do not accumulate on a stable orbit.
constexpr double kEngineTightest = 1e-14;
// An impact's error is its own bracket (<= the tolerance) plus rounding; 2x for the
// late end of the bracket against a root near its early end.
constexpr double kToleranceSlack = 2.0;
// Orbit quantities in double from 50-digit roots: phase and relative velocity a few
// hundred ulps (the family parameter is bracketed to 1e-15 T and ω is rounded).
constexpr double kOrbitTightest = 1e-12;
// dφ1/dT1 along the family, in rad per period of T1, bounded well above its size in the cases used.
constexpr double kOrbitSlope = 100.0;
// Window ends: the search's own reported bound is ~1e-15 in Γ; 1e-12 leaves room for ω's rounding.
constexpr double kWindowTightest = 1e-12;
// Finite differences: the best step's relative error is about sqrt of the return map's
// rounding (~1e-8) at worst; the analytic D is exact up to rounding.
constexpr double kFiniteDifferenceBest = 1e-5;
constexpr double kAnalyticD = 1e-10;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST_CASE("report accuracy: contact time error converges with the tolerance and stays within time_error") {
  const auto cases = sample_contact_cases(40, 3);
  REQUIRE(cases.size() == 40);
  double previous = 1.0;
  for (const double tol : {1e-3, 1e-6, 1e-9, 1e-12}) {
    const ContactErrors e = contact_errors(cases, tol);
    INFO("tolerance " << tol);
    REQUIRE(e.misses == 0);
    REQUIRE(e.unbounded == 0);  // the reported time_error bounds the true error
    const double m = median(e.errors);
    REQUIRE(m * kPerStepReduction <= previous);
    previous = std::max(m, 1e-300);
  }
  const ContactErrors tight = contact_errors(cases, core::ContactOptions{}.time_tolerance);
  REQUIRE(tight.unbounded == 0);
  REQUIRE(*std::max_element(tight.errors.begin(), tight.errors.end()) < kContactTightest);
}

TEST_CASE("report accuracy: orbit error against the 50-digit root is within the tolerance, and at rounding when tight") {
  // Unpolished (GSL's polish would hide the tolerance): at 1e-6 the error can reach ~1e-5 rad
  // (A at 0.07), at 1e-15 it is at rounding. Each must stay within what its tolerance allows.
  ps::OrbitParams a, b;
  a.restitution = 0.5;
  b.restitution = 0.8;
  const struct {
    ps::OrbitParams params;
    double gamma;
  } cases[] = {{a, 0.07}, {a, 0.15}, {b, 0.05}, {b, 0.15}};
  for (const auto& c : cases) {
    double loose_phi1 = 0.0;
    for (const double tol : {1e-6, 1e-15}) {
      ps::OrbitSolverOptions options;
      options.time_tolerance = tol;
      options.polish = false;
      const OrbitErrors e = orbit_errors(c.params, c.gamma, options);
      INFO("eps " << c.params.restitution << ", Gamma " << c.gamma << ", tolerance " << tol);
      REQUIRE(e.found);
      // A T1 error of tol periods moves φ1 by at most ~2π tol times the family's slope (O(1) here).
      const double bound = std::max(kOrbitTightest, 2.0 * M_PI * tol * kOrbitSlope);
      REQUIRE(e.phi1 < bound);
      REQUIRE(e.V < bound);
      REQUIRE(e.multipliers < bound);
      if (tol == 1e-6) loose_phi1 = e.phi1;
      else REQUIRE(e.phi1 <= loose_phi1);  // tightening never makes it worse
    }
  }
}

TEST_CASE("report accuracy: window ends meet the 50-digit roots and the g = 0 closed forms") {
  ps::OrbitParams a;
  a.restitution = 0.5;
  const WindowErrors e = window_errors(a, ps::WindowOptions{});
  REQUIRE(e.ends.size() == 3);
  for (const auto& end : e.ends) REQUIRE(end.error < kWindowTightest);
  a.gravity = 0.0;
  const WindowErrors zero = window_errors(a, ps::WindowOptions{});
  REQUIRE(zero.ends.size() >= 1);  // the fold, and the pitchfork when it ends the window
  for (const auto& end : zero.ends) REQUIRE(end.error < kWindowTightest);
}

TEST_CASE("report accuracy: finite differences of D have a V-shaped error over the step") {
  ps::OrbitParams a;
  a.restitution = 0.5;
  const std::vector<double> steps = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10};
  const JacobianErrors e = jacobian_errors(a, 0.1, steps);
  REQUIRE(e.found);
  REQUIRE(e.analytic < kAnalyticD);
  const auto& fd = e.finite_difference;
  const auto best = std::min_element(fd.begin(), fd.end());
  // The best step is inside the range: truncation wins at large steps, rounding at small ones.
  REQUIRE(best != fd.begin());
  REQUIRE(best != fd.end() - 1);
  REQUIRE(*best < kFiniteDifferenceBest);
  REQUIRE(fd.front() > *best);
  REQUIRE(fd.back() > *best);
}

TEST_CASE("report accuracy: census at A, f = 50 separates a fragile second motion from a robust one") {
  // Issue 17's case, from the census's own route (classify_motion after one uninterrupted
  // run, then nudges of the state by rounding-size changes): at Γ = 0.065 every start ends on
  // the primary; at Γ = 0.066 a riding cycle takes a share of the starts (bounce sees a sixth
  // to a third of its beads there) and survives every nudge; at 0.064 the starts that end off
  // the primary in an uninterrupted run are moved onto it by a nudge.
  constexpr int kStarts = 60;
  for (const auto d : {StartDistribution::Impacts, StartDistribution::Gap}) {
    INFO(to_string(d));
    const CensusPoint clean = census_point(0.065, d, kStarts, 5, false);
    REQUIRE(clean.unique_period_one);
    REQUIRE(clean.off_primary == 0);
    const CensusPoint robust = census_point(0.066, d, kStarts, 5, true);
    REQUIRE(robust.off_primary > 0);
    REQUIRE(robust.fragile == 0);
  }
  const CensusPoint fragile = census_point(0.064, StartDistribution::Gap, 3 * kStarts, 5, true);
  REQUIRE(fragile.off_primary > 0);
  REQUIRE(fragile.fragile * 10 >= fragile.off_primary * 9);  // nearly all (180/180 of 1000 measured)
}

TEST_CASE("report accuracy: engine impact times follow the contact tolerance over a long period-1 run") {
  // A at Γ = 0.1 locks onto its stable period-1 orbit, so errors do not grow along the run:
  // each impact's error is its own contact's, at most the tolerance (plus rounding).
  core::BeadPlateParams a;
  a.drive.amplitude = 0.1;
  a.drive.frequency = 50.0;
  a.room = 0.5;
  a.restitution = 0.5;
  constexpr int kImpacts = 2000;
  const auto reference = reference_impacts(a, 0.25, 10.0, kImpacts);
  REQUIRE(reference.size() == std::size_t(kImpacts));
  core::ContactOptions loose, tight;
  loose.time_tolerance = 1e-6;
  const EngineErrors l = engine_errors(a, 0.25, 10.0, reference, loose);
  const EngineErrors t = engine_errors(a, 0.25, 10.0, reference, tight);
  REQUIRE(l.impacts == kImpacts);
  REQUIRE(t.impacts == kImpacts);
  const double loose_max = *std::max_element(l.errors.begin(), l.errors.end());
  const double tight_max = *std::max_element(t.errors.begin(), t.errors.end());
  REQUIRE(loose_max <= loose.time_tolerance * kToleranceSlack);
  REQUIRE(tight_max < kEngineTightest);
  REQUIRE(tight_max * kPerStepReduction < loose_max);
}
