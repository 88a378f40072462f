#pragma once
// PS windows in Γ for given (ε, H, f, g), at the first two of the three levels:
//   stable           the primary period-1 orbit exists, is admissible, and both |λ| < 1;
//   unique period-1  it is the only stable admissible period-1 orbit.
// (The third, unique attractor, is basin.hpp's.)
//
// Every period-1 orbit lies on the explicit family Γ(T1) (orbit_equations.hpp), plus,
// at g = 0 only, the symmetric line T1 = T/2. The family is scanned in its parameter;
// where an indicator (an approach speed, the flight's clearance, the stability margins
// 1 + ε⁴ ∓ tr D, the Γ range) changes sign, the boundary is located by TOMS748 on that
// indicator, so each window end is a root of its boundary condition, not a grid point.
// Within a stable piece Γ is monotone in the parameter (a turning point has λ = +1), so
// each piece maps to one Γ interval. The primary orbit is the stable piece reaching the
// lowest Γ (born in the fold at Γ_min).

#include <optional>
#include <string>
#include <vector>

#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps {

struct WindowOptions {
  double gamma_low = 1e-4;         ///< searched Γ range [low, high]; > 0
  double gamma_high = 1.0;
  int grid = 4096;                 ///< samples of the family parameter; >= 64
  /// Samples are refined until Γ moves less than this, relative to the cell's own Γ (not
  /// to gamma_high: the result must not depend on the searched range), between them. 5e-3
  /// costs about what 2e-3 relative to gamma_high = 1 did at the paper's parameters.
  double max_gamma_step = 5e-3;
  double parameter_tolerance = 1e-15;  ///< final bracket on the family parameter, in periods
  void validate() const;
};

/// One end of a stable piece, or of a window.
struct WindowEnd {
  double gamma = 0.0;
  double error = 0.0;  ///< |Γ| change across the final bracket: a bound on the error in Γ
  BoundaryKind kind = BoundaryKind::None;
  /// At a unique-level end where a second stable orbit appears or disappears, `kind`,
  /// `orbit` and `multipliers` are that other orbit's (whatever its mechanism: a fold, a
  /// grazing, ...), not the primary's; false at the primary's own ends.
  bool other_orbit = false;
  Orbit orbit;
  Multipliers multipliers;
  std::string describe() const;
};

/// A connected piece of stable, admissible period-1 orbits, ordered by Γ.
struct StablePiece {
  WindowEnd low, high;
  bool symmetric_line = false;  ///< on the g = 0 symmetric line
  bool primary = false;
};

struct GammaInterval {
  WindowEnd low, high;
  double width() const noexcept { return high.gamma - low.gamma; }
};

struct WindowReport {
  OrbitParams params;
  std::vector<StablePiece> pieces;        ///< every stable admissible piece in the range
  std::optional<GammaInterval> stable;    ///< level 1: the primary orbit's stable interval
  std::vector<GammaInterval> unique;      ///< level 2: where it is the only stable period-1 orbit
  double max_error = 0.0;                 ///< largest boundary error in Γ
  int orbit_evaluations = 0;
  /// The stable pieces beyond the primary orbit's, ordered by Γ, which neither level counts
  /// (the paper's windows are the primary's): e.g. the primary family restabilised past a
  /// period-doubling gap, where a bead locks all the same.
  std::vector<GammaInterval> other_stable() const;
  std::string report() const;
};

/// Throws ParameterError for bad parameters; a range without a window is reported as an
/// empty `stable` (not an error).
WindowReport find_windows(const OrbitParams& params, const WindowOptions& options = {});

}  // namespace syncseg::ps
