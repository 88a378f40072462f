#pragma once
// The period-1 (n = 1) orbit equations of one bead between the plates, derived in
// ps_analysis/README.md. Bottom impact at plate phase φ1 with incoming velocity V,
// ascent time T1, top impact at φ2 = φ1 + ωT1 with incoming velocity V_top, descent
// T2 = T - T1. With u_i = Γω cos φ_i, w1 = (1+ε)u1 - εV, V_top = w1 - gT1 and
// w2 = (1+ε)u2 - εV_top:
//   (i)   (1-ε²)V = (1+ε)Γω(C2 - εC1) + εgT1 - gT2          velocity returns to V
//   (ii)  w1 T1 - gT1²/2 = H + Γ(S2 - S1)                     ascent displacement
//   (iii) w2 T2 - gT2²/2 = -(H + Γ(S2 - S1))                  the descent cancels it
// For a fixed T1 all three are linear in y = Γ(cos φ1, sin φ1) once V is eliminated
// with (i): M(T1) y = c(T1). So every period-1 orbit at fixed (ε, H, f, g) lies on the
// explicit family Γ(T1) = |y(T1)|, φ1(T1) = arg y(T1), T1 in (0, T).

#include <Eigen/Core>
#include <string>

#include "syncseg/core/params.hpp"

namespace syncseg::ps {

/// Everything but the amplitude Γ: the axes of a window search.
struct OrbitParams {
  double restitution = 0.5;  ///< ε in [0, 1): at ε = 1 equation (i) loses V and orbits are not isolated
  double room = 0.5;         ///< H > 0
  double frequency = 50.0;   ///< f > 0
  double gravity = 980.0;    ///< g >= 0

  double omega() const noexcept;
  double period() const noexcept { return 1.0 / frequency; }
  /// The one-bead parameters at amplitude Γ (for core's engine and solver).
  core::BeadPlateParams at(double gamma) const;
  void validate() const;
};

/// A period-1 orbit, complete.
struct Orbit {
  double gamma = 0.0;  ///< Γ
  double phi1 = 0.0;   ///< bottom-impact phase, in (-π, π]
  double T1 = 0.0;     ///< ascent time
  double T2 = 0.0;     ///< descent time, T - T1
  double phi2 = 0.0;   ///< top-impact phase φ1 + ωT1 (not reduced)
  double V = 0.0;      ///< incoming velocity at the bottom impact (the paper's V_n)
  double V_top = 0.0;  ///< incoming velocity at the top impact (the paper's V_{n+1})
  double w1 = 0.0;     ///< velocity leaving the bottom plate
  double w2 = 0.0;     ///< velocity leaving the top plate

  std::string report() const;
};

/// The orbit through (Γ, φ1, T1), with V from equation (i).
Orbit complete_orbit(const OrbitParams& params, double gamma, double phi1, double T1);

/// Residuals of equations (i), (ii), (iii) at (V, φ1, T1): (velocity, length, length).
Eigen::Vector3d orbit_residuals(const OrbitParams& params, double gamma, double V, double phi1, double T1);

/// The scaled size of a residual vector: |r_i| / (Γω) for (i), / (H + Γ) for (ii), (iii).
double scaled_residual(const OrbitParams& params, double gamma, const Eigen::Vector3d& r);

/// The pole zone of Γ(T1) at g > 0: within |T1 - T/2| < kPoleZone·T the window scan and
/// all_orbits search in u = ln|δ/T| (δ = T1 - T/2) instead of T1/T. The fold there is only
/// ~1.3(1-ε)g/(ω²H)·T wide, and an absolute tolerance of 1e-15 T in T1 left Γ at the fold
/// off by O((1e-15 T/δ)²) (1e-3 at f = 1e8) or merged its two orbits.
inline constexpr double kPoleZone = 1e-3;

/// The family of all period-1 orbits at fixed (ε, H, f, g), parametrized by T1.
class OrbitFamily {
 public:
  explicit OrbitFamily(const OrbitParams& params);  // validates

  /// M(T1) y = c(T1) with y = Γ(cos φ1, sin φ1).
  void system(double T1, Eigen::Matrix2d& M, Eigen::Vector2d& c) const;

  /// The same system in the offset form, for T1 = T/2 + δ, T2 = T/2 - δ: row 0 of M and
  /// c unchanged, row 1 replaced by row 0 + row 1 (H cancels, every term is O(δ) and is
  /// computed without cancellation), so det R = det M is O(δ) to full relative precision
  /// near the pole of Γ(T1) at T1 = T/2, where the rows of M are nearly parallel.
  void offset_system(double delta, Eigen::Matrix2d& R, Eigen::Vector2d& d) const;

  struct Point {
    bool regular = false;  ///< M(T1) invertible (to working precision)
    bool offset = false;   ///< solved in the offset form (near the pole T1 = T/2)
    double gamma = 0.0;    ///< |y|
    double phi1 = 0.0;     ///< arg y
    double det = 0.0;      ///< det M(T1), scaled by the norms of its rows
    Eigen::Vector2d y = Eigen::Vector2d::Zero();
  };
  /// The family at T1: M(T1) y = c(T1), or, within 1e-3 T of T/2 where M is nearly
  /// singular (|det| below 1e-3 of its rows' norms), the offset form at δ = T1 - T/2 (exact;
  /// at g = 0 with row 1 divided by ωδ, regular at δ = 0: the asymmetric branch there).
  Point at(double T1) const;
  /// The family at T1 = T/2 + δ, with δ resolved below ulp(T/2): as at(T/2 + δ) where M is
  /// well conditioned, the offset form at this δ elsewhere.
  Point at_offset(double delta) const;
  /// As at(T1), with δ = T1 - T/2 given to full precision for the offset form (T1 is
  /// the caller's own rounding of T/2 + δ, used by M where it is well conditioned).
  Point at(double T1, double delta) const;

  /// The orbit at T1 (regular points only).
  Orbit orbit(double T1) const;

  const OrbitParams& params() const noexcept { return params_; }

 private:
  OrbitParams params_;
  Point solve_offset(double delta) const;
};

}  // namespace syncseg::ps
