// PS windows: the g = 0 closed forms to round-off, the convergence laws as f grows, the
// defining condition at every window end (recomputed independently), a brute-force scan
// with core's engine, empty ranges, bad options, and the paper's Fig. 3 window.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// The READMEs' claims, each held with kClaimMargin (a claim is the largest of a sample of
// cases; a case nearby may land a little beyond it):
// at g = 0 the stable window's ends are the closed forms to round-off, <= 8e-16 relative
// (measured 7.8e-16 over the 18 cases below, the closed forms' own rounding included);
constexpr double kClaimedClosedForm = 8e-16;
// every end reports an achieved error <= 1e-14 relative at these parameters (ε = 0.5, 0.8,
// f = 50-800; measured 9.5e-15), and that error bounds its true one
// (window_reference_test holds that against the precise reference).
constexpr double kClaimedReportedError = 1e-14;
constexpr double kClaimMargin = 2.0;
constexpr double kClosedFormTol = kClaimMargin * kClaimedClosedForm;
// A multiplier at a window end, recomputed from the end's orbit: λ - (±1) is linear in the
// family parameter, which is bracketed to 1e-15 T; the slope dλ/d(T1/T) is at most ~1e5
// near the pole of Γ(T1), so 1e-8 leaves margin.
constexpr double kMultiplierAtEnd = 1e-8;
// The same multiplier from central differences of core's engine (steps 1e-6, see
// jacobian_test): good to ~1e-5 of |D|.
constexpr double kFdMultiplierAtEnd = 1e-4;
constexpr double kFdStep = 1e-6;
// One period of core's engine repeats an exact orbit to ~1e-13.
constexpr double kRepeatTol = 1e-10;

OrbitParams species_a(double f = 50.0, double g = 980.0) {
  OrbitParams p;
  p.restitution = 0.5;
  p.frequency = f;
  p.gravity = g;
  return p;
}

double distance_to(const Multipliers& m, double target) {
  return std::min(std::abs(m.lambda[0] - target), std::abs(m.lambda[1] - target));
}

// Least-squares slope of log y against log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a;
    sy += b;
    sxx += a * a;
    sxy += a * b;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Checks the defining condition of a window end from scratch: rebuild the orbit from its
// (Γ, φ1, T1), recompute D analytically and by finite differences of core's engine, and
// confirm the orbit is real (the engine repeats it).
void check_end(const OrbitParams& p, const WindowEnd& end, double target) {
  INFO("end: " << end.describe() << "\n  " << end.orbit.report());
  REQUIRE(std::isfinite(end.gamma));
  CHECK(end.error <= kClaimMargin * kClaimedReportedError * end.gamma);
  CHECK(end.orbit.gamma == end.gamma);
  const Orbit o = complete_orbit(p, end.orbit.gamma, end.orbit.phi1, end.orbit.T1);
  const Eigen::Vector3d r = orbit_residuals(p, o.gamma, o.V, o.phi1, o.T1);
  CHECK(scaled_residual(p, o.gamma, r) <= 1e-12);
  const Multipliers m = multipliers(orbit_jacobian(p, o));
  INFO("recomputed " << m.report());
  CHECK(distance_to(m, target) <= kMultiplierAtEnd);
  const core::BounceEngine engine(p.at(o.gamma));
  const double vs = o.gamma * p.omega();
  const FiniteDifferenceJacobian fd = finite_difference_jacobian(engine, o.V, o.phi1, kFdStep * vs, kFdStep);
  REQUIRE(fd.ok);
  const Multipliers mfd = multipliers(fd.D);
  INFO("finite differences " << mfd.report());
  CHECK(distance_to(mfd, target) <= kFdMultiplierAtEnd);
  const test::Repeat rep = test::engine_repeat(p, o.gamma, o.V, o.phi1);
  CHECK(rep.ok);
  CHECK(rep.dV <= kRepeatTol);
  CHECK(rep.dphi <= kRepeatTol);
}

}  // namespace

TEST_CASE("g = 0: the exact windows are the closed forms, fold below and pitchfork above", "[windows]") {
  for (const double eps : {0.2, 0.5, 0.8})
    for (const double H : {0.3, 0.5, 1.0})
      for (const double f : {50.0, 200.0}) {
        if (f != 50.0 && !(eps == 0.5 && H == 0.5)) continue;  // at g = 0, f only scales time
        OrbitParams p;
        p.restitution = eps;
        p.room = H;
        p.frequency = f;
        p.gravity = 0.0;
        const WindowReport r = find_windows(p);
        // The closed forms by hand, not closed_form_window (tested on its own).
        const double sigma = 0.5 * std::numbers::pi * (1 + eps) / (1 - eps);
        const double pi2 = std::numbers::pi * std::numbers::pi;
        const double gmin = H / (2 * std::sqrt(1 + sigma * sigma));
        const double gmax = H * std::sqrt(16 * sigma * sigma + pi2 * pi2) / (2 * sigma * (pi2 - 4));
        INFO("eps " << eps << " H " << H << " f " << f << "\n" << r.report());
        REQUIRE(r.stable);
        CHECK(r.stable->low.gamma == Approx(gmin).epsilon(kClosedFormTol));
        CHECK(r.stable->high.gamma == Approx(gmax).epsilon(kClosedFormTol));
        CHECK(r.stable->low.kind == BoundaryKind::Fold);
        CHECK(r.stable->high.kind == BoundaryKind::Pitchfork);
        // The primary orbit is symmetric: T1 = T/2 at both ends.
        CHECK(r.stable->low.orbit.T1 == Approx(0.5 * p.period()).epsilon(1e-15));
        CHECK(r.stable->high.orbit.T1 == Approx(0.5 * p.period()).epsilon(1e-15));
        // Both ends are λ = +1 (fold; pitchfork, where the half-period map has -1).
        check_end(p, r.stable->low, +1.0);
        check_end(p, r.stable->high, +1.0);
        // Level 2 ends where the asymmetric pair is born, in the same pitchfork. Those
        // orbits come from the T1 family, singular at T/2, so this end is only as good as
        // its own stated error (~1e-11): check it within that bound.
        REQUIRE(r.unique.size() == 1);
        CHECK(r.unique[0].low.gamma == r.stable->low.gamma);
        CHECK(std::abs(r.unique[0].high.gamma - gmax) <= r.unique[0].high.error + 1e-14 * gmax);
        CHECK(r.unique[0].high.kind == BoundaryKind::Pitchfork);
        CHECK(r.max_error <= kClaimMargin * kClaimedReportedError * gmax);
        // The stable ends are within their reported error of the closed forms (but for the
        // closed forms' own rounding, a few ulps).
        CHECK(std::abs(r.stable->low.gamma - gmin) <= r.stable->low.error + 4 * test::kRound * gmin);
        CHECK(std::abs(r.stable->high.gamma - gmax) <= r.stable->high.error + 4 * test::kRound * gmax);
      }
}

TEST_CASE("g > 0: the window ends converge to the closed forms at the predicted rates", "[windows]") {
  const ClosedFormWindow c = closed_form_window(0.5, 0.5);
  std::vector<double> x_low, d_low, x_high, d_high;
  for (const double f : {50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0}) {
    const OrbitParams p = species_a(f);
    const WindowReport r = find_windows(p);
    INFO("f = " << f << "\n" << r.report());
    REQUIRE(r.stable);
    REQUIRE_FALSE(r.unique.empty());
    CHECK(r.stable->low.kind == BoundaryKind::Fold);
    CHECK(r.stable->high.kind == BoundaryKind::PeriodDoubling);
    CHECK(r.unique.front().high.kind == BoundaryKind::OtherBranchFold);
    const double w2 = p.omega() * p.omega();
    const double dl = r.stable->low.gamma / c.gamma_min - 1.0;
    const double dh = r.unique.front().high.gamma / c.gamma_max - 1.0;
    CHECK(dl > 0.0);  // gravity narrows the window from below...
    CHECK(dh > 0.0);  // ...and the imperfect pitchfork moves the unique end up
    // The stable level's end is a period doubling near 1.41 Γ_max, not Γ_max.
    CHECK(r.stable->high.gamma / c.gamma_max - 1.0 > 0.25);
    if (f >= 400.0) {  // the asymptotic regime, g/(Γω²) < 0.012
      x_low.push_back(p.gravity / (c.gamma_min * w2));
      d_low.push_back(dl);
      x_high.push_back(p.gravity / (c.gamma_max * w2));
      d_high.push_back(dh);
    }
  }
  const double s_low = loglog_slope(x_low, d_low), s_high = loglog_slope(x_high, d_high);
  WARN("convergence slopes in g/(Gamma omega^2): low end " << s_low << " (expect 2), unique high end " << s_high
                                                            << " (expect 2/3)");
  // Fits over five doublings of f in the asymptotic regime; the next-order corrections are
  // relatively O(x) for the fold and O(x^(2/3)) for the pitchfork, < 0.01 there.
  constexpr double kSlopeBand = 0.03;
  CHECK(s_low == Approx(2.0).margin(kSlopeBand));
  CHECK(s_high == Approx(2.0 / 3.0).margin(kSlopeBand));
}

TEST_CASE("every window end satisfies its defining condition, recomputed independently", "[windows]") {
  for (const auto& [eps, f] : std::vector<std::pair<double, double>>{{0.5, 50.0}, {0.5, 200.0}, {0.8, 50.0}, {0.5, 800.0}}) {
    OrbitParams p = species_a(f);
    p.restitution = eps;
    const WindowReport r = find_windows(p);
    INFO("eps " << eps << " f " << f << "\n" << r.report());
    REQUIRE(r.stable);
    REQUIRE(r.stable->low.kind == BoundaryKind::Fold);
    check_end(p, r.stable->low, +1.0);
    REQUIRE(r.stable->high.kind == BoundaryKind::PeriodDoubling);
    check_end(p, r.stable->high, -1.0);
    for (const auto& u : r.unique)
      if (u.high.kind == BoundaryKind::OtherBranchFold) check_end(p, u.high, +1.0);  // the other branch's fold
    CHECK(r.max_error <= kClaimMargin * kClaimedReportedError * WindowOptions{}.gamma_high);

    // The solver sees the fold: no orbit just below Γ_min, a stable one just above it.
    const double gl = r.stable->low.gamma;
    CHECK(all_orbits(p, gl * (1 - 1e-6)).orbits.empty());
    CHECK(all_orbits(p, gl * (1 + 1e-6)).stable_count() == 1);
    // And the period doubling: the primary orbit (continued by its T1) is stable just
    // below the end and unstable just above it.
    const double gh = r.stable->high.gamma;
    auto primary_near = [&](double gamma) {
      const OrbitSet s = all_orbits(p, gamma);
      const OrbitInfo* best = nullptr;
      for (const auto& o : s.orbits)
        if (!best || std::abs(o.orbit.T1 - r.stable->high.orbit.T1) < std::abs(best->orbit.T1 - r.stable->high.orbit.T1))
          best = &o;
      REQUIRE(best);
      CHECK(std::abs(best->orbit.T1 - r.stable->high.orbit.T1) < 1e-3 * p.period());
      return *best;
    };
    const OrbitInfo below = primary_near(gh * (1 - 1e-6)), above = primary_near(gh * (1 + 1e-6));
    CHECK(below.admissible());
    CHECK(below.stable());
    CHECK_FALSE(above.stable());
  }
}

TEST_CASE("brute force: core's engine shows a single period-1 phase exactly inside the unique window",
          "[windows][long]") {
  // 120 values of Γ; at each, 6 beads from spread-out states run 600 periods through core's
  // engine, then 60 periods are recorded (the riding motions near the fold ride once every
  // ~17-30 periods). A bead "ends period-1" when its recorded motion is impacts only, one
  // bottom and one top per period, with one bottom phase. The engine
  // says PS when every bead that moves by impacts only ends period-1, at least one does,
  // and all share one phase. Beads that end chattering/riding are not period-1 motions and
  // do not count here (level 3, basin.hpp, is about them).
  const OrbitParams p = species_a();
  const WindowReport r = find_windows(p);
  REQUIRE(r.stable);
  constexpr int kGammas = 120, kBeads = 6, kTransient = 600, kRecord = 60;
  constexpr double lo = 0.02, hi = 0.30, step = (hi - lo) / kGammas;
  // A bead has converged when its phase is constant to this (distinct period-1 orbits here
  // differ by > 0.5 rad; a transient with |λ| <= 0.97 has shrunk by 1e-8 in 600 periods).
  constexpr double kOnePhase = 1e-6;
  std::vector<double> ends{r.stable->low.gamma, r.stable->high.gamma};
  for (const auto& u : r.unique) {
    ends.push_back(u.low.gamma);
    ends.push_back(u.high.gamma);
  }
  int compared = 0, agree = 0, riding_inside = 0;
  for (int k = 0; k < kGammas; ++k) {
    const double gamma = lo + step * (k + 0.5);
    const bool near_end = std::any_of(ends.begin(), ends.end(), [&](double e) { return std::abs(gamma - e) < 1.5 * step; });
    const core::BounceEngine engine(p.at(gamma));
    std::vector<double> phases;
    int riding = 0, other = 0;
    for (int b = 0; b < kBeads; ++b) {
      const double phase0 = test::kTwoPi * 0.37 * b / kBeads;
      const double z0 = gamma * std::sin(phase0) + p.room * (b + 0.5) / kBeads;
      const double v0 = (b % 2 ? 1.0 : -1.0) * 50.0 * (b + 1) / kBeads;
      core::BeadState st = engine.flying(z0, v0, core::Instant::from_phase(phase0));
      const core::RunSummary s = engine.run(st, kTransient);
      if (s.status != core::RunStatus::Completed) {
        ++riding;
        continue;
      }
      const auto ev = engine.events(st, kRecord);
      int bottom = 0, top = 0;
      bool impacts_only = true;
      std::vector<double> mine;
      for (const auto& e : ev) {
        if (e.kind != core::EventKind::Impact) impacts_only = false;
        else if (e.plate == core::Plate::Bottom) {
          ++bottom;
          mine.push_back(e.phase());
        } else {
          ++top;
        }
      }
      if (!impacts_only) {
        ++riding;
        continue;
      }
      const bool one_each = std::abs(bottom - kRecord) <= 1 && std::abs(top - kRecord) <= 1;
      const bool one_phase = std::all_of(mine.begin(), mine.end(), [&](double x) {
        return test::circular_distance(x, mine.front()) <= kOnePhase;
      });
      if (one_each && one_phase && !mine.empty()) phases.push_back(mine.front());
      else ++other;  // period-n, chaotic, or not yet settled
    }
    const bool engine_ps = other == 0 && !phases.empty() && std::all_of(phases.begin(), phases.end(), [&](double x) {
      return test::circular_distance(x, phases.front()) <= 1e3 * kOnePhase;
    });
    const bool inside = std::any_of(r.unique.begin(), r.unique.end(),
                                    [&](const GammaInterval& u) { return gamma > u.low.gamma && gamma < u.high.gamma; });
    if (inside && riding > 0) ++riding_inside;
    if (near_end) continue;
    ++compared;
    agree += engine_ps == inside ? 1 : 0;
    INFO("Gamma " << gamma << ": engine " << (engine_ps ? "PS" : "no PS") << " (" << phases.size()
                  << " beads period-1, " << other << " other, " << riding << " riding), unique window " << (inside ? "yes" : "no"));
    CHECK(engine_ps == inside);
  }
  CHECK(compared >= 100);
  WARN("brute force: " << agree << "/" << compared << " Gamma values agree; " << riding_inside
                       << " Gamma values inside the unique window also have a riding/chattering bead");
}

// B (ε = 0.8) at f = 30: the primary orbit period-doubles at Γ = 0.0574 and the family is
// stable again from 0.0775; other_stable() is every non-primary piece, ordered by Γ, and
// all_orbits (the orbit equations solved at one Γ) finds a stable orbit inside each piece and
// none in the gap below the first.
TEST_CASE("other_stable: the non-primary pieces, each holding a stable orbit of all_orbits", "[windows]") {
  OrbitParams p = species_a(30.0);
  p.restitution = 0.8;
  const WindowReport w = find_windows(p);
  const auto other = w.other_stable();
  REQUIRE(w.stable);
  REQUIRE(other.size() == std::size_t(std::count_if(w.pieces.begin(), w.pieces.end(),
                                                     [](const StablePiece& s) { return !s.primary; })));
  REQUIRE_FALSE(other.empty());
  for (std::size_t k = 0; k < other.size(); ++k) {
    INFO("piece " << k << ": " << other[k].low.gamma << " .. " << other[k].high.gamma);
    if (k > 0) CHECK(other[k - 1].high.gamma <= other[k].low.gamma);
    CHECK(all_orbits(p, 0.5 * (other[k].low.gamma + other[k].high.gamma)).stable_count() >= 1);
  }
  CHECK(w.stable->high.gamma < other.front().low.gamma);
  CHECK(all_orbits(p, 0.5 * (w.stable->high.gamma + other.front().low.gamma)).stable_count() == 0);
}

TEST_CASE("a range with no window is reported empty, without NaN", "[windows]") {
  WindowOptions o;
  o.gamma_low = 0.5;
  o.gamma_high = 0.6;
  const WindowReport r = find_windows(species_a(), o);
  CHECK_FALSE(r.stable);
  CHECK(r.unique.empty());
  CHECK(std::isfinite(r.max_error));
  CHECK(r.report().find("no PS window") != std::string::npos);
  CHECK(r.report().find("nan") == std::string::npos);
  // A range strictly inside the window: both ends are range ends, the orbit stable between.
  o.gamma_low = 0.1;
  o.gamma_high = 0.15;
  const WindowReport inner = find_windows(species_a(), o);
  REQUIRE(inner.stable);
  CHECK(inner.stable->low.kind == BoundaryKind::RangeEnd);
  CHECK(inner.stable->high.kind == BoundaryKind::RangeEnd);
  CHECK(inner.stable->low.gamma == Approx(0.1).margin(2e-3 * 0.15));  // nearest sample
  CHECK(inner.stable->high.gamma == Approx(0.15).margin(2e-3 * 0.15));
}

TEST_CASE("bad WindowOptions throw naming the key", "[windows][errors]") {
  auto key_of = [](const WindowOptions& o) -> std::string {
    try {
      find_windows(species_a(), o);
    } catch (const core::ParameterError& e) {
      return e.name();
    }
    return "(no throw)";
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  WindowOptions o;
  o.gamma_low = 0.0;
  CHECK(key_of(o) == "window.gamma_low");
  o = {};
  o.gamma_low = nan;
  CHECK(key_of(o) == "window.gamma_low");
  o = {};
  o.gamma_high = -1.0;
  CHECK(key_of(o) == "window.gamma_high");
  o = {};
  o.gamma_low = 0.3;
  o.gamma_high = 0.2;
  CHECK(key_of(o) == "window.gamma_high");
  o = {};
  o.grid = 63;
  CHECK(key_of(o) == "window.grid");
  o = {};
  o.max_gamma_step = 0.0;
  CHECK(key_of(o) == "window.max_gamma_step");
  o = {};
  o.max_gamma_step = 0.6;
  CHECK(key_of(o) == "window.max_gamma_step");
  o = {};
  o.parameter_tolerance = 1e-3;
  CHECK(key_of(o) == "window.parameter_tolerance");
  OrbitParams bad = species_a();
  bad.restitution = 1.0;
  CHECK_THROWS_AS(find_windows(bad), core::ParameterError);
}

TEST_CASE("paper's Fig. 3 (f = 50, eps_A = 0.5): levels 1 and 2", "[windows][paper]") {
  const WindowReport r = find_windows(species_a());
  REQUIRE(r.stable);
  REQUIRE(r.unique.size() == 1);
  const ClosedFormWindow c = closed_form_window(0.5, 0.5);
  INFO(r.report());
  // Both levels start at the fold, above the closed form (gravity narrows the window).
  CHECK(r.unique[0].low.gamma == r.stable->low.gamma);
  CHECK(r.stable->low.gamma > c.gamma_min);
  // The unique level ends below the stable one (another stable orbit appears first).
  CHECK(r.unique[0].high.gamma < r.stable->high.gamma);
  WARN("f = 50, eps = 0.5: stable " << r.stable->low.gamma << " .. " << r.stable->high.gamma << ", unique "
                                    << r.unique[0].low.gamma << " .. " << r.unique[0].high.gamma
                                    << " (paper: about 0.06 .. 0.18; closed form " << c.gamma_min << " .. "
                                    << c.gamma_max << ")");
  // The README's point: the exact upper end is well above the paper's 0.18.
  CHECK(r.unique[0].high.gamma - 0.18 > 0.03);
}

TEST_CASE("paper's Fig. 3 (f = 50, eps_A = 0.5): the unique-attractor level", "[windows][paper][long]") {
  const OrbitParams p = species_a();
  const WindowReport r = find_windows(p);
  const AttractorWindow w = unique_attractor_window(p, r);
  INFO(w.report());
  REQUIRE_FALSE(w.intervals.empty());
  // The attractor set has holes (riding cycles in narrow Γ ranges): PS starts at the first
  // interval's low end and ends at the last interval's high end.
  const AttractorInterval& first = w.intervals.front();
  const AttractorInterval& last = w.intervals.back();
  // Fig. 3 reads "about 0.06 < Γ < 0.18".
  CHECK(first.low == Approx(0.06).margin(0.01));
  CHECK(first.low > r.unique[0].low.gamma);  // riding cycles take over just above the fold
  WARN("unique attractor: " << first.low << " .. " << last.high << " in " << w.intervals.size()
                            << " intervals (+-" << first.resolution << "); paper's upper end 0.18 differs by "
                            << last.high - 0.18);
  CHECK(last.high - 0.18 > 0.03);
  // The last interval is the long one, ending where level 2 ends.
  CHECK(last.high == Approx(r.unique[0].high.gamma).margin(2.0 * last.resolution));
}
