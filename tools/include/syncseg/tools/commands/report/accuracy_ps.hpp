#pragma once
// The measurements behind `report accuracy`'s ps_orbit, ps_window and ps_jacobian sections
// (the errors, not the timings), apart so that tests can check them. In accuracy_ps.cpp.

#include <vector>

#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

namespace syncseg::tools {

// ---- ps_orbit, ps_window, ps_jacobian (accuracy_ps.cpp) ------------------------------

/// The stable orbit at Γ from all_orbits against its 50-digit root.
struct OrbitErrors {
  bool found = false;      ///< a stable orbit and a converged reference
  double phi1 = 0.0;       ///< |φ1 - ref|, rad
  double V = 0.0;          ///< |V - ref| / |ref|
  double multipliers = 0.0;  ///< max |λ - ref| over the pair
};
OrbitErrors orbit_errors(const ps::OrbitParams& params, double gamma, const ps::OrbitSolverOptions& options);

/// The window's stable ends and the unique level's high end against their 50-digit roots
/// (g > 0) or the closed forms (g = 0, Fold and Pitchfork ends only).
struct WindowEndError {
  ps::BoundaryKind kind = ps::BoundaryKind::None;
  double gamma = 0.0, reference = 0.0, error = 0.0, reported = 0.0;
};
struct WindowErrors {
  std::vector<WindowEndError> ends;
};
WindowErrors window_errors(const ps::OrbitParams& params, const ps::WindowOptions& options);

/// D at the stable orbit against the 50-digit D: analytic, and central differences at each
/// relative step (h |V| in V, h in φ); errors max |ΔD| / max |D_ref|.
struct JacobianErrors {
  bool found = false;
  double analytic = 0.0;
  std::vector<double> finite_difference;
};
JacobianErrors jacobian_errors(const ps::OrbitParams& params, double gamma, const std::vector<double>& steps);

}  // namespace syncseg::tools
