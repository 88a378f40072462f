// The paper's closed-form window: hand-computed values, limits, the defining conditions
// on the g = 0 symmetric orbits (via the orbit equations, D and core's engine), bad input.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double pi2 = pi * pi;
// The formulas are a handful of operations: a few ulps.
constexpr double kFormulaTol = 1e-14;

}  // namespace

TEST_CASE("closed forms at hand-computed sigma", "[closed_forms]") {
  // ε = 0: σ = π/2, Γ_min = H/√(4+π²), Γ_max = H√(4+π²)/(π²-4).
  // ε = 1/3: σ = π, Γ_min = H/(2√(1+π²)), Γ_max = H√(16+π²)/(2(π²-4)).
  // ε = 1/2: σ = 3π/2, Γ_min = H/√(4+9π²), Γ_max = H√(36+π²)/(3(π²-4)).
  struct Hand {
    double eps, sigma, gmin_over_H, gmax_over_H;
  };
  const std::vector<Hand> hand = {
      {0.0, pi / 2, 1 / std::sqrt(4 + pi2), std::sqrt(4 + pi2) / (pi2 - 4)},
      {1.0 / 3.0, pi, 1 / (2 * std::sqrt(1 + pi2)), std::sqrt(16 + pi2) / (2 * (pi2 - 4))},
      {0.5, 1.5 * pi, 1 / std::sqrt(4 + 9 * pi2), std::sqrt(36 + pi2) / (3 * (pi2 - 4))},
  };
  for (const auto& h : hand)
    for (const double H : {0.5, 1.0, 2.5}) {
      const ClosedFormWindow w = closed_form_window(h.eps, H);
      INFO("eps " << h.eps << " H " << H);
      CHECK(w.sigma == Approx(h.sigma).epsilon(kFormulaTol));
      CHECK(w.gamma_min == Approx(h.gmin_over_H * H).epsilon(kFormulaTol));
      CHECK(w.gamma_max == Approx(h.gmax_over_H * H).epsilon(kFormulaTol));
    }
  // The paper's species A at H = 0.5: the README's 0.0519 and 0.192.
  const ClosedFormWindow a = closed_form_window(0.5, 0.5);
  CHECK(a.gamma_min == Approx(0.05190).margin(5e-5));
  CHECK(a.gamma_max == Approx(0.19231).margin(5e-5));
}

TEST_CASE("closed forms: limits eps -> 0 and eps -> 1, monotonicity, scaling with H", "[closed_forms]") {
  // ε -> 0: continuous (σ -> π/2).
  const ClosedFormWindow w0 = closed_form_window(0.0, 1.0), w0p = closed_form_window(1e-9, 1.0);
  CHECK(w0p.gamma_min == Approx(w0.gamma_min).epsilon(1e-8));
  CHECK(w0p.gamma_max == Approx(w0.gamma_max).epsilon(1e-8));

  // ε -> 1: σ -> ∞. Γ_min ~ H/(2σ) -> 0, but Γ_max -> 2H/(π² - 4) (√(16σ² + π⁴) -> 4σ),
  // a finite limit; the ratio Γ_max/Γ_min ~ 4σ/(π² - 4) -> ∞.
  for (const double gap : {1e-3, 1e-6, 1e-9}) {
    const double eps = 1.0 - gap;
    const ClosedFormWindow w = closed_form_window(eps, 1.0);
    INFO("eps = 1 - " << gap << ", sigma " << w.sigma);
    const double s2 = w.sigma * w.sigma;
    // Relative corrections are O(1/σ²) for both.
    CHECK(w.gamma_min * 2 * w.sigma == Approx(1.0).epsilon(1.0 / s2 + 1e-14));
    CHECK(w.gamma_max == Approx(2.0 / (pi2 - 4)).epsilon(pi2 * pi2 / (16 * s2) + 1e-14));
    CHECK(w.gamma_max / w.gamma_min == Approx(4 * w.sigma / (pi2 - 4)).epsilon((pi2 * pi2 / 16 + 1) / s2 + 1e-12));
  }
  // Both ends decrease with ε; the window never closes.
  double last_min = std::numeric_limits<double>::infinity(), last_max = last_min;
  for (int k = 0; k < 100; ++k) {
    const double eps = 0.0099 * k;
    const ClosedFormWindow w = closed_form_window(eps, 0.5);
    CHECK(w.gamma_min < last_min);
    CHECK(w.gamma_max < last_max);
    CHECK(w.gamma_max > w.gamma_min);
    last_min = w.gamma_min;
    last_max = w.gamma_max;
  }
  // Linear in H.
  const ClosedFormWindow h1 = closed_form_window(0.7, 0.3), h2 = closed_form_window(0.7, 1.2);
  CHECK(h2.gamma_min == Approx(4.0 * h1.gamma_min).epsilon(kFormulaTol));
  CHECK(h2.gamma_max == Approx(4.0 * h1.gamma_max).epsilon(kFormulaTol));
  CHECK(h2.sigma == h1.sigma);
}

TEST_CASE("closed forms are the fold and the pitchfork of the g = 0 symmetric orbit", "[closed_forms]") {
  // At g = 0 a symmetric orbit has T1 = T/2 and 2Γ(σ cos φ1 + sin φ1) = H. Build the two
  // critical orbits from the README's phases and check them with the orbit equations, D,
  // and finite differences of core's engine.
  for (const double eps : {0.2, 0.5, 0.8}) {
    OrbitParams p;
    p.restitution = eps;
    p.gravity = 0.0;
    p.room = 0.5;
    const ClosedFormWindow w = closed_form_window(eps, p.room);
    const double T = p.period();
    struct Critical {
      const char* name;
      double gamma, phi1;
    };
    const std::vector<Critical> crit = {{"fold", w.gamma_min, std::atan(1.0 / w.sigma)},
                                        {"pitchfork", w.gamma_max, std::atan2(-4.0 * w.sigma, pi2)}};
    for (const auto& c : crit) {
      INFO("eps " << eps << ", " << c.name << " at Gamma " << c.gamma << ", phi1 " << c.phi1);
      // The symmetric-orbit condition holds.
      CHECK(2 * c.gamma * (w.sigma * std::cos(c.phi1) + std::sin(c.phi1)) == Approx(p.room).epsilon(1e-14));
      const Orbit o = complete_orbit(p, c.gamma, c.phi1, 0.5 * T);
      CHECK(scaled_residual(p, c.gamma, orbit_residuals(p, c.gamma, o.V, o.phi1, o.T1)) <= 1e-13);
      // Symmetric: V = -(2σ/π)ΓωC1 and V_top = -V.
      CHECK(o.V == Approx(-(2 * w.sigma / pi) * c.gamma * p.omega() * std::cos(c.phi1)).epsilon(1e-13));
      CHECK(o.V_top == Approx(-o.V).epsilon(1e-13));
      // D has the multiplier +1 (both ends: the fold, and the pitchfork where the
      // half-period map K = M J has -1, so D = K² has +1).
      const Eigen::Matrix2d D = orbit_jacobian(p, o);
      const Multipliers m = multipliers(D);
      INFO(m.report());
      const double to_one = std::min(std::abs(m.lambda[0] - 1.0), std::abs(m.lambda[1] - 1.0));
      CHECK(to_one <= 1e-12);
      CHECK(D.determinant() == Approx(std::pow(eps, 4)).epsilon(1e-10));
      const double u2 = c.gamma * p.omega() * std::cos(o.phi2);
      const Eigen::Matrix2d J = half_map_jacobian(eps, c.gamma, p.omega(), 0.0, o.phi1, o.T1, o.V_top - u2);
      const Eigen::Matrix2d K = Eigen::Vector2d(-1.0, 1.0).asDiagonal() * J;
      CHECK((K * K - D).norm() <= 1e-12 * D.norm());
      const double expected_trace = std::string(c.name) == "fold" ? 1.0 + eps * eps : -(1.0 + eps * eps);
      CHECK(K.trace() == Approx(expected_trace).epsilon(1e-12));
      // Independently: central differences of core's return map.
      const core::BounceEngine engine(p.at(c.gamma));
      const double vs = c.gamma * p.omega();
      const FiniteDifferenceJacobian fd = finite_difference_jacobian(engine, o.V, o.phi1, 1e-6 * vs, 1e-6);
      REQUIRE(fd.ok);
      const Multipliers mf = multipliers(fd.D);
      constexpr double kFdTol = 1e-4;  // central differences, step 1e-6 (jacobian_test)
      CHECK(std::min(std::abs(mf.lambda[0] - 1.0), std::abs(mf.lambda[1] - 1.0)) <= kFdTol);
    }
  }
}

TEST_CASE("closed_form_window rejects bad input naming the key", "[closed_forms][errors]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto key_of = [](double eps, double H) -> std::string {
    try {
      closed_form_window(eps, H);
    } catch (const core::ParameterError& e) {
      return e.name();
    }
    return "(no throw)";
  };
  CHECK(key_of(1.0, 0.5) == "restitution");
  CHECK(key_of(1.5, 0.5) == "restitution");
  CHECK(key_of(-0.01, 0.5) == "restitution");
  CHECK(key_of(nan, 0.5) == "restitution");
  CHECK(key_of(0.5, 0.0) == "gap.H");
  CHECK(key_of(0.5, -1.0) == "gap.H");
  CHECK(key_of(0.5, nan) == "gap.H");
  CHECK(key_of(0.5, std::numeric_limits<double>::infinity()) == "gap.H");
  CHECK(key_of(0.0, 0.5) == "(no throw)");
}
