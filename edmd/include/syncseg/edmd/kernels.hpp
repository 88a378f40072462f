#pragma once
// Small pure kernels of the event-driven simulator (no state, no loops over beads),
// in the style of HOOMD-blue's pair evaluators.

#include <cmath>
#include <limits>

namespace syncseg::edmd {

constexpr double kNever = std::numeric_limits<double>::infinity();

/// Time until two unit-diameter spheres touch, from their separation dr (second minus
/// first) and relative velocity dv at a common instant. Both beads fall under the same
/// gravity, so their relative motion is straight. Returns kNever when they do not meet,
/// and 0 when they already touch or overlap while approaching (dr·dv < -slop): beads
/// never tunnel. `slop` (a speed) is the rounding of dr·dv a collision leaves behind: a
/// pair that just collided with ε = 0 (or elastically, with no normal speed) touches
/// with a normal speed that is zero but for rounding, and must not collide again at once.
inline double pair_collision_time(double dx, double dy, double dz, double dvx, double dvy, double dvz,
                                  double slop = 0.0) noexcept {
  const double b = dx * dvx + dy * dvy + dz * dvz;
  if (b >= 0.0) return kNever;  // receding (or at rest relative to each other)
  const double c = dx * dx + dy * dy + dz * dz - 1.0;
  if (c <= 0.0) return b < -slop ? 0.0 : kNever;
  const double v2 = dvx * dvx + dvy * dvy + dvz * dvz;
  const double disc = b * b - v2 * c;
  if (disc < 0.0) return kNever;
  // The smaller root c / (-b + sqrt(disc)), written without cancellation.
  return c / (-b + std::sqrt(disc));
}

/// Time for a coordinate at x moving at v to leave the cell [lo, hi).
inline double cell_exit_time(double x, double v, double lo, double hi) noexcept {
  if (v > 0.0) return std::max(0.0, (hi - x) / v);
  if (v < 0.0) return std::max(0.0, (lo - x) / v);
  return kNever;
}

/// Shortest periodic image of a separation in a box of length L.
inline double minimum_image(double d, double L) noexcept {
  if (d > 0.5 * L) return d - L;
  if (d < -0.5 * L) return d + L;
  return d;
}

}  // namespace syncseg::edmd
