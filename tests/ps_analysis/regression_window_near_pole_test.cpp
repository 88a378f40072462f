// Regression: at g > 0, Γ(T1) has a pole at T1 = T/2, and as ε -> 1 or at very high f the
// fold at the window's low end sits within δ/T ≈ 1.3(1-ε)g/(ω²H) of it (3.8e-11 at ε = 0.5,
// f = 1e6). Two defects lost the window's low part: find_windows' uniform scan never
// explored the cell around the pole (its end samples both read Γ beyond the range, so it
// was not refined, and a piece could be joined across the pole), and the 2x2 system M(T1)
// lost ~log10(1/det) digits there (true orbits were even declared poles: `orbit` at
// ε = 0.999999999 found none). Fixed in orbit_equations.cpp (the offset form in
// δ = T1 - T/2, OrbitFamily::offset_system; and, for ε -> 1, complete_orbit's V from (ii),
// as (i) fixes V only through (1-ε²)V) and windows.cpp / orbit_solver.cpp (samples
// T/2 ± T·2^-k down to the parameter's resolution and the pole itself, at g > 0; window
// ends near the pole root-found in ln|δ|).
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg::ps;

namespace {

// Γ_min(exact)/Γ_min(closed) - 1 is O((g/Γω²)²) (< 1e-20 at f >= 1e7, ε = 0.5) and Γ is flat
// at the fold, so only the family's round-off remains: the README's closed-form claim,
// <= 8e-16 relative (measured 2.2e-16 here), with margin 2.
constexpr double kFoldVsClosedForm = 2 * 8e-16;
// At ε = 0.9999 the fold stays at the closed form within ~1.5e-7 relative (measured at
// f = 1000, where g/Γω² = 3 is not small); allowed 1e-6 between frequencies.
constexpr double kFoldAcrossFrequencies = 1e-6;
// Both forms are exact algebra; where M is well conditioned (|det| >= 1e-3 of its rows'
// norms) they agree to round-off, amplified at most by 1/det.
constexpr double kFormsAgree = 1e-11;
// Scaled residual of equations (i)-(iii) at an offset-form point: round-off.
constexpr double kResidual = 1e-13;

}  // namespace

TEST_CASE("regression: the window's low end at very high f is the closed-form fold", "[regression][windows]") {
  const ClosedFormWindow cf = closed_form_window(0.5, 0.5);
  for (const double f : {1e7, 1e8}) {
    OrbitParams p;
    p.restitution = 0.5;
    p.room = 0.5;
    p.frequency = f;
    const WindowReport r = find_windows(p);
    INFO("f " << f << "\n" << r.report());
    REQUIRE(r.stable);
    CHECK(std::abs(r.stable->low.gamma / cf.gamma_min - 1.0) <= kFoldVsClosedForm);
    CHECK(r.stable->low.kind == BoundaryKind::Fold);
    REQUIRE_FALSE(r.unique.empty());
    CHECK(std::abs(r.unique.front().low.gamma / cf.gamma_min - 1.0) <= kFoldVsClosedForm);
    // The stable window still reaches past Γ_max (it ends in the period doubling).
    CHECK(r.stable->high.gamma > cf.gamma_max);
  }
}

TEST_CASE("regression: at eps = 0.9999 the window's low end does not move with f", "[regression][windows]") {
  OrbitParams p;
  p.restitution = 0.9999;
  p.frequency = 1000.0;
  // The fold (Γ ≈ 8.6e-6) lies below the default range's 1e-4; the window is clipped to
  // the searched range (once sampling relative to gamma_high hid that and reported it).
  WindowOptions o;
  o.gamma_low = 1e-7;
  const WindowReport low_f = find_windows(p, o);
  p.frequency = 1e4;
  const WindowReport high_f = find_windows(p, o);
  INFO(low_f.report() << high_f.report());
  REQUIRE(low_f.stable);
  REQUIRE(high_f.stable);
  const double gmin = closed_form_window(0.9999, p.room).gamma_min;
  CHECK(std::abs(low_f.stable->low.gamma / gmin - 1.0) <= kFoldAcrossFrequencies);
  CHECK(std::abs(high_f.stable->low.gamma / low_f.stable->low.gamma - 1.0) <= kFoldAcrossFrequencies);
  CHECK(high_f.stable->low.kind == BoundaryKind::Fold);
}

TEST_CASE("the offset form agrees with M(T1) where both are valid, and solves (i)-(iii) near the pole",
          "[regression][orbit_equations]") {
  for (const double eps : {0.0, 0.5, 0.9, 0.999999})
    for (const double f : {50.0, 1e4})
      for (const double g : {980.0, 0.0}) {
        OrbitParams p;
        p.restitution = eps;
        p.frequency = f;
        p.gravity = g;
        const OrbitFamily family(p);
        const double T = p.period();
        for (const double x : {-0.3, -0.1, -0.01, -1e-3, 1e-3, 0.01, 0.1, 0.3}) {
          const double T1 = 0.5 * T + x * T;
          const double delta = T1 - 0.5 * T;  // exact
          Eigen::Matrix2d M, R;
          Eigen::Vector2d c, d;
          family.system(T1, M, c);
          family.offset_system(delta, R, d);
          const double det_rel = M.determinant() / (M.row(0).norm() * M.row(1).norm());
          if (std::abs(det_rel) < 1e-3) continue;  // M itself not trusted there
          INFO("eps " << eps << " f " << f << " g " << g << " x " << x);
          // Row 0 is unchanged; row 1 is row 0 + row 1.
          CHECK((R.row(0) - M.row(0)).norm() <= 1e-14 * M.row(0).norm());
          CHECK((R.row(1) - M.row(0) - M.row(1)).norm() <= 1e-13 * M.row(0).norm());
          CHECK(std::abs(d(1) - c(0) - c(1)) <= 1e-13 * (std::abs(c(0)) + std::abs(c(1))));
          const Eigen::Vector2d y_old = M.partialPivLu().solve(c);
          const Eigen::Vector2d y_new = R.partialPivLu().solve(d);
          CHECK((y_new - y_old).norm() <= kFormsAgree * y_old.norm());
          // at() uses M(T1) here and reports the same point.
          const auto pt = family.at(T1);
          CHECK_FALSE(pt.offset);
          CHECK((pt.y - y_old).norm() <= 1e-15 * y_old.norm());
        }
      }
  // Near the pole, where M(T1) has lost most of its digits, the offset form's points
  // still solve the original equations to round-off.
  // (ε, f) pairs inside what OrbitParams::validate accepts: at ε = 1 - 1e-9 f <= ~5e3.
  for (const auto& [eps, f] : {std::pair{0.5, 50.0}, std::pair{0.5, 1e6}, std::pair{0.999999999, 50.0},
                               std::pair{0.999999999, 4e3}}) {
      OrbitParams p;
      p.restitution = eps;
      p.frequency = f;
      const OrbitFamily family(p);
      const double T = p.period();
      for (const int k : {20, 30, 40, 45})
        for (const double sign : {-1.0, 1.0}) {
          const double T1 = 0.5 * T + sign * std::ldexp(T, -k);
          const auto pt = family.at(T1);
          INFO("eps " << eps << " f " << f << " T1 = T/2 " << (sign > 0 ? "+" : "-") << " T 2^-" << k);
          REQUIRE(pt.regular);
          CHECK(pt.offset);
          const Orbit o = family.orbit(T1);
          const auto res = orbit_residuals(p, pt.gamma, o.V, o.phi1, o.T1);
          CHECK(scaled_residual(p, pt.gamma, res) <= kResidual * (1.0 + pt.gamma / p.room));
        }
      CHECK_FALSE(family.at(0.5 * T).regular);  // δ = 0 is the pole
    }
}

TEST_CASE("regression: orbit finds the closed-form pair at eps = 0.999999999", "[regression][orbit_solver]") {
  // The scene data/scenes/orbit.toml with ε -> 1: Γ = 0.1 lies between the closed forms
  // Γ_min ≈ 8e-11 and Γ_max ≈ 0.170, so two symmetric-like orbits exist, one stable.
  for (const double eps : {0.999999, 0.999999999}) {
    OrbitParams p;
    p.restitution = eps;
    p.frequency = 50.0;
    const double gamma = 0.1;
    const ClosedFormWindow cf = closed_form_window(eps, p.room);
    REQUIRE(cf.gamma_min < gamma);
    REQUIRE(gamma < cf.gamma_max);
    const OrbitSet set = all_orbits(p, gamma);
    INFO("eps " << eps << "\n" << set.report());
    CHECK(set.orbits.size() == 2);
    CHECK(set.admissible_count() == 2);
    CHECK(set.stable_count() == 1);
    for (const auto& o : set.orbits) CHECK(o.residual <= 1e-12);
  }
}
