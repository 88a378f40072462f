#pragma once
// Parameters of one bead between two vibrated plates, in the paper's units:
// bead diameter 1, bead mass 1, time unit such that g = 980 (so lengths are
// in bead diameters and, for 1 cm beads, time is in seconds).
//
// Every struct is plain data with documented defaults and a validate() that
// throws ParameterError naming the field, its value and the allowed range.

#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace syncseg::core {

/// Thrown by every validate(): names the parameter, its value and the allowed range.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string name, double value, std::string allowed);
  const std::string& name() const noexcept { return name_; }
  double value() const noexcept { return value_; }
  const std::string& allowed() const noexcept { return allowed_; }

 private:
  std::string name_;
  double value_;
  std::string allowed_;
};

/// Range checks shared by every validate(); `name` is the user-facing key.
/// Each rejects NaN and infinity as well as the out-of-range value.
void require_finite(const std::string& name, double value);
void require_positive(const std::string& name, double value);       // (0, inf)
void require_non_negative(const std::string& name, double value);   // [0, inf)
void require_in_closed(const std::string& name, double value, double lo, double hi);  // [lo, hi]
void require_in_half_open(const std::string& name, double value, double lo, double hi);  // [lo, hi)

/// The largest drive amplitude over the gap H that double precision resolves: at Γ = 2^32 H
/// a plate's position carries H to about 1e-6 of itself; far beyond, a bead's place in the
/// gap is lost in the rounding of Γ sin ωt and a run stops advancing (Γ = 1e30 did).
inline constexpr double kMaxAmplitudeOverRoom = 0x1p32;
/// ParameterError("drive.amplitude") unless amplitude <= kMaxAmplitudeOverRoom * room.
void require_resolved_gap(double amplitude, double room);

/// The most plate periods (and the fewest) a free fall across the gap, t_fall = sqrt(2H/g), may
/// span. Every engine resolves times to about 1e-15 of a period: below 2^-32 periods the fall is
/// lost in that tolerance (simulate at f = 1e-12 broke its own invariants; phase-diagram at
/// f = 1e-300 never finished); above 2^32 periods the plate phase at its end is not resolved
/// (bounce with gap.H = 1e300 made the contact solver give up). 2^32 matches the amplitude bound.
inline constexpr double kMaxFallPeriods = 0x1p32;
/// With g > 0: ParameterError unless 1 / kMaxFallPeriods <= f * t_fall <= kMaxFallPeriods,
/// naming the factor out of its usual scale (drive.frequency below 1, gap.H above 1, else
/// gap.H or gravity) and its bound. g = 0 has no fall and no bound.
void require_resolved_fall(double frequency, double room, double gravity);

/// Sinusoidal drive of both plates: displacement Γ sin ωt.
struct Drive {
  double amplitude = 0.1;   ///< Γ, in bead diameters; >= 0.
  double frequency = 50.0;  ///< f, in inverse time units; > 0.

  double omega() const noexcept { return 2.0 * std::numbers::pi * frequency; }
  double period() const noexcept { return 1.0 / frequency; }
  /// Peak plate acceleration Γω².
  double peak_acceleration() const noexcept { return amplitude * omega() * omega(); }
  void validate() const;
};

/// Everything the one-bead physics needs: drive, gap, gravity, bead-plate restitution.
struct BeadPlateParams {
  Drive drive;
  double room = 0.5;         ///< H = h - diameter: the travel of a bead centre; > 0.
  double gravity = 980.0;    ///< g along -z; >= 0 (g = 0 is the analytic limit).
  double restitution = 0.5;  ///< ε, bead-plate normal restitution, same for both plates; in [0, 1].

  /// Plate spacing h = H + bead diameter.
  double spacing() const noexcept { return room + 1.0; }
  /// g / (Γω²); > 1 means the plate never out-accelerates gravity (riding lasts for ever).
  double gravity_ratio() const noexcept;
  void validate() const;
};

/// Restitution of every species with the plates and of every pair of species.
/// Defaults are the paper's: A (ε = 0.5) and B (ε = 0.8); ε_AA = 0.5, ε_BB = 0.8, ε_AB = 0.7.
struct RestitutionTable {
  std::vector<std::string> species{"A", "B"};
  std::vector<double> plate{0.5, 0.8};                ///< bead-plate ε per species, in [0, 1]
  std::vector<std::vector<double>> pair{{0.5, 0.7},   ///< bead-bead ε per pair, symmetric,
                                        {0.7, 0.8}};  ///< in [0, 1]

  std::size_t size() const noexcept { return species.size(); }
  /// Index of a species by name; throws std::out_of_range naming the known ones.
  std::size_t index_of(const std::string& name) const;
  void validate() const;
};

}  // namespace syncseg::core
