#include "syncseg/ps_analysis/orbit_equations.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <sstream>

#include "syncseg/core/constants.hpp"

namespace syncseg::ps {

double OrbitParams::omega() const noexcept { return core::kTwoPi * frequency; }

core::BeadPlateParams OrbitParams::at(double gamma) const {
  core::BeadPlateParams p;
  p.drive.amplitude = gamma;
  p.drive.frequency = frequency;
  p.room = room;
  p.gravity = gravity;
  p.restitution = restitution;
  return p;
}

// Where the family is resolved in double precision (README, "Near the pole"). For g > 0 the
// fold sits within δ/T ≈ 1.3 (1−ε) g/(ω²H) of the pole at T1 = T/2, a few ulps of T1/T at
// the bound 2e-15 (measured at ε = 0.5, H = 0.5: f = 1e8, at 2.5e-15, exact to 1e-12; orbits
// at g = 3e-10, f = 50, at 3e-15, all found; lost at g = 1e-10 (1e-15) and f = 6e8
// (7e-17)). And M loses ~log10(1/(1−ε)) digits across the whole family: ε = 1 − 1e-11 is
// exact to 1e-5, 1 − 1e-13 already 1.3 % off. Refused, not answered wrongly; g = 0 is the
// exact limit of both.
constexpr double kMinPoleOffset = 2e-15;
constexpr double kMaxRestitution = 1.0 - 1e-11;

void OrbitParams::validate() const {
  core::require_in_closed("restitution", restitution, 0.0, kMaxRestitution);
  core::require_positive("gap.H", room);
  // core's drive check: f > 0 with a finite period (a subnormal f has 1/f = inf, and
  // `orbit -f 1e-310` searched an infinite period for ever).
  core::Drive{.amplitude = 0.0, .frequency = frequency}.validate();
  core::require_non_negative("gravity", gravity);
  const double w2 = omega() * omega();
  if (gravity > 0.0 && (1.0 - restitution) * gravity / (w2 * room) < kMinPoleOffset) {
    // Blamed on g when f is one a plate can have, else on f.
    constexpr double kPlausibleFrequency = 1e5;
    const std::string why = " at this restitution and H: (1 - eps) g / (omega^2 H) must be >= 2e-15, or the orbits "
                            "crowd closer to T1 = T/2 than double precision resolves (gravity = 0 is the exact limit)";
    std::ostringstream allowed;
    allowed.precision(3);
    if (frequency <= kPlausibleFrequency) {
      allowed << "0 or >= " << kMinPoleOffset * w2 * room / (1.0 - restitution) << why << " at f = " << frequency;
      throw core::ParameterError("gravity", gravity, allowed.str());
    }
    allowed << "<= " << std::sqrt((1.0 - restitution) * gravity / (kMinPoleOffset * room)) / core::kTwoPi
            << why << " and g = " << gravity;
    throw core::ParameterError("drive.frequency", frequency, allowed.str());
  }
  core::require_resolved_fall(frequency, room, gravity);
}

std::string Orbit::report() const {
  std::ostringstream out;
  out.precision(12);
  out << "Gamma=" << gamma << " phi1=" << phi1 << " phi2=" << phi2 << " T1=" << T1 << " T2=" << T2
      << " V=" << V << " V_top=" << V_top;
  return out.str();
}

namespace {
// Above ε = 1 - this, complete_orbit takes V from (ii) rather than (i) (see there).
constexpr double kNearElastic = 1e-3;
}  // namespace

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
  if (1.0 - eps < kNearElastic) {
    // As ε -> 1, (i) determines V only through (1-ε²)V: the rounding of its right-hand
    // side (~1e-16 Γω) becomes a V error ~1e-16 Γω/(1-ε²) (1e-7 relative at ε = 1 - 1e-9),
    // and core's engine then misses the orbit's impacts by more than kSolverAgreement.
    // On the family (ii) holds as well and is well conditioned: w1 from it, V from w1.
    const double lift = params.room + gamma * (std::sin(o.phi2) - std::sin(phi1));
    o.w1 = (lift + 0.5 * g * T1 * T1) / T1;
    o.V = ((1.0 + eps) * u1 - o.w1) / eps;
  } else {
    o.V = ((1.0 + eps) * (u2 - eps * u1) + eps * g * T1 - g * o.T2) / (1.0 - eps * eps);
    o.w1 = (1.0 + eps) * u1 - eps * o.V;
  }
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

namespace {
// Below this relative determinant the rows of M(T1) are so nearly parallel (T1 near T/2)
// that M's determinant and the solution lose ~log10(1/det) digits to cancellation; the
// offset form is used there instead. Where it is not, results are those of M(T1) itself.
constexpr double kOffsetBelow = 1e-3;
// ... and within this many periods of T/2 (the folds near the pole lie at δ/T ≈
// 1.3(1-ε)g/(ω²H), 1.3e-5 at ε = 0.5, f = 1600, and much closer in every case of concern).
constexpr double kOffsetWithin = 1e-3;
}  // namespace

void OrbitFamily::offset_system(double delta, Eigen::Matrix2d& R, Eigen::Vector2d& d) const {
  const double eps = params_.restitution;
  const double omega = params_.omega();
  const double g = params_.gravity;
  const double H = params_.room;
  const double half = 0.5 * params_.period();
  const double T1 = half + delta;  // rounded; row 0 is insensitive to it (no cancellation)
  const double a = omega * delta;  // θ = ωT1 = π + a
  const double sa = std::sin(a), ca = std::cos(a);
  const double sh = std::sin(0.5 * a);
  const double one_minus_ca = 2.0 * sh * sh;
  const double one_plus_ca = 2.0 - one_minus_ca;  // 1 + cos a, ~2 near the pole
  const double r = (1.0 + eps) / (1.0 - eps);
  const double q = -half * (1.0 - eps) + delta * (1.0 + eps);  // εT1 - T2
  // Row 0 exactly as in system(), with cos θ = -cos a, sin θ = -sin a, cos θ - 1 = -(1 + cos a).
  const double Vc = -omega * (ca + eps) / (1.0 - eps);
  const double Vs = omega * sa / (1.0 - eps);
  const double V0 = g * q / (1.0 - eps * eps);
  R(0, 0) = T1 * ((1.0 + eps) * omega - eps * Vc) + sa;
  R(0, 1) = -T1 * eps * Vs + one_plus_ca;
  d(0) = eps * T1 * V0 + 0.5 * g * T1 * T1 + H;
  // Row 0 + row 1: (T1 w1c + T2 Vc, T1 w1s + T2 Vs) y = V0 q + g(T1² - T2²)/2; H cancels.
  R(1, 0) = half * omega * one_minus_ca + a * r * one_plus_ca;
  R(1, 1) = omega * sa * (half - delta * r);
  d(1) = g * q * q / (1.0 - eps * eps) + g * params_.period() * delta;
}

OrbitFamily::Point OrbitFamily::solve_offset(double delta) const {
  Eigen::Matrix2d R;
  Eigen::Vector2d d;
  offset_system(delta, R, d);
  Point p;
  p.offset = true;
  // Scale of M's rows, for the relative determinant (at g > 0 det R = det M).
  double scale = R.row(0).norm() * (R.row(1) - R.row(0)).norm();
  if (params_.gravity == 0.0) {
    // At g = 0, d(1) = 0 and row 1 is O(a): divide it by a, exactly (sin a / a and
    // (1 - cos a)/a = sin(a/2)·sinc(a/2) need no cancellation). The scaled row tends to
    // (2r, π) at a = 0, so Γ(T1) is the asymmetric branch continued smoothly through
    // T1 = T/2, where it meets the symmetric line in the pitchfork (tan φ1 = -4σ/π²).
    // Unscaled, the solution of the nearly singular M was rounding noise that could take
    // any Γ on the symmetric line: spurious asymmetric orbits below Γ_max.
    const double a = params_.omega() * delta;
    const auto sinc = [](double x) { return x == 0.0 ? 1.0 : std::sin(x) / x; };
    const double r = (1.0 + params_.restitution) / (1.0 - params_.restitution);
    const double sh = std::sin(0.5 * a);
    const double one_plus_ca = 2.0 - 2.0 * sh * sh;
    const double half = 0.5 * params_.period();
    R(1, 0) = half * params_.omega() * sh * sinc(0.5 * a) + r * one_plus_ca;
    R(1, 1) = params_.omega() * sinc(a) * (half - delta * r);
    d(1) = 0.0;
    scale = R.row(0).norm() * R.row(1).norm();
  }
  // det R = det M (a row operation), ≈ 2σa(π² - 4)/π: no cancellation, zero only at δ = 0
  // (at g = 0 det R/a, zero nowhere near δ = 0).
  const double det = R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0);
  p.det = scale > 0.0 ? det / scale : 0.0;
  p.regular = det != 0.0 && std::isfinite(det);
  if (!p.regular) return p;
  p.y = Eigen::Vector2d((d(0) * R(1, 1) - R(0, 1) * d(1)) / det, (R(0, 0) * d(1) - R(1, 0) * d(0)) / det);
  p.gamma = p.y.norm();
  p.phi1 = std::atan2(p.y(1), p.y(0));
  return p;
}

OrbitFamily::Point OrbitFamily::at(double T1) const { return at(T1, T1 - 0.5 * params_.period()); }

// δ itself, not T1's rounding of it, when the offset form is used.
OrbitFamily::Point OrbitFamily::at_offset(double delta) const { return at(0.5 * params_.period() + delta, delta); }

OrbitFamily::Point OrbitFamily::at(double T1, double delta) const {
  Eigen::Matrix2d M;
  Eigen::Vector2d c;
  system(T1, M, c);
  Point p;
  const double scale = M.row(0).norm() * M.row(1).norm();
  p.det = scale > 0.0 ? M.determinant() / scale : 0.0;
  // Near T1 = T/2, the pole of Γ(T1) at g > 0, M is nearly singular and loses digits:
  // there the offset form in δ = T1 - T/2 is accurate to rounding and singular only at
  // δ = 0. (At g = 0, T1 = T/2 is also where the symmetric line, treated separately by
  // the orbit solver, meets the asymmetric branch; the offset form, row 1 divided by ωδ,
  // is regular there and gives that branch.) Only near the pole: as ε -> 1 both forms lose
  // ~log10(1/(1-ε)) digits everywhere else, and the offset form's different noise there
  // made find_windows' refinement explode at ε = 1 - 1e-14.
  if (!(std::abs(p.det) >= kOffsetBelow) && std::abs(delta) < kOffsetWithin * params_.period())
    return solve_offset(delta);
  // Elsewhere (T1 -> 0 or T, where Γ -> infinity) a relative determinant at rounding level.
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
