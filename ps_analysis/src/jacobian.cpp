#include "syncseg/ps_analysis/jacobian.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "syncseg/core/constants.hpp"

namespace syncseg::ps {

Eigen::Matrix2d half_map_jacobian(double eps, double gamma, double omega, double gravity, double phase,
                                  double tau, double rho) {
  const double h_phi = gamma * std::cos(phase) - (1.0 + eps) * gamma * omega * std::sin(phase) * tau -
                       gamma * std::cos(phase + omega * tau);
  Eigen::Matrix2d J;
  J(0, 0) = -eps - gravity * eps * tau / rho;
  J(0, 1) = -(1.0 + eps) * gamma * omega * std::sin(phase) + gravity * h_phi / rho;
  J(1, 0) = omega * eps * tau / rho;
  J(1, 1) = 1.0 - omega * h_phi / rho;
  return J;
}

Eigen::Matrix2d orbit_jacobian(const OrbitParams& params, const Orbit& o) {
  const double eps = params.restitution;
  const double omega = params.omega();
  const double g = params.gravity;
  const double u1 = o.gamma * omega * std::cos(o.phi1);
  const double u2 = o.gamma * omega * std::cos(o.phi2);
  const Eigen::Matrix2d up = half_map_jacobian(eps, o.gamma, omega, g, o.phi1, o.T1, o.V_top - u2);
  const Eigen::Matrix2d down = half_map_jacobian(eps, o.gamma, omega, g, o.phi2, o.T2, o.V - u1);
  return down * up;
}

FiniteDifferenceJacobian finite_difference_jacobian(const core::BounceEngine& engine, double V, double phi,
                                                    double step_V, double step_phi) {
  FiniteDifferenceJacobian out;
  out.ok = true;
  auto map = [&](double v, double p) {
    const auto r = engine.return_map(v, p);
    if (!r.ok()) out.ok = false;
    return Eigen::Vector2d(r.velocity, r.phase);
  };
  auto column = [&](int j, double h) {
    const Eigen::Vector2d dx = j == 0 ? Eigen::Vector2d(h, 0.0) : Eigen::Vector2d(0.0, h);
    return Eigen::Vector2d((map(V + dx(0), phi + dx(1)) - map(V - dx(0), phi - dx(1))) / (2.0 * h));
  };
  for (int j = 0; j < 2; ++j) {
    const double h = j == 0 ? step_V : step_phi;
    const Eigen::Vector2d c1 = column(j, h);
    const Eigen::Vector2d c2 = column(j, 2.0 * h);
    // Central differences err by O(h²): c1 - c2 ≈ -3 × error(c1).
    out.D.col(j) = c1;
    out.error.col(j) = (c1 - c2).cwiseAbs() / 3.0;
  }
  return out;
}

const char* to_string(BoundaryKind k) noexcept {
  switch (k) {
    case BoundaryKind::None: return "none";
    case BoundaryKind::Fold: return "fold (lambda -> +1, two orbits merge)";
    case BoundaryKind::Pitchfork: return "symmetry-breaking pitchfork (lambda -> +1, no fold)";
    case BoundaryKind::PeriodDoubling: return "period doubling (lambda -> -1)";
    case BoundaryKind::Grazing: return "grazing (the flight touches a plate between impacts)";
    case BoundaryKind::GrazingImpact: return "grazing impact (approach speed -> 0)";
    case BoundaryKind::OtherBranchFold: return "a second stable orbit born in a fold on another branch";
    case BoundaryKind::RangeEnd: return "end of the searched Gamma range";
  }
  return "?";
}

Multipliers multipliers(const Eigen::Matrix2d& D) {
  Multipliers m;
  m.trace = D.trace();
  m.det = D.determinant();
  const std::complex<double> half_trace(0.5 * m.trace, 0.0);
  const std::complex<double> root = std::sqrt(half_trace * half_trace - m.det);
  // The larger-modulus root first; the other from the product, avoiding cancellation.
  std::complex<double> big = m.trace >= 0.0 ? half_trace + root : half_trace - root;
  std::complex<double> small = std::abs(big) > 0.0 ? m.det / big : half_trace - root;
  m.lambda[0] = big;
  m.lambda[1] = small;
  m.max_modulus = std::max(std::abs(big), std::abs(small));
  m.margin = 1.0 + m.det - std::abs(m.trace);
  for (const auto& l : m.lambda)
    m.unit_distance = std::min({m.unit_distance, std::abs(l - 1.0), std::abs(l + 1.0)});

  // Condition numbers from right and left eigenvectors.
  Eigen::EigenSolver<Eigen::Matrix2d> right(D), left(D.transpose());
  for (int i = 0; i < 2; ++i) {
    const auto li = right.eigenvalues()(i);
    int k = 0;
    if (std::abs(left.eigenvalues()(1) - li) < std::abs(left.eigenvalues()(0) - li)) k = 1;
    const Eigen::Vector2cd x = right.eigenvectors().col(i).normalized();
    const Eigen::Vector2cd y = left.eigenvectors().col(k).normalized();
    const double overlap = std::abs(y.conjugate().dot(x));
    const double cond = overlap > 0.0 ? 1.0 / overlap : core::kInf;
    // Assign to the multiplier it belongs to.
    const int slot = std::abs(li - m.lambda[0]) <= std::abs(li - m.lambda[1]) ? 0 : 1;
    m.condition[slot] = cond;
  }
  return m;
}

std::string Multipliers::report() const {
  std::ostringstream out;
  out.precision(10);
  out << "lambda = " << lambda[0].real() << (lambda[0].imag() >= 0 ? "+" : "") << lambda[0].imag() << "i, "
      << lambda[1].real() << (lambda[1].imag() >= 0 ? "+" : "") << lambda[1].imag() << "i; |lambda|max = "
      << max_modulus << (stable() ? " (stable)" : " (unstable)");
  if (ill_conditioned())
    out << "; ill-conditioned: a multiplier within " << unit_distance << " of +-1 (condition " << 1.0 / unit_distance
        << ")";
  return out.str();
}

double recovery_time(const Multipliers& m, double period) {
  if (!(m.max_modulus < 1.0)) return core::kInf;
  if (m.max_modulus == 0.0) return 0.0;
  return period / std::log(1.0 / m.max_modulus);
}

}  // namespace syncseg::ps
