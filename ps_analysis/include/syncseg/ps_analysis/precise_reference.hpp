#pragma once
// An independent high-precision reference for period-1 orbits and PS window ends, in
// 50 significant digits (Boost.Multiprecision's cpp_bin_float_50, inside the .cpp only).
//
// Written afresh from the physics, not from the double solver's route (no T1 family, no
// M(T1) y = c, no implicit-differentiation formula for D): a bead leaves a plate with
// (1+ε)u − εv, flies ballistically, and its flight time is the root of its gap to the
// other plate, found by Newton's method. A period-1 orbit is a root of the three
// conditions "the ascent ends on the top plate", "the descent ends on the bottom plate
// one period later", "the velocity returns" — equations (ii), (iii), (i) of
// ps_analysis/README.md, evaluated directly — in the unknowns (V, φ1, T1). D is the
// derivative of the return map itself, carried exactly by forward-mode dual numbers
// through those flights (so det D = ε⁴ is a check, not an input). A window end adds Γ to
// the unknowns and its boundary condition to the equations:
//   fold, other branch's fold, pitchfork at g > 0   det(D − I) = 0   (λ = +1)
//   period doubling                                  det(D + I) = 0   (λ = −1)
//   grazing                                          a gap and its rate both 0 inside a flight
//   grazing impact                                   an approach speed 0
//   pitchfork at g = 0 (on the symmetric line)       the half-period map, mirrored, has μ = −1
// Every system is solved by Newton's method (finite-difference Jacobian in 50 digits,
// step 1e-22 of each unknown's scale) to a step below 1e-44 of the scale. The seed only
// has to lie in the root's basin (the double solver's answer is such a seed): the root
// is defined by the equations, and the tests check that other seeds give the same digits.
//
// The parameters are taken as exact: the doubles ε, H, f, g, Γ are their own values,
// and ω = 2πf is formed in 50 digits (the double solver rounds ω; that is part of its
// error). The unique-attractor level is a census of initial conditions, not a boundary
// condition, and has no reference here.

#include <Eigen/Core>
#include <complex>
#include <string>

#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps {

/// A period-1 orbit in 50 digits, rounded to double at the interface.
struct PreciseOrbit {
  double gamma = 0.0;
  double phi1 = 0.0;   ///< bottom-impact phase (as the seed's branch: not reduced)
  double phi2 = 0.0;   ///< top-impact phase φ1 + ωT1
  double T1 = 0.0;     ///< ascent time
  double T2 = 0.0;     ///< descent time
  double V = 0.0;      ///< incoming velocity at the bottom impact
  double V_top = 0.0;  ///< incoming velocity at the top impact
  Eigen::Matrix2d D = Eigen::Matrix2d::Zero();  ///< rows (dV', dφ'), columns (dV, dφ)
  Multipliers multipliers;  ///< of D, computed in 50 digits (condition numbers not computed: 1)
  double det_minus_eps4 = 0.0;  ///< det D − ε⁴, formed in 50 digits (0 up to rounding)
  double residual = 0.0;        ///< largest scaled residual of (i)-(iii): / (H + Γ), / (Γω + gT)
  double error = 0.0;           ///< the last Newton step, relative to each unknown's scale
  int iterations = 0;
  bool converged = false;       ///< step below 1e-44 of the scale
  /// 40 significant digits of φ1, V, T1 and tr D, for comparisons beyond double.
  std::string phi1_digits, V_digits, T1_digits, trace_digits;
};

/// The period-1 orbit at amplitude `gamma` nearest `seed` (its φ1, V, T1 start Newton's
/// method; seed.gamma is not used). Throws ParameterError for bad parameters.
PreciseOrbit precise_orbit(const OrbitParams& params, double gamma, const Orbit& seed);

/// A window end solved as the root of its boundary condition.
struct PreciseWindowEnd {
  BoundaryKind kind = BoundaryKind::None;
  double gamma = 0.0;        ///< the end, rounded to double
  double gamma_tail = 0.0;   ///< the end minus `gamma`, from 50 digits: gamma + gamma_tail is it to ~1e-32
  double gamma_error = 0.0;  ///< error estimate of the 50-digit end: its last Newton step in Γ (absolute)
  std::string gamma_digits;  ///< 40 significant digits of the end
  PreciseOrbit orbit;        ///< the orbit at the end (its residual, D, multipliers)
  double condition = 0.0;    ///< the boundary condition's residual at the root (scaled)
  int iterations = 0;
  bool converged = false;
};

/// The window end of this kind nearest `seed` (seed.gamma, φ1, V, T1 start Newton's
/// method). Kinds: Fold, OtherBranchFold, Pitchfork, PeriodDoubling, Grazing,
/// GrazingImpact; Pitchfork at g = 0 is the symmetric line's (seed.T1 is taken as T/2).
/// RangeEnd and None are not boundary conditions: ParameterError.
PreciseWindowEnd precise_window_end(const OrbitParams& params, BoundaryKind kind, const Orbit& seed);

}  // namespace syncseg::ps
