#pragma once
// Plate kinematics in bead-centre coordinates: a bead centre touches the bottom
// plate at z = Γ sin ωt and the top plate at z = H + Γ sin ωt.
//
// Time is kept as (whole periods, fraction of a period) so that sin ωt is always
// evaluated on a reduced argument: a run of 10^9 periods keeps full phase accuracy.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "syncseg/core/params.hpp"

namespace syncseg::core {

enum class Plate : std::uint8_t { Bottom = 0, Top = 1 };

constexpr const char* to_string(Plate p) noexcept { return p == Plate::Bottom ? "bottom" : "top"; }

/// An instant as (cycle, fraction): t = (cycle + fraction) T with fraction in [0, 1).
struct Instant {
  std::int64_t cycle = 0;
  double fraction = 0.0;

  /// Plate phase ωt reduced to [0, 2π).
  double phase() const noexcept { return 2.0 * std::numbers::pi * fraction; }
  /// Absolute time in units of the period (loses precision only after ~10^15 periods).
  double periods() const noexcept { return double(cycle) + fraction; }

  /// This instant moved forward by `dt_periods` periods (dt may be negative).
  Instant plus_periods(double dt_periods) const noexcept {
    const double whole = std::floor(dt_periods);
    double frac = fraction + (dt_periods - whole);
    std::int64_t c = cycle + std::int64_t(whole);
    if (frac >= 1.0) {
      frac -= 1.0;
      ++c;
    }
    if (frac < 0.0) {  // cannot happen for finite input, kept for robustness
      frac += 1.0;
      --c;
    }
    if (frac >= 1.0) frac = std::nextafter(1.0, 0.0);
    return {c, frac};
  }

  /// Instant from a phase (radians, any value) and a base cycle.
  static Instant from_phase(double phase, std::int64_t cycle = 0) noexcept {
    return Instant{cycle, 0.0}.plus_periods(phase / (2.0 * std::numbers::pi));
  }

  friend bool operator==(const Instant&, const Instant&) = default;
  friend bool operator<(const Instant& a, const Instant& b) noexcept {
    return a.cycle < b.cycle || (a.cycle == b.cycle && a.fraction < b.fraction);
  }
};

/// Periods from a to b (b - a); exact to rounding of the fraction difference.
inline double periods_between(const Instant& a, const Instant& b) noexcept {
  return double(b.cycle - a.cycle) + (b.fraction - a.fraction);
}

/// Kinematics of both plates: pure functions of the phase ωt.
struct PlateMotion {
  double amplitude = 0.0;  ///< Γ
  double omega = 0.0;      ///< ω
  double room = 0.0;       ///< H

  static PlateMotion of(const BeadPlateParams& p) noexcept {
    return {p.drive.amplitude, p.drive.omega(), p.room};
  }

  /// Bead-centre height at contact with `plate` when the plates are at phase ωt.
  double contact_height(Plate plate, double phase) const noexcept {
    return (plate == Plate::Top ? room : 0.0) + amplitude * std::sin(phase);
  }
  double velocity(double phase) const noexcept { return amplitude * omega * std::cos(phase); }
  double acceleration(double phase) const noexcept { return -amplitude * omega * omega * std::sin(phase); }
};

}  // namespace syncseg::core
