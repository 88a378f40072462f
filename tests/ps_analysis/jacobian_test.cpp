// The Jacobian D of the one-period map: against central finite differences of core's
// return map, det D = ε⁴, the half-map determinant -ε² a_from/a_to, multipliers() against
// Eigen's EigenSolver, eigenvalue condition numbers, and recovery_time against the decay
// of a perturbation in core's engine.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/core/contact.hpp"
#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// Finite-difference steps, relative to the scales Γω (velocity) and 1 (phase): small
// enough for a truncation error ~1e-5 of |D| on the most curved (unstable) orbits, large
// enough that rounding (~1e-16/step) stays far below it.
constexpr double kStep = 1e-6;
// |D - D_fd| <= kErrorFactor × (Richardson estimate of the FD error) + kRoundFloor, in
// scaled units (V/Γω, φ): the estimate |c(h) - c(2h)|/3 is the leading truncation term
// itself, 4x covers the next order; kRoundFloor is the rounding of a difference, ~10 ulps
// of the unwrapped phase φ' < 4π (plus the engine's 4e-16 T contact times) over the step.
constexpr double kErrorFactor = 4.0;
constexpr double kRoundFloor = 2e-8;
// det D = ε⁴: the rounding of a 2x2 product-determinant is a few ulps of |D|².
constexpr double kDetUlps = 16.0;
// Eigen's EigenSolver and the closed-form quadratic agree to ~1e-15 relative on
// well-conditioned matrices.
constexpr double kEigenTol = 1e-12;

// D scaled to dimensionless form, S⁻¹ D S with S = diag(Γω, 1).
Eigen::Matrix2d scaled(const Eigen::Matrix2d& D, double v_scale) {
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  S(0, 0) = v_scale;
  return S.inverse() * D * S;
}

void check_against_eigen(const Eigen::Matrix2d& D) {
  const Multipliers m = multipliers(D);
  Eigen::EigenSolver<Eigen::Matrix2d> es(D);
  const std::complex<double> a0 = m.lambda[0], a1 = m.lambda[1];
  const std::complex<double> b0 = es.eigenvalues()(0), b1 = es.eigenvalues()(1);
  const double scale = std::max(1.0, D.norm());
  INFO("D = " << D << "\nours " << a0 << " " << a1 << ", Eigen " << b0 << " " << b1);
  // The better of the two pairings.
  const double mismatch =
      std::min(std::max(std::abs(a0 - b0), std::abs(a1 - b1)), std::max(std::abs(a0 - b1), std::abs(a1 - b0)));
  CHECK(mismatch <= kEigenTol * scale);
  // The larger-modulus multiplier comes first.
  CHECK(std::abs(a0) >= std::abs(a1) * (1 - 1e-14));
  CHECK(m.trace == Approx(D.trace()).margin(1e-15 * scale));
  CHECK(m.det == Approx(D.determinant()).margin(1e-14 * scale * scale));
  CHECK(m.max_modulus == Approx(std::max(std::abs(b0), std::abs(b1))).epsilon(kEigenTol));
  CHECK(m.margin == Approx(1.0 + D.determinant() - std::abs(D.trace())).margin(1e-14 * scale * scale));
  CHECK(m.stable() == (m.max_modulus < 1.0));
  CHECK(m.condition[0] >= 1.0 - 1e-12);
  CHECK(m.condition[1] >= 1.0 - 1e-12);
}

// One flight of core's contact solver from an impact: (arrival velocity, arrival phase),
// the flight time and the relative arrival velocity ρ = v_a - u_to. The half map, by an
// independent route (core's root finder, not the orbit equations).
struct Flight {
  bool ok = false;
  double v_arrive = 0, phase_arrive = 0, tau = 0, rho = 0;
  core::Plate to = core::Plate::Top;
};

Flight fly(const OrbitParams& p, double gamma, core::Plate from, double v_in, double phase) {
  const core::BeadPlateParams bp = p.at(gamma);
  const core::PlateMotion plates = core::PlateMotion::of(bp);
  const double u = plates.velocity(phase);
  const double w = (1 + p.restitution) * u - p.restitution * v_in;
  const core::ContactSolver solver(bp);
  const core::Contact c = solver.first_contact({plates.contact_height(from, phase), w, phase});
  Flight f;
  if (!c.found()) return f;
  f.ok = true;
  f.to = c.plate;
  f.tau = c.time;
  f.v_arrive = w - p.gravity * c.time;
  f.phase_arrive = phase + p.omega() * c.time;
  f.rho = f.v_arrive - plates.velocity(f.phase_arrive);
  return f;
}

}  // namespace

TEST_CASE("D matches central differences of core's return map, element by element", "[jacobian]") {
  int orbits = 0;
  double worst_relative = 0.0, worst_ratio = 0.0, worst_stable = 0.0;
  for (const double g : {980.0, 0.0})
    for (const double f : {50.0, 200.0})
      for (const double eps : {0.1, 0.5, 0.8, 0.95})
        for (const double gamma : {0.03, 0.06, 0.1, 0.15, 0.2, 0.25, 0.3}) {
          OrbitParams p;
          p.restitution = eps;
          p.gravity = g;
          p.frequency = f;
          const OrbitSet set = all_orbits(p, gamma);
          const core::BounceEngine engine(p.at(gamma));
          const double vs = gamma * p.omega();
          for (const auto& o : set.orbits) {
            if (!o.admissible()) continue;
            ++orbits;
            const FiniteDifferenceJacobian fd =
                finite_difference_jacobian(engine, o.orbit.V, o.orbit.phi1, kStep * vs, kStep);
            INFO("g " << g << " f " << f << " eps " << eps << " Gamma " << gamma << ": " << o.orbit.report()
                      << "\nD =\n" << o.D << "\nD_fd =\n" << fd.D << "\nerror estimate =\n" << fd.error);
            REQUIRE(fd.ok);
            const Eigen::Matrix2d a = scaled(o.D, vs), b = scaled(fd.D, vs), e = scaled(fd.error, vs);
            const double norm = a.norm();
            for (int i = 0; i < 2; ++i)
              for (int j = 0; j < 2; ++j) {
                const double diff = std::abs(a(i, j) - b(i, j));
                const double allowed = kErrorFactor * e(i, j) + kRoundFloor;
                CHECK(diff <= allowed);
                worst_ratio = std::max(worst_ratio, diff / allowed);
                worst_relative = std::max(worst_relative, diff / norm);
                if (o.stable()) worst_stable = std::max(worst_stable, diff / norm);
              }
          }
        }
  INFO("orbits " << orbits << "; max |D - D_fd| / |D| = " << worst_relative << " (stable orbits: " << worst_stable
                 << "); max ratio to the allowed error " << worst_ratio);
  CHECK(orbits >= 150);
  WARN("jacobian FD: " << orbits << " orbits, max |D - D_fd|/|D| = " << worst_relative << ", stable orbits "
                       << worst_stable << ", max diff/allowed " << worst_ratio);
}

TEST_CASE("det D = eps^4 on every admissible orbit found", "[jacobian]") {
  int orbits = 0;
  for (const double g : {980.0, 0.0})
    for (const double f : {50.0, 200.0})
      for (const double eps : {0.0, 0.1, 0.5, 0.8, 0.95})
        for (const double gamma : {0.03, 0.06, 0.1, 0.15, 0.2, 0.25, 0.3}) {
          OrbitParams p;
          p.restitution = eps;
          p.gravity = g;
          p.frequency = f;
          const OrbitSet set = all_orbits(p, gamma);
          for (const auto& o : set.orbits) {
            if (!o.admissible()) continue;
            ++orbits;
            const Eigen::Matrix2d a = scaled(o.D, gamma * p.omega());
            INFO("g " << g << " f " << f << " eps " << eps << " Gamma " << gamma << " |D| " << a.norm());
            CHECK(std::abs(o.D.determinant() - std::pow(eps, 4)) <= kDetUlps * test::kRound * std::max(1.0, a.squaredNorm()));
            CHECK(o.multipliers.det == Approx(o.D.determinant()).margin(1e-15));
            // Complex multipliers then have modulus exactly ε².
            if (o.multipliers.lambda[0].imag() != 0.0)
              CHECK(o.multipliers.max_modulus == Approx(eps * eps).epsilon(1e-10));
          }
        }
  CHECK(orbits >= 150);
}

TEST_CASE("half-map Jacobian at a non-orbit impact: finite differences and det = -eps^2 a_from/a_to",
          "[jacobian]") {
  OrbitParams p;
  p.restitution = 0.6;
  p.frequency = 60.0;
  const double gamma = 0.12;
  const double vs = gamma * p.omega();
  struct Start {
    core::Plate from;
    double v, phase;
  };
  // Arbitrary impacts (not on any orbit): the bead approaches its plate in each.
  const std::vector<Start> starts = {
      {core::Plate::Bottom, -40.0, 0.3}, {core::Plate::Bottom, -70.0, 0.9}, {core::Plate::Bottom, -55.0, -1.1},
      {core::Plate::Top, 45.0, 2.8},     {core::Plate::Top, 60.0, 4.0}};
  for (const auto& s : starts) {
    const core::PlateMotion plates = core::PlateMotion::of(p.at(gamma));
    const double u_from = plates.velocity(s.phase);
    const double a_from = s.from == core::Plate::Bottom ? u_from - s.v : s.v - u_from;
    REQUIRE(a_from > 0.0);
    const Flight fl = fly(p, gamma, s.from, s.v, s.phase);
    REQUIRE(fl.ok);
    INFO("from " << core::to_string(s.from) << " v " << s.v << " phase " << s.phase);
    REQUIRE(fl.to != s.from);  // crosses to the other plate
    const double a_to = fl.to == core::Plate::Top ? fl.rho : -fl.rho;
    REQUIRE(a_to > 0.0);
    const Eigen::Matrix2d J =
        half_map_jacobian(p.restitution, gamma, p.omega(), p.gravity, s.phase, fl.tau, fl.rho);
    INFO("from " << core::to_string(s.from) << " v " << s.v << " phase " << s.phase << ": J =\n" << J);
    CHECK(J.determinant() == Approx(-p.restitution * p.restitution * a_from / a_to).epsilon(1e-12));

    // Central differences of the half map through core's contact solver.
    const double hv = kStep * vs, hp = kStep;
    auto map = [&](double v, double ph) {
      const Flight x = fly(p, gamma, s.from, v, ph);
      REQUIRE(x.ok);
      REQUIRE(x.to == fl.to);
      return Eigen::Vector2d(x.v_arrive, x.phase_arrive);
    };
    Eigen::Matrix2d Jfd;
    Jfd.col(0) = (map(s.v + hv, s.phase) - map(s.v - hv, s.phase)) / (2 * hv);
    Jfd.col(1) = (map(s.v, s.phase + hp) - map(s.v, s.phase - hp)) / (2 * hp);
    const Eigen::Matrix2d a = scaled(J, vs), b = scaled(Jfd, vs);
    // Smooth, well-conditioned flights: O(h²) truncation ~1e-12, rounding ~1e-10.
    constexpr double kHalfMapTol = 1e-7;
    CHECK((a - b).norm() <= kHalfMapTol * a.norm());
  }
}

TEST_CASE("multipliers() agrees with Eigen's EigenSolver", "[jacobian]") {
  std::vector<Eigen::Matrix2d> cases;
  Eigen::Matrix2d D;
  D << 0.3, 0.2, -0.1, 0.4;  // complex pair
  cases.push_back(D);
  D << 2.0, 1.0, 1.0, 3.0;  // real, symmetric
  cases.push_back(D);
  D << -1.5, 4.0, 0.01, 0.2;  // real, negative trace
  cases.push_back(D);
  D << 0.0, 1.0, -1.0, 0.0;  // ±i
  cases.push_back(D);
  D << 1.0, 5.0, 0.0, -2.0;  // triangular, det < 0
  cases.push_back(D);
  D << 1e3, -2e5, 5.0, -1e3;  // badly scaled, like D in (V, φ) units
  cases.push_back(D);
  for (const auto& m : cases) check_against_eigen(m);
  // And the D of real orbits.
  for (const double gamma : {0.06, 0.1, 0.2, 0.25}) {
    const OrbitSet s = all_orbits(OrbitParams{}, gamma);
    for (const auto& o : s.orbits) check_against_eigen(scaled(o.D, gamma * OrbitParams{}.omega()));
  }
  // A known spectrum: D = X diag(0.9, -0.3) X⁻¹.
  Eigen::Matrix2d X;
  X << 1.0, 2.0, 0.5, -1.0;
  const Eigen::Matrix2d Dk = X * Eigen::Vector2d(0.9, -0.3).asDiagonal() * X.inverse();
  const Multipliers mk = multipliers(Dk);
  CHECK(mk.max_modulus == Approx(0.9).epsilon(1e-14));
  CHECK(mk.stable());
  CHECK(mk.margin == Approx(1.0 - 0.27 - 0.6).epsilon(1e-13));
  CHECK(mk.report().find("(stable)") != std::string::npos);
  CHECK_FALSE(multipliers(2.0 * Dk).stable());  // 1.8 and -0.6
}

TEST_CASE("condition numbers: 1 for normal matrices, the textbook value otherwise, large near a double multiplier",
          "[jacobian]") {
  Eigen::Matrix2d Sym;
  Sym << 2.0, 0.5, 0.5, -1.0;
  const Multipliers ms = multipliers(Sym);
  CHECK(ms.condition[0] == Approx(1.0).epsilon(1e-12));
  CHECK(ms.condition[1] == Approx(1.0).epsilon(1e-12));

  // D = X diag(λ) X⁻¹: right eigenvectors are X's columns, left ones the rows of X⁻¹,
  // so cond_i = |x_i| |y_i| / |y_i·x_i| = |x_i| |y_i| (y_i·x_i = 1).
  Eigen::Matrix2d X;
  X << 1.0, 1.0, 0.0, 0.2;
  const Eigen::Matrix2d Xi = X.inverse();
  const Eigen::Matrix2d D = X * Eigen::Vector2d(0.5, -0.25).asDiagonal() * Xi;
  const Multipliers m = multipliers(D);
  for (int i = 0; i < 2; ++i) {
    const double lam = i == 0 ? 0.5 : -0.25;
    const int slot = std::abs(m.lambda[0].real() - lam) < 1e-12 ? 0 : 1;
    const double expect = X.col(i).norm() * Xi.row(i).norm();
    INFO("lambda " << lam);
    CHECK(m.condition[slot] == Approx(expect).epsilon(1e-10));
    CHECK(expect > 1.5);  // the construction is genuinely non-normal
  }

  // Near a double multiplier: [[λ, 1], [δ, λ]] has λ ± √δ and condition ~ 1/(2√δ).
  double previous = 0.0;
  for (const double delta : {1e-2, 1e-4, 1e-6, 1e-8}) {
    Eigen::Matrix2d N;
    N << 0.7, 1.0, delta, 0.7;
    const Multipliers mn = multipliers(N);
    INFO("delta " << delta << ": conditions " << mn.condition[0] << " " << mn.condition[1]);
    const double expect = (1.0 + delta) / (2.0 * std::sqrt(delta));
    CHECK(mn.condition[0] == Approx(expect).epsilon(1e-6));
    CHECK(mn.condition[1] == Approx(expect).epsilon(1e-6));
    CHECK(mn.condition[0] > previous);
    previous = mn.condition[0];
  }
  CHECK(previous > 1e3);
}

TEST_CASE("unit_distance and ill_conditioned: a multiplier chosen near +1 or -1 is flagged, one far from both is not",
          "[jacobian]") {
  // D = X diag(λ1, λ2) X⁻¹ with chosen multipliers: unit_distance is known from them. The
  // tolerance is a few roundings of D's elements (|X| |X⁻¹| ~ 10) relative to the distance.
  Eigen::Matrix2d X;
  X << 1.0, 0.3, 0.2, 1.0;
  const Eigen::Matrix2d Xi = X.inverse();
  constexpr double kRoundingOfD = 1e-14;
  for (const double distance : {1e-3, 1e-5, 1e-7, 1e-9}) {
    for (const double sign : {1.0, -1.0}) {
      const double lambda = sign * (1.0 - distance);
      const Eigen::Matrix2d D = X * Eigen::Vector2d(lambda, 0.2).asDiagonal() * Xi;
      const Multipliers m = multipliers(D);
      INFO("lambda " << lambda << ": unit_distance " << m.unit_distance);
      CHECK(std::abs(m.unit_distance - distance) <= kRoundingOfD);
      CHECK(m.ill_conditioned() == (distance < Multipliers::kIllConditionedDistance));
      CHECK((m.report().find("ill-conditioned") != std::string::npos) == m.ill_conditioned());
    }
  }
  // Complex multipliers on a circle of radius 0.9 stay 0.1 or more from ±1.
  Eigen::Matrix2d R;
  R << 0.0, -0.81, 1.0, 0.0;  // λ = ±0.9i
  const Multipliers rotation = multipliers(R);
  CHECK(rotation.unit_distance == Approx(std::hypot(1.0, 0.9)).epsilon(1e-12));
  CHECK_FALSE(rotation.ill_conditioned());
}

TEST_CASE("recovery_time: definition, and the decay of a perturbation in core's engine", "[jacobian]") {
  Multipliers m;
  m.max_modulus = std::exp(-1.0);
  CHECK(recovery_time(m, 0.02) == Approx(0.02).epsilon(1e-15));
  m.max_modulus = 0.5;
  CHECK(recovery_time(m, 0.02) == Approx(0.02 / std::log(2.0)).epsilon(1e-15));
  m.max_modulus = 0.0;
  CHECK(recovery_time(m, 0.02) == 0.0);
  m.max_modulus = 1.0;
  CHECK(std::isinf(recovery_time(m, 0.02)));
  m.max_modulus = 3.0;
  CHECK(std::isinf(recovery_time(m, 0.02)));

  // Species A at Γ = 0.24: the primary orbit has real multipliers, the larger ≈ 0.87.
  // Perturb it and let core's engine map it period by period: the deviation shrinks by
  // max|λ| per period once the slow direction dominates, i.e. by e per recovery time.
  const OrbitParams p;
  const double gamma = 0.24;
  const OrbitSet set = all_orbits(p, gamma);
  const OrbitInfo* slow = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable() && o.multipliers.lambda[0].imag() == 0.0 &&
        (!slow || o.multipliers.max_modulus > slow->multipliers.max_modulus))
      slow = &o;
  REQUIRE(slow);
  REQUIRE(slow->multipliers.max_modulus > 0.5);
  const core::BounceEngine engine(p.at(gamma));
  const double vs = gamma * p.omega();
  double V = slow->orbit.V + 1e-4 * vs, phi = slow->orbit.phi1 + 1e-4;
  auto distance = [&](double v, double ph) {
    return std::hypot((v - slow->orbit.V) / vs, std::remainder(ph - slow->orbit.phi1, test::kTwoPi));
  };
  constexpr int kSettle = 30, kMeasure = 40;
  for (int n = 0; n < kSettle; ++n) {
    const auto r = engine.return_map(V, phi);
    REQUIRE(r.ok());
    V = r.velocity;
    phi = r.phase;
  }
  const double d0 = distance(V, phi);
  for (int n = 0; n < kMeasure; ++n) {
    const auto r = engine.return_map(V, phi);
    REQUIRE(r.ok());
    V = r.velocity;
    phi = r.phase;
  }
  const double d1 = distance(V, phi);
  const double measured_rate = std::pow(d1 / d0, 1.0 / kMeasure);
  const double measured_recovery = -p.period() * kMeasure / std::log(d1 / d0);
  INFO("max|lambda| " << slow->multipliers.max_modulus << ", measured " << measured_rate);
  // The faster direction decays by (|λ2|/|λ1|)^30 ≈ 1e-20 before measuring: its residue
  // and the nonlinear terms (deviation ~1e-5) leave ~1e-5 in the rate.
  constexpr double kRateTol = 1e-4;
  CHECK(measured_rate == Approx(slow->multipliers.max_modulus).margin(kRateTol));
  CHECK(measured_recovery == Approx(slow->recovery_time).epsilon(1e-3));
}

TEST_CASE("BoundaryKind names", "[jacobian]") {
  for (const auto k : {BoundaryKind::None, BoundaryKind::Fold, BoundaryKind::Pitchfork, BoundaryKind::PeriodDoubling,
                       BoundaryKind::Grazing, BoundaryKind::GrazingImpact, BoundaryKind::OtherBranchFold,
                       BoundaryKind::RangeEnd})
    CHECK(std::string(to_string(k)) != "?");
  CHECK(std::string(to_string(BoundaryKind::PeriodDoubling)).find("-1") != std::string::npos);
}
