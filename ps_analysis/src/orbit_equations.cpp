#include "syncseg/ps_analysis/orbit_equations.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace syncseg::ps {

double OrbitParams::omega() const noexcept { return 2.0 * std::numbers::pi * frequency; }

core::BeadPlateParams OrbitParams::at(double gamma) const {
  core::BeadPlateParams p;
  p.drive.amplitude = gamma;
  p.drive.frequency = frequency;
  p.room = room;
  p.gravity = gravity;
  p.restitution = restitution;
  return p;
}

void OrbitParams::validate() const {
  core::require_in_half_open("restitution", restitution, 0.0, 1.0);
  core::require_positive("gap.H", room);
  core::require_positive("drive.frequency", frequency);
  core::require_non_negative("gravity", gravity);
}

std::string Orbit::report() const {
  std::ostringstream out;
  out.precision(12);
  out << "Gamma=" << gamma << " phi1=" << phi1 << " phi2=" << phi2 << " T1=" << T1 << " T2=" << T2
      << " V=" << V << " V_top=" << V_top;
  return out.str();
}

Orbit complete_orbit(const OrbitParams& params, double gamma, double phi1, double T1) {
  const double eps = params.restitution;
  const double omega = params.omega();
  const double g = params.gravity;
  Orbit o;
  o.gamma = gamma;
  o.phi1 = phi1;
  o.T1 = T1;
  o.T2 = params.period() - T1;
  o.phi2 = phi1 + omega * T1;
  const double u1 = gamma * omega * std::cos(phi1);
  const double u2 = gamma * omega * std::cos(o.phi2);
  o.V = ((1.0 + eps) * (u2 - eps * u1) + eps * g * T1 - g * o.T2) / (1.0 - eps * eps);
  o.w1 = (1.0 + eps) * u1 - eps * o.V;
  o.V_top = o.w1 - g * T1;
  o.w2 = (1.0 + eps) * u2 - eps * o.V_top;
  return o;
}

Eigen::Vector3d orbit_residuals(const OrbitParams& params, double gamma, double V, double phi1, double T1) {
  const double eps = params.restitution;
  const double omega = params.omega();
  const double g = params.gravity;
  const double H = params.room;
  const double T2 = params.period() - T1;
  const double phi2 = phi1 + omega * T1;
  const double C1 = std::cos(phi1), S1 = std::sin(phi1);
  const double C2 = std::cos(phi2), S2 = std::sin(phi2);
  const double w1 = (1.0 + eps) * gamma * omega * C1 - eps * V;
  const double V_top = w1 - g * T1;
  const double w2 = (1.0 + eps) * gamma * omega * C2 - eps * V_top;
  const double lift = H + gamma * (S2 - S1);
  Eigen::Vector3d r;
  r(0) = (1.0 - eps * eps) * V - ((1.0 + eps) * gamma * omega * (C2 - eps * C1) + eps * g * T1 - g * T2);
  r(1) = w1 * T1 - 0.5 * g * T1 * T1 - lift;
  r(2) = w2 * T2 - 0.5 * g * T2 * T2 + lift;
  return r;
}

double scaled_residual(const OrbitParams& params, double gamma, const Eigen::Vector3d& r) {
  const double v_scale = std::max(gamma * params.omega(), std::sqrt(params.gravity * params.room));
  const double z_scale = params.room + gamma;
  const double a = v_scale > 0.0 ? std::abs(r(0)) / v_scale : std::abs(r(0));
  return std::max({a, std::abs(r(1)) / z_scale, std::abs(r(2)) / z_scale});
}

OrbitFamily::OrbitFamily(const OrbitParams& params) : params_(params) { params_.validate(); }

void OrbitFamily::system(double T1, Eigen::Matrix2d& M, Eigen::Vector2d& c) const {
  const double eps = params_.restitution;
  const double omega = params_.omega();
  const double g = params_.gravity;
  const double H = params_.room;
  const double T2 = params_.period() - T1;
  const double theta = omega * T1;
  const double ct = std::cos(theta), st = std::sin(theta);
  // cos θ - 1 without cancellation for small θ.
  const double ctm1 = -2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta);
  // V = Vc y_c + Vs y_s + V0, from equation (i).
  const double Vc = omega * (ct - eps) / (1.0 - eps);
  const double Vs = -omega * st / (1.0 - eps);
  const double V0 = g * (eps * T1 - T2) / (1.0 - eps * eps);
  // w1 = (1+ε) ω y_c - ε V;  w2 = V + g T2.
  const double w1c = (1.0 + eps) * omega - eps * Vc;
  const double w1s = -eps * Vs;
  const double w10 = -eps * V0;
  // Γ(S2 - S1) = y_c sin θ + y_s (cos θ - 1).
  M(0, 0) = T1 * w1c - st;
  M(0, 1) = T1 * w1s - ctm1;
  c(0) = -(T1 * w10 - 0.5 * g * T1 * T1 - H);
  M(1, 0) = T2 * Vc + st;
  M(1, 1) = T2 * Vs + ctm1;
  c(1) = -(T2 * V0 + 0.5 * g * T2 * T2 + H);
}

OrbitFamily::Point OrbitFamily::at(double T1) const {
  Eigen::Matrix2d M;
  Eigen::Vector2d c;
  system(T1, M, c);
  Point p;
  const double scale = M.row(0).norm() * M.row(1).norm();
  p.det = scale > 0.0 ? M.determinant() / scale : 0.0;
  // A relative determinant at rounding level means a pole of Γ(T1) (or, at g = 0 and
  // T1 = T/2, the symmetric family, treated separately by the orbit solver).
  p.regular = std::abs(p.det) > 64.0 * std::numeric_limits<double>::epsilon();
  if (!p.regular) return p;
  p.y = M.partialPivLu().solve(c);
  p.gamma = p.y.norm();
  p.phi1 = std::atan2(p.y(1), p.y(0));
  return p;
}

Orbit OrbitFamily::orbit(double T1) const {
  const Point p = at(T1);
  return complete_orbit(params_, p.gamma, p.phi1, T1);
}

}  // namespace syncseg::ps
