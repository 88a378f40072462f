// The precise reference (precise_reference.hpp) against answers it did not produce: at
// g = 0 the closed forms of ps_analysis/README.md §4 (fold Γ_min, pitchfork Γ_max, the
// symmetric orbit's φ1, V and tr D), evaluated here in 50 digits; det D = ε⁴ in 50 digits
// on every orbit of many parameter points; the same end from different seeds; and the
// kinds that are not boundary conditions refused.
#include <catch2/catch.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <string>

#include "syncseg/core/params.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<50>, boost::multiprecision::et_off>;

// The reference works in 50 digits and stops Newton at a step of 1e-44; the closed forms
// here are evaluated in the same 50 digits. 1e-30 leaves 14 digits for the rounding of
// sin/cos at the closed forms' phases and of the 40 printed digits.
constexpr double kClosedFormAgreement = 1e-30;
// det D from the dual numbers is exact up to rounding, ~1e-50 of |D|²: 1e-40 leaves margin.
constexpr double kDetAgreement = 1e-40;
// Two seeds in the same basin give the same root to the reference's working precision.
constexpr double kSeedIndependence = 1e-40;

Real pi() { return boost::math::constants::pi<Real>(); }

OrbitParams zero_gravity(double eps, double H) {
  OrbitParams p;
  p.restitution = eps;
  p.room = H;
  p.frequency = 50.0;
  p.gravity = 0.0;
  return p;
}

// σ = π(1+ε)/(2(1−ε)), from the double ε taken as exact.
Real sigma_of(double eps) { return pi() * (1 + Real(eps)) / (2 * (1 - Real(eps))); }

// The g = 0 symmetric orbit through (Γ, φ1) as a double seed: T1 = T/2,
// V = −(2σ/π)Γω cos φ1 (README §4).
Orbit symmetric_seed(const OrbitParams& p, double gamma, double phi1) {
  Orbit o;
  o.gamma = gamma;
  o.phi1 = phi1;
  o.T1 = 0.5 * p.period();
  o.T2 = o.T1;
  const double sigma = static_cast<double>(sigma_of(p.restitution));
  o.V = -(2 * sigma / std::numbers::pi) * gamma * p.omega() * std::cos(phi1);
  return o;
}

double relative_difference(const std::string& digits, const Real& exact) {
  return static_cast<double>(abs(Real(digits) - exact) / abs(exact));
}

}  // namespace

TEST_CASE("g = 0: the reference's fold and pitchfork are the closed forms to 1e-30", "[precise]") {
  for (const double eps : {0.2, 0.5, 0.8})
    for (const double H : {0.3, 0.5, 1.0}) {
      const OrbitParams p = zero_gravity(eps, H);
      const Real sigma = sigma_of(eps), pi2 = pi() * pi();
      const Real gamma_min = Real(H) / (2 * sqrt(1 + sigma * sigma));
      const Real gamma_max = Real(H) * sqrt(16 * sigma * sigma + pi2 * pi2) / (2 * sigma * (pi2 - 4));
      INFO("eps " << eps << " H " << H);
      // Seeds: the closed forms' phases (tan φ1 = 1/σ, −4σ/π²), rounded to double.
      const double s = static_cast<double>(sigma), p2 = static_cast<double>(pi2);
      const PreciseWindowEnd fold = precise_window_end(
          p, BoundaryKind::Fold, symmetric_seed(p, static_cast<double>(gamma_min), std::atan(1 / s)));
      const PreciseWindowEnd pitchfork = precise_window_end(
          p, BoundaryKind::Pitchfork, symmetric_seed(p, static_cast<double>(gamma_max), std::atan(-4 * s / p2)));
      for (const PreciseWindowEnd* e : {&fold, &pitchfork}) {
        INFO(to_string(e->kind) << ": " << e->gamma_digits);
        CHECK(e->converged);
        CHECK(e->gamma_error <= kClosedFormAgreement * e->gamma);
        CHECK(e->orbit.residual <= kClosedFormAgreement);
        CHECK(e->condition <= kClosedFormAgreement);
      }
      CHECK(relative_difference(fold.gamma_digits, gamma_min) <= kClosedFormAgreement);
      CHECK(relative_difference(pitchfork.gamma_digits, gamma_max) <= kClosedFormAgreement);
      // The fold's orbit is the symmetric one: T1 = T/2, tan φ1 = 1/σ.
      CHECK(relative_difference(fold.orbit.T1_digits, 1 / Real(2 * Real(p.frequency))) <= kClosedFormAgreement);
      CHECK(relative_difference(fold.orbit.phi1_digits, atan(1 / sigma)) <= kClosedFormAgreement);
      CHECK(relative_difference(pitchfork.orbit.phi1_digits, atan(-4 * sigma / pi2)) <= kClosedFormAgreement);
      // Both have λ = +1 (the pitchfork's μ(K) = −1 squared); the other multiplier is ε⁴.
      CHECK(fold.orbit.multipliers.trace == Approx(1 + std::pow(eps, 4)).epsilon(1e-15));
      CHECK(pitchfork.orbit.multipliers.trace == Approx(1 + std::pow(eps, 4)).epsilon(1e-15));
    }
}

TEST_CASE("g = 0: the reference's symmetric orbit, its V and tr D, are the closed forms to 1e-30", "[precise]") {
  // Inside the window the stable symmetric orbit has σC1 + S1 = H/(2Γ) on the branch
  // φ1 = asin(H/(2Γ√(1+σ²))) − atan σ, V = −(2σ/π)ΓωC1, and D = K² with
  // tr K = 2ε + σ(1−ε)² tan φ1, det K = ε², so tr D = (tr K)² − 2ε² (README §4).
  for (const double eps : {0.3, 0.5, 0.8}) {
    const OrbitParams p = zero_gravity(eps, 0.5);
    const Real sigma = sigma_of(eps), E(eps), H(p.room);
    const Real omega = 2 * pi() * Real(p.frequency);
    const Real gamma_min = H / (2 * sqrt(1 + sigma * sigma));
    for (const double factor : {1.01, 1.5, 2.5}) {
      const double gamma = static_cast<double>(gamma_min) * factor;
      const Real G(gamma);
      const Real phi1 = asin(H / (2 * G * sqrt(1 + sigma * sigma))) - atan(sigma);
      const Real V = -(2 * sigma / pi()) * G * omega * cos(phi1);
      const Real trace_K = 2 * E + sigma * (1 - E) * (1 - E) * tan(phi1);
      const Real trace_D = trace_K * trace_K - 2 * E * E;
      const PreciseOrbit o = precise_orbit(p, gamma, symmetric_seed(p, gamma, static_cast<double>(phi1)));
      INFO("eps " << eps << " Gamma " << gamma << " phi1 " << o.phi1_digits);
      CHECK(o.converged);
      CHECK(o.residual <= kClosedFormAgreement);
      CHECK(relative_difference(o.phi1_digits, phi1) <= kClosedFormAgreement);
      CHECK(relative_difference(o.V_digits, V) <= kClosedFormAgreement);
      CHECK(relative_difference(o.trace_digits, trace_D) <= kClosedFormAgreement);
      CHECK(relative_difference(o.T1_digits, 1 / Real(2 * Real(p.frequency))) <= kClosedFormAgreement);
    }
  }
}

TEST_CASE("det D = eps^4 in 50 digits on every orbit of many parameter points", "[precise]") {
  // D is the derivative of the return map carried by dual numbers, not the double solver's
  // formula whose derivation gives det D = ε⁴: that identity is a check of both.
  std::mt19937_64 rng(20261218);
  int orbits = 0;
  for (int draw = 0; draw < 40; ++draw) {
    OrbitParams p;
    p.restitution = core::uniform(rng, 0.05, 0.95);
    p.room = core::uniform(rng, 0.1, 2.0);
    p.frequency = core::uniform(rng, 20.0, 150.0);
    const double gamma = core::uniform(rng, 0.01, 1.0);
    for (const OrbitInfo& seed : all_orbits(p, gamma).orbits) {
      const PreciseOrbit o = precise_orbit(p, gamma, seed.orbit);
      INFO("eps " << p.restitution << " H " << p.room << " f " << p.frequency << " Gamma " << gamma << " D "
                  << o.D);
      REQUIRE(o.converged);
      CHECK(o.residual <= kDetAgreement);
      CHECK(std::abs(o.det_minus_eps4) <= kDetAgreement * std::max(1.0, o.D.squaredNorm()));
      ++orbits;
    }
  }
  CHECK(orbits >= 60);
}

TEST_CASE("a window end does not depend on the seed it starts from", "[precise]") {
  // The double solver's answer is one seed; a seed moved by 1e-4 relative in every unknown
  // (far outside the double solver's error) converges to the same root. Both orbits just
  // above the fold at Γ_min reach the same fold; the period doubling of species A and the
  // grazing that ends the window at ε = 0.3 are reached from their moved ends.
  auto check_same = [](const OrbitParams& p, BoundaryKind kind, const Orbit& seed) {
    const PreciseWindowEnd a = precise_window_end(p, kind, seed);
    Orbit moved = seed;
    moved.gamma *= 1 + 1e-4;
    moved.phi1 += 1e-4;
    moved.V *= 1 - 1e-4;
    moved.T1 *= 1 + 1e-4;
    const PreciseWindowEnd b = precise_window_end(p, kind, moved);
    INFO(to_string(kind) << ": " << a.gamma_digits << " vs " << b.gamma_digits);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    CHECK(relative_difference(a.gamma_digits, Real(b.gamma_digits)) <= kSeedIndependence);
    CHECK(relative_difference(a.orbit.phi1_digits, Real(b.orbit.phi1_digits)) <= kSeedIndependence);
  };
  const OrbitParams paper;  // species A
  const OrbitSet set = all_orbits(paper, 0.0524714);
  REQUIRE(set.orbits.size() == 2);
  check_same(paper, BoundaryKind::Fold, set.orbits[0].orbit);
  check_same(paper, BoundaryKind::Fold, set.orbits[1].orbit);
  const WindowReport a = find_windows(paper);
  REQUIRE(a.stable);
  REQUIRE(a.stable->high.kind == BoundaryKind::PeriodDoubling);
  check_same(paper, BoundaryKind::PeriodDoubling, a.stable->high.orbit);
  OrbitParams low_eps;
  low_eps.restitution = 0.3;
  const WindowReport g = find_windows(low_eps);
  REQUIRE(g.stable);
  REQUIRE(g.stable->high.kind == BoundaryKind::Grazing);
  check_same(low_eps, BoundaryKind::Grazing, g.stable->high.orbit);
}

TEST_CASE("a range end is not a boundary condition and is refused with the kind", "[precise]") {
  OrbitParams p;
  Orbit seed;
  seed.gamma = 0.1;
  seed.T1 = 0.5 * p.period();
  for (const BoundaryKind k : {BoundaryKind::RangeEnd, BoundaryKind::None}) {
    try {
      (void)precise_window_end(p, k, seed);
      FAIL("accepted " << to_string(k));
    } catch (const core::ParameterError& e) {
      CHECK(e.name() == "kind");
      CHECK_THAT(e.allowed(), Catch::Matchers::Contains("a range end is not one"));
    }
  }
  OrbitParams bad = p;
  bad.room = -1.0;
  CHECK_THROWS_AS(precise_orbit(bad, 0.1, seed), core::ParameterError);
  CHECK_THROWS_AS(precise_orbit(p, 0.0, seed), core::ParameterError);
}
