// The double-precision solver against the precise reference (precise_reference.hpp, 50
// digits, an independent route): every period-1 orbit of all_orbits and every window end
// of find_windows (stable and unique period-1 levels; every kind that ends them: fold,
// period doubling, grazing, the other branch's fold) on random parameter points over
// ε in (0.05, 0.95), H in (0.1, 2), f in (20, 150), g = 980. Each is held to the accuracy
// the READMEs state, and each end's reported error must bound its true error.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "syncseg/core/random.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// README ("Measured figures", ps_analysis/README.md §5): window ends are within their
// reported error, and within 1e-13 relative for ε < 0.95 (the largest over three samples of
// 200 random points, ~2400 ends, was 8.5e-14; median 2.5e-16; the large ones at ε > 0.9,
// where M(T1) loses ~log10(1/(1−ε)) digits). A fresh draw may land a little beyond the
// samples' largest: margin 2.
constexpr double kClaimedEndAccuracy = 1e-13;
constexpr double kEndMargin = 2.0;
// The reported error bounds the true one with no factor: the precise reference measured
// |true error| / reported error <= 0.87 over those ends and 0.40 at ε in (0.95, 0.999).
constexpr double kReportedErrorFactor = 1.0;
// ps_analysis/README.md §1: all_orbits' orbits agree with the reference to 2e-14 in φ1,
// in V / (Γω + gT) and in T1 / T (largest over 172 orbits of 60 random points), and their
// multipliers' trace to 2e-13 relative to 1 + |tr D| (D's elements reach 1e4 on unstable
// orbits). Margin 2, as for the ends.
constexpr double kClaimedOrbitAccuracy = 2e-14;
constexpr double kClaimedTraceAccuracy = 2e-13;
constexpr double kOrbitMargin = 2.0;
// The reference's own error estimate must be far below what it checks.
constexpr double kReferenceError = 1e-40;

struct Ranges {
  double eps_low = 0.05, eps_high = 0.95, f_low = 20.0, f_high = 150.0;
};

// H uniform in (0.1, 2); f log-uniform when the range spans more than a decade.
OrbitParams random_point(std::mt19937_64& rng, const Ranges& r = {}) {
  OrbitParams p;
  p.restitution = core::uniform(rng, r.eps_low, r.eps_high);
  p.room = core::uniform(rng, 0.1, 2.0);
  p.frequency = r.f_high > 10 * r.f_low ? std::exp(core::uniform(rng, std::log(r.f_low), std::log(r.f_high)))
                                        : core::uniform(rng, r.f_low, r.f_high);
  return p;
}

struct EndStatistics {
  int ends = 0;
  std::vector<double> relative;     // |Γ − reference| / Γ, for the README's median and 90 %
  double worst_relative = 0.0;
  double worst_error_ratio = 0.0;   // |Γ − reference| / reported error
  double worst_reported = 0.0;      // reported error / Γ
  double quantile(double q) {
    std::sort(relative.begin(), relative.end());
    return relative.empty() ? 0.0 : relative[std::size_t(q * double(relative.size() - 1))];
  }
};

// Every end of both levels against the reference (range ends are not boundary conditions);
// the accuracy claim is held where it is stated, ε < 0.95, the reported error everywhere.
void check_ends(const OrbitParams& p, EndStatistics& stats) {
  WindowOptions options;
  options.gamma_high = 10.0;  // no window is clipped at H <= 2
  const WindowReport r = find_windows(p, options);
  if (!r.stable) return;
  std::vector<WindowEnd> ends{r.stable->low, r.stable->high};
  for (const auto& u : r.unique) ends.insert(ends.end(), {u.low, u.high});
  for (const WindowEnd& e : ends) {
    if (e.kind == BoundaryKind::RangeEnd || e.kind == BoundaryKind::None) continue;
    const PreciseWindowEnd ref = precise_window_end(p, e.kind, e.orbit);
    INFO("eps " << p.restitution << " H " << p.room << " f " << p.frequency << "\n  " << e.describe()
                << "\n  reference " << ref.gamma_digits);
    REQUIRE(ref.converged);
    CHECK(ref.gamma_error <= kReferenceError * ref.gamma);
    CHECK(ref.orbit.residual <= kReferenceError);
    // Γ − reference, with the reference's low part: the difference is exact to ~1e-32.
    const double true_error = std::abs((e.gamma - ref.gamma) - ref.gamma_tail);
    CHECK(true_error <= kReportedErrorFactor * e.error);
    if (p.restitution < 0.95) CHECK(true_error <= kEndMargin * kClaimedEndAccuracy * ref.gamma);
    // The end's orbit is the reference's: the same phase, to the orbits' accuracy.
    CHECK(std::abs(e.orbit.phi1 - ref.orbit.phi1) <= 1e-6);
    ++stats.ends;
    stats.relative.push_back(true_error / ref.gamma);
    stats.worst_relative = std::max(stats.worst_relative, true_error / ref.gamma);
    stats.worst_error_ratio = std::max(stats.worst_error_ratio, true_error / e.error);
    stats.worst_reported = std::max(stats.worst_reported, e.error / e.gamma);
  }
}

void check_ends_of_draws(int draws, std::uint64_t seed, const Ranges& ranges = {}) {
  std::mt19937_64 rng(seed);
  EndStatistics stats;
  for (int k = 0; k < draws; ++k) check_ends(random_point(rng, ranges), stats);
  WARN(stats.ends << " window ends: relative error median " << stats.quantile(0.5) << ", 90 % "
                  << stats.quantile(0.9) << ", largest " << stats.worst_relative << "; largest true / reported error "
                  << stats.worst_error_ratio << "; largest reported error " << stats.worst_reported << " relative");
  CHECK(stats.ends >= 3 * draws);
}

}  // namespace

TEST_CASE("window ends agree with the precise reference within their reported error, on 30 random points",
          "[windows][precise]") {
  check_ends_of_draws(30, 7);
}

TEST_CASE("window ends agree with the precise reference within their reported error, on 200 random points",
          "[windows][precise][long]") {
  check_ends_of_draws(200, 8);
}

TEST_CASE("window ends are within their reported error beyond the ranges: eps up to 0.999 and f up to 5000",
          "[windows][precise]") {
  // Where M(T1) is worst conditioned (ε -> 1) and where the fold nears the pole (high f).
  check_ends_of_draws(8, 9, Ranges{0.95, 0.999, 20.0, 150.0});
  check_ends_of_draws(8, 10, Ranges{0.05, 0.95, 150.0, 5000.0});
}

TEST_CASE("the grazing right after the departure at eps -> 0 agrees with the precise reference", "[windows][precise]") {
  // regression_window_grazing_departure_test's point: the gap's minimum is only
  // ~sqrt(6εa/(Γω³ cos φ1)) after the impact (7e-4 of the flight at ε = 1e-6), where the
  // reference must find it. (At ε = 0 the touch is the departure itself, a degenerate root.)
  OrbitParams p;
  p.room = 0.48529648150906934;
  p.frequency = 33424.343753557376;
  p.gravity = 1604.5205014082264;
  for (const double eps : {1e-12, 1e-9, 1e-6, 1e-3}) {
    p.restitution = eps;
    const WindowReport r = find_windows(p);
    REQUIRE(r.stable);
    const WindowEnd& end = r.stable->high;
    REQUIRE(end.kind == BoundaryKind::Grazing);
    const PreciseWindowEnd ref = precise_window_end(p, end.kind, end.orbit);
    INFO("eps " << eps << ": " << end.describe() << ", reference " << ref.gamma_digits);
    REQUIRE(ref.converged);
    CHECK(std::abs((end.gamma - ref.gamma) - ref.gamma_tail) <= end.error);
  }
}

TEST_CASE("the paper's windows agree with the precise reference", "[windows][precise]") {
  // Species A and B (ε = 0.5, 0.8) at H = 0.5, f = 50, g = 980: every end of both levels.
  EndStatistics stats;
  for (const double eps : {0.5, 0.8}) {
    OrbitParams p;
    p.restitution = eps;
    check_ends(p, stats);
  }
  WARN("paper's parameters: " << stats.ends << " ends, largest relative error " << stats.worst_relative
                              << ", largest true / reported error " << stats.worst_error_ratio);
  CHECK(stats.ends == 8);
}

TEST_CASE("every orbit of all_orbits agrees with the precise reference on 40 random points", "[orbits][precise]") {
  std::mt19937_64 rng(11);
  int orbits = 0;
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    const OrbitParams p = random_point(rng);
    const double gamma = core::uniform(rng, 0.01, 1.0);
    for (const OrbitInfo& o : all_orbits(p, gamma).orbits) {
      const PreciseOrbit ref = precise_orbit(p, gamma, o.orbit);
      INFO("eps " << p.restitution << " H " << p.room << " f " << p.frequency << " Gamma " << gamma << "\n  "
                  << o.orbit.report());
      REQUIRE(ref.converged);
      const double v_scale = gamma * p.omega() + p.gravity * p.period();
      const double d_phi = std::abs(o.orbit.phi1 - ref.phi1);
      const double d_V = std::abs(o.orbit.V - ref.V) / v_scale;
      const double d_T1 = std::abs(o.orbit.T1 - ref.T1) / p.period();
      CHECK(d_phi <= kOrbitMargin * kClaimedOrbitAccuracy);
      CHECK(d_V <= kOrbitMargin * kClaimedOrbitAccuracy);
      CHECK(d_T1 <= kOrbitMargin * kClaimedOrbitAccuracy);
      const double d_trace = std::abs(o.multipliers.trace - ref.multipliers.trace) / (1 + std::abs(ref.multipliers.trace));
      CHECK(d_trace <= kOrbitMargin * kClaimedTraceAccuracy);
      CHECK(o.stable() == ref.multipliers.stable());
      worst = std::max({worst, d_phi, d_V, d_T1});
      ++orbits;
    }
  }
  WARN(orbits << " orbits: largest difference from the reference " << worst);
  CHECK(orbits >= 60);
}
