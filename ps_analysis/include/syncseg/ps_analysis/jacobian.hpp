#pragma once
// The 2x2 Jacobian D of the one-period map (V, φ) -> (V', φ') at bottom impacts, its
// multipliers, and the kind of boundary a multiplier on the unit circle means.
//
// D is the product of two half-map Jacobians (bottom -> top, top -> bottom), each from
// implicit differentiation of the flight time τ defined by
//   h(τ) = z_from(φ) + wτ - gτ²/2 - z_to(φ + ωτ) = 0,  w = (1+ε)Γω cos φ - εv,
// with h_τ = ρ (the relative arrival velocity), h_φ = Γ cos φ - (1+ε)Γω sin φ τ
// - Γ cos(φ+ωτ), h_v = -ετ:
//   J = [ -ε - gετ/ρ          -(1+ε)Γω sin φ + g h_φ/ρ ]
//       [  ωετ/ρ               1 - ω h_φ/ρ             ]
// det J = -ε² a_from/a_to (a the approach speeds), so det D = ε⁴ on any period-1 orbit.

#include <Eigen/Core>
#include <complex>
#include <string>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps {

/// Half-map Jacobian: impact at phase φ with incoming v, flight τ, relative arrival velocity ρ.
Eigen::Matrix2d half_map_jacobian(double eps, double gamma, double omega, double gravity, double phase,
                                  double tau, double rho);

/// D at a period-1 orbit: rows (dV', dφ'), columns (dV, dφ).
Eigen::Matrix2d orbit_jacobian(const OrbitParams& params, const Orbit& orbit);

struct FiniteDifferenceJacobian {
  Eigen::Matrix2d D = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d error = Eigen::Matrix2d::Zero();  ///< |central(h) - central(2h)|/3 per element
  bool ok = false;                                  ///< every return map was smooth
};

/// Central differences of core's return map at (V, φ), steps h_V and h_φ (and 2h for
/// the Richardson error estimate).
FiniteDifferenceJacobian finite_difference_jacobian(const core::BounceEngine& engine, double V, double phi,
                                                    double step_V, double step_phi);

enum class BoundaryKind : std::uint8_t {
  None,              ///< not a boundary
  Fold,              ///< λ -> +1 where two orbits merge (Γ(T1) turns)
  Pitchfork,         ///< λ -> +1 on a branch that does not fold (symmetry breaking)
  PeriodDoubling,    ///< λ -> -1
  Grazing,           ///< the flight touches a plate between the impacts
  GrazingImpact,     ///< an impact's approach speed falls to zero
  OtherBranchFold,   ///< a second stable orbit is born in a fold on another branch
  RangeEnd           ///< the end of the requested Γ range
};

const char* to_string(BoundaryKind k) noexcept;

struct Multipliers {
  std::complex<double> lambda[2];
  double trace = 0.0;
  double det = 0.0;
  double max_modulus = 0.0;
  /// Eigenvalue condition numbers 1/|y*x| (x, y unit right/left eigenvectors); large
  /// near a double multiplier, where the multipliers are sensitive to D.
  double condition[2] = {1.0, 1.0};
  /// Stability margin 1 + det - |trace| (for 0 < det < 1 both |λ| < 1 iff it is > 0).
  double margin = 0.0;
  /// The least distance of a multiplier to +1 or -1. Its inverse is the condition number of
  /// the orbit as a fixed point of the one-period map (near +1, where (I - D) is near
  /// singular) or of its period-2 neighbour (near -1): a rounding δ in the orbit equations
  /// moves the orbit by about δ / unit_distance.
  double unit_distance = core::kInf;
  bool stable() const noexcept { return max_modulus < 1.0; }
  /// A multiplier within kIllConditionedDistance of ±1: the orbit and its stability verdict
  /// there rest on digits that rounding disturbs (reports say so).
  bool ill_conditioned() const noexcept { return unit_distance < kIllConditionedDistance; }
  /// 1e-6: at that distance an orbit carries 1e6 times the rounding of its equations (its
  /// phases to ~1e-10), six digits lost; a window end's own orbit (a fold's or a period
  /// doubling's) lies well inside it, an orbit 1e-3 away in Γ well outside.
  static constexpr double kIllConditionedDistance = 1e-6;
  std::string report() const;
};

Multipliers multipliers(const Eigen::Matrix2d& D);

/// τ1 = T / ln(1/max|λ|): the time for a bead to return to the orbit after a disturbance.
double recovery_time(const Multipliers& m, double period);

}  // namespace syncseg::ps
