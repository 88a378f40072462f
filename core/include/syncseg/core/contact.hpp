#pragma once
// The first-contact solver: the earliest time s > 0 at which a ballistic bead
// (z(s) = z0 + v0 s - g s²/2) meets either vibrating plate.
//
// Method and guarantee
// --------------------
// With φ(s) = φ0 + ωs, the two gap functions are
//     d_bottom(s) = z(s) - Γ sin φ(s),        d_top(s) = H + Γ sin φ(s) - z(s) = H - d_bottom(s),
// so they share their critical points, and
//     d_bottom''(s) = -g + Γω² sin φ(s)
// vanishes only where sin φ = g/(Γω²): at most two inflection phases per period, known
// in closed form. Between consecutive inflections d_bottom' is monotone, so each gap
// function has at most one interior extremum there and is otherwise monotone. On each
// such piece the solver decides, from the sign of the gap at the piece's ends and (for
// the convex gap only) at its minimum, whether a downward crossing exists; a crossing
// is bracketed with a sign change and refined by TOMS748 (Boost.Math). Hence:
//   * no contact is ever skipped, grazing ones included, except one whose penetration
//     depth is below the rounding of the gap itself (~1e-16 of the lengths H and Γ);
//   * the time is returned to within `time_tolerance` periods (default 4e-16 T) or
//     2 epsilons of s, whichever is wider (no bracket is narrower than an ulp of s), of
//     the root of the gap as evaluated in double; `time_error` adds the gap's rounding
//     over the approach speed, and so bounds the error against the exact gap's root;
//   * the cost is bounded: a bead can meet neither plate while its centre is in the
//     middle band Γ < z < H - Γ (skipped in closed form, however slowly the bead
//     crosses it), and a bead that stays within a plate's reach for a whole period
//     must meet it, so at most a few periods of pieces (≤ 3 per period) are examined;
//     `max_pieces` guards the bound. (Beyond ~10^11 periods ahead the double phase ωs
//     itself is too coarse for this argument; such contacts cost more, or exhaust.)
// Gap values are computed from increments over the flight (cos x - 1 and sin x - x by
// cancellation-free formulas), so a bead that just left a plate sees a gap that is
// exactly zero at s = 0 and correctly signed for tiny s.

#include <cstdint>
#include <string>

#include "syncseg/core/params.hpp"
#include "syncseg/core/plates.hpp"

namespace syncseg::core {

struct ContactOptions {
  /// Width of the final bracket on the contact time, in periods. Default: a few ulps of T.
  /// Contacts more than ~2 periods ahead are bracketed to 2 epsilons of s instead.
  double time_tolerance = 4e-16;
  /// Bound on inflection-to-inflection pieces examined in one solve (never reached
  /// in valid use: see the guarantee above; it stops a solve from ever looping).
  int max_pieces = 100000;
  /// Bound on TOMS748 iterations per root (it converges in ~10 for smooth gaps).
  int max_root_iterations = 200;

  void validate() const;
};

/// A bead's ballistic state at the start of a flight.
struct FlightStart {
  double z = 0.0;      ///< centre height
  double v = 0.0;      ///< vertical velocity
  double phase = 0.0;  ///< plate phase ωt at the start, any real value (reduced internally)
};

enum class ContactStatus : std::uint8_t {
  Found,     ///< a contact at `time` ≥ 0
  Never,     ///< no contact ever (g = 0 and a bead at rest out of the plates' reach)
  Exhausted  ///< max_pieces reached: should not happen; reported instead of looping
};

struct Contact {
  ContactStatus status = ContactStatus::Never;
  Plate plate = Plate::Bottom;
  double time = 0.0;            ///< s, time after the flight start
  double approach_speed = 0.0;  ///< relative speed towards the plate at contact (≥ 0)
  /// Bound on |time - the true contact time| (the exact gap's root, same double inputs): the
  /// final bracket plus the gap's rounding over the approach speed, 2ρ/(w + √(w² - 2Mρ))
  /// with ρ the gap's rounding bound and M = g + Γω² ≥ |d''|. A bound for a transversal
  /// contact (w² ≥ 2Mρ); at a grazing one (w² < 2Mρ) the contact itself is decided by
  /// rounding and this is √(2ρ/M), its order of magnitude.
  double time_error = 0.0;
  double bracket = 0.0;         ///< the final bracket's width alone: the error vs the double gap's root
  int evaluations = 0;          ///< gap and gap-derivative evaluations spent
  int pieces = 0;               ///< monotone pieces examined

  bool found() const noexcept { return status == ContactStatus::Found; }
  std::string report() const;
};

/// The gap between a ballistic bead and each plate, measured from a flight start.
/// A small pure evaluator (value and derivative), shared by the solver, the tests'
/// brute-force scans and edmd's predictor.
class FlightGap {
 public:
  FlightGap(const PlateMotion& plates, double gravity, const FlightStart& start) noexcept;

  /// d_bottom(s) - d_bottom(0) and d_bottom'(s) from one sincos: what the solver needs
  /// at a piece end (the top gap's increment and rate are their negatives).
  struct Sample {
    double increment = 0.0;
    double rate = 0.0;
  };
  Sample evaluate(double s) const noexcept;
  double bottom_at_start() const noexcept { return bottom0_; }
  double top_at_start() const noexcept { return top0_; }

  /// d_bottom(s), d_top(s) and their time derivatives.
  double bottom(double s) const noexcept { return bottom0_ + increment(s); }
  double top(double s) const noexcept { return top0_ - increment(s); }
  double bottom_rate(double s) const noexcept;
  double top_rate(double s) const noexcept { return -bottom_rate(s); }
  /// d_bottom''(s) = -g + Γω² sin φ(s); the top gap's is its negative.
  double bottom_curvature(double s) const noexcept;
  /// Bead centre height z(s).
  double height(double s) const noexcept;

  double gap(Plate p, double s) const noexcept { return p == Plate::Bottom ? bottom(s) : top(s); }
  double gap_rate(Plate p, double s) const noexcept {
    return p == Plate::Bottom ? bottom_rate(s) : top_rate(s);
  }

  const PlateMotion& plates() const noexcept { return plates_; }
  double gravity() const noexcept { return gravity_; }
  const FlightStart& start() const noexcept { return start_; }
  double start_phase() const noexcept { return phase0_; }

 private:
  /// d_bottom(s) - d_bottom(0), evaluated without cancellation.
  double increment(double s) const noexcept;

  PlateMotion plates_;
  double gravity_;
  FlightStart start_;
  double phase0_;      // reduced to [0, 2π)
  double sin0_, cos0_;
  double bottom0_, top0_, rate0_;
};

class ContactSolver {
 public:
  /// Validates both argument sets (throws ParameterError).
  ContactSolver(const BeadPlateParams& params, ContactOptions options = {});

  /// Earliest s ≥ 0 at which the bead touches a plate while approaching it. A bead
  /// already touching or overlapping a plate and approaching it (rate ≤ 0 with a
  /// downward acceleration into it) collides at s = 0: it never tunnels.
  Contact first_contact(const FlightStart& start) const;

  const BeadPlateParams& params() const noexcept { return params_; }
  const ContactOptions& options() const noexcept { return options_; }
  const PlateMotion& plates() const noexcept { return plates_; }

 private:
  BeadPlateParams params_;
  ContactOptions options_;
  PlateMotion plates_;
};

}  // namespace syncseg::core
