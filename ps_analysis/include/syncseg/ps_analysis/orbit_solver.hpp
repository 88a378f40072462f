#pragma once
// All admissible period-1 orbits at one parameter point (ε, H, Γ, f, g).
//
// Route: the orbit family Γ(T1) (orbit_equations.hpp) is sampled on a grid over
// T1 in (0, T) (at g > 0, within 1e-3 T of the pole of Γ(T1) at T1 = T/2, next to which
// the primary orbit's fold lies as ε -> 1 or f -> ∞, evenly in ln|T1 - T/2| and bracketed
// in it); every solution of Γ(T1) = Γ is
// bracketed by a sign change (or, for two roots hidden inside one cell, by the cell's
// local extremum of Γ(T1), located with Brent's method and, when that finds no crossing,
// a sampled zoom), then refined with TOMS748. At g = 0 the symmetric orbits form a
// whole line at T1 = T/2, solved on that line directly. Each orbit is then polished
// and checked by GSL's multiroot solver on the three original equations (its residual
// is reported), and tested for admissibility over its entire flight.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps {

/// Whether a candidate orbit is physical: both impacts approach their plate and the
/// whole flight stays strictly between the plates.
struct Admissibility {
  double approach_bottom = 0.0;  ///< u1 - V (> 0: the bead approaches the bottom plate)
  double approach_top = 0.0;     ///< V_top - u2 (> 0)
  double clearance = 0.0;        ///< least interior local minimum of either gap over both flights
  bool solver_agrees = false;    ///< core's first-contact solver finds exactly these two impacts
  bool admissible() const noexcept {
    return approach_bottom > 0.0 && approach_top > 0.0 && clearance > 0.0 && solver_agrees;
  }
  std::string report() const;
};

/// The admissibility of an orbit (uses core's FlightGap and ContactSolver).
Admissibility check_admissibility(const OrbitParams& params, const Orbit& orbit);

/// Least interior local minimum of either gap along a flight of duration tau that starts
/// at `start` (+infinity when neither gap has an interior minimum).
double flight_clearance(const core::FlightGap& gap, double tau);

struct OrbitSolverOptions {
  int grid = 2048;                 ///< T1 samples over (0, T); >= 16
  double time_tolerance = 1e-15;   ///< bracket width on T1, in periods
  double edge = 1e-9;              ///< T1 is searched in [edge, 1 - edge] periods
  bool polish = true;              ///< run GSL's multiroot check on each orbit
  void validate() const;
};

struct OrbitInfo {
  Orbit orbit;
  Eigen::Matrix2d D = Eigen::Matrix2d::Zero();
  Multipliers multipliers;
  Admissibility admissibility;
  double residual = 0.0;        ///< scaled residual of equations (i)-(iii)
  double polish_residual = -1;  ///< scaled residual after GSL's multiroot polish (-1: not run)
  double polish_shift = 0.0;    ///< how far GSL moved (φ1, T1), relative: agreement of the two routes
  double recovery_time = 0.0;   ///< τ1 = T / ln(1/max|λ|)
  bool symmetric_line = false;  ///< from the g = 0 symmetric line T1 = T/2
  bool stable() const noexcept { return multipliers.stable(); }
  bool admissible() const noexcept { return admissibility.admissible(); }
};

struct OrbitSet {
  double gamma = 0.0;
  std::vector<OrbitInfo> orbits;  ///< every solution of the equations, admissible or not, by T1
  double max_residual = 0.0;
  int family_evaluations = 0;
  std::size_t admissible_count() const;
  std::size_t stable_count() const;  ///< admissible and stable
  std::string report() const;
};

/// Fill in D, multipliers, admissibility and residual for an orbit.
OrbitInfo analyse_orbit(const OrbitParams& params, const Orbit& orbit);

OrbitSet all_orbits(const OrbitParams& params, double gamma, const OrbitSolverOptions& options = {});

}  // namespace syncseg::ps
