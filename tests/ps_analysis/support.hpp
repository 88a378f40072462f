#pragma once
// Small helpers shared by the ps_analysis tests. Nothing here calls ps_analysis's own
// solvers: these are the independent routes (core's engine, hand formulas) the tests
// compare against.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps::test {

using core::kTwoPi;
inline constexpr double kRound = std::numeric_limits<double>::epsilon();

/// |a - b| on the circle, in [0, π].
inline double circular_distance(double a, double b) { return std::abs(std::remainder(a - b, kTwoPi)); }

/// The velocity scale used for relative comparisons: max(Γω, √(gH)).
inline double velocity_scale(const OrbitParams& p, double gamma) {
  return std::max(gamma * p.omega(), std::sqrt(p.gravity * p.room));
}

/// One period of core's return map from a bottom impact at (V, φ1).
struct Repeat {
  bool ok = false;       ///< smooth return with exactly one top impact
  double dV = 0.0;       ///< |V' - V| / velocity scale
  double dphi = 0.0;     ///< |φ' - (φ1 + 2π)|
};

inline Repeat engine_repeat(const OrbitParams& p, double gamma, double V, double phi1) {
  const core::BounceEngine engine(p.at(gamma));
  const core::ReturnMapResult r = engine.return_map(V, phi1);
  Repeat out;
  out.ok = r.ok() && r.top_impacts == 1;
  out.dV = std::abs(r.velocity - V) / velocity_scale(p, gamma);
  out.dphi = std::abs(r.phase - (phi1 + kTwoPi));
  return out;
}

/// The least interior value of either plate gap along a ballistic flight from height z0
/// with velocity w0 at plate phase phi0, lasting tau, sampled on n points strictly
/// inside (0, tau) — a brute-force scan from the plain formulas, no root finding.
inline double sampled_min_gap(const OrbitParams& p, double gamma, double z0, double w0, double phi0, double tau,
                              int n) {
  const double omega = p.omega();
  double least = std::numeric_limits<double>::infinity();
  for (int i = 1; i < n; ++i) {
    const double s = tau * double(i) / double(n);
    const double z = z0 + w0 * s - 0.5 * p.gravity * s * s;
    const double bottom = z - gamma * std::sin(phi0 + omega * s);
    const double top = p.room + gamma * std::sin(phi0 + omega * s) - z;
    least = std::min({least, bottom, top});
  }
  return least;
}

}  // namespace syncseg::ps::test
