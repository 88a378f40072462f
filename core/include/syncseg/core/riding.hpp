#pragma once
// A bead in contact with a plate: the rebound, whether the plate presses the bead, when
// it lets go. Pure functions of (plates, g, phase), shared by the one-bead engine and edmd.

#include "syncseg/core/plates.hpp"

namespace syncseg::core {

struct PlateRebound {
  double v_after = 0.0;   ///< bead velocity after the impact
  double approach = 0.0;  ///< relative speed towards the plate before it (>= 0)
  double leave = 0.0;     ///< relative speed away from it after (= ε approach)
};

/// The impact law v' = (1+ε)u - εv on `plate` moving at u, with the approach speed clamped
/// at zero: a bead always leaves an impact with a non-negative separating speed, so
/// rounding cannot make it collide again at once.
inline PlateRebound plate_rebound(Plate plate, double v, double u, double eps) noexcept {
  PlateRebound r;
  const double towards = plate == Plate::Bottom ? u - v : v - u;
  r.approach = towards > 0.0 ? towards : 0.0;
  r.leave = eps * r.approach;
  r.v_after = plate == Plate::Bottom ? u + r.leave : u - r.leave;
  return r;
}

/// Acceleration of a bead at `plate` relative to the plate, positive away from it:
/// bottom -g - a_plate, top g + a_plate. Negative means the plate presses the bead.
inline double separating_acceleration(const PlateMotion& plates, double gravity, Plate plate,
                                      double phase) noexcept {
  const double relative = -gravity - plates.acceleration(phase);
  return plate == Plate::Bottom ? relative : -relative;
}

/// Phase advance (radians, in [0, 2π)) from `phase` until a bead riding `plate` is let go:
/// the bottom plate lets go where sin φ = g/(Γω²) rising (its acceleration passes -g),
/// the top plate where sin φ = g/(Γω²) falling. Returns false when it never lets go
/// (Γω² <= g on the bottom plate). Zero when it does not press the bead now.
bool liftoff_advance(const PlateMotion& plates, double gravity, Plate plate, double phase,
                     double& advance) noexcept;

/// The first instant, at or after t (in periods of the caller's clock), where the plate
/// really lets go: the lift-off phase rounded into the pressing side is stepped forward by
/// doubling nudges from 1e-18 periods until the separating acceleration is >= 0.
template <class Time, class PhaseOf, class Step>
Time nudge_to_release(const PlateMotion& plates, double gravity, Plate plate, Time t, PhaseOf phase_of, Step step) {
  double nudge = 1e-18;
  for (int k = 0; k < 64 && separating_acceleration(plates, gravity, plate, phase_of(t)) < 0.0; ++k) {
    t = step(t, nudge);
    nudge *= 2.0;
  }
  return t;
}

/// The remaining duration 2w/(|a|(1-ε)) of an accumulating impact sequence after an impact
/// that leaves `plate` with relative speed w while the plate presses with acceleration a < 0;
/// infinity when it does not accumulate (ε = 1, or the plate does not press).
double accumulation_time(double leave_speed, double separating_accel, double eps) noexcept;

}  // namespace syncseg::core
