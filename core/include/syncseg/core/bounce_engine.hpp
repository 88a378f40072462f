#pragma once
// The one-bead engine: a single bead between the two vibrated plates, simulated event
// by event, exactly (flights are parabolas, contacts come from the first-contact solver).
//
// Chattering: after an impact with relative speed w on a plate that presses the bead
// (relative acceleration a < 0 towards the plate), the next flights last 2wε^k/|a|, a
// geometric series. When its sum 2w/(|a|(1-ε)) is below `accumulation_window` periods,
// the engine jumps to the accumulation point (a Chattering state, then an Accumulation
// event) and lets the bead ride on the plate until the plate's acceleration lets it go:
// on the bottom plate when the plate's acceleration first passes -g downwards
// (sin ωt = g/(Γω²) rising), on the top plate when its downward acceleration falls back
// below g. With Γω² <= g a bead riding the bottom plate rides for ever, and the engine
// reports that instead of spinning.

#include <cstdint>
#include <string>
#include <vector>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/core/plates.hpp"

namespace syncseg::core {

enum class Motion : std::uint8_t {
  Flying,      ///< free flight under gravity
  Chattering,  ///< an accumulating impact sequence, summed in closed form, on `plate`
  Riding       ///< carried by `plate`
};

constexpr const char* to_string(Motion m) noexcept {
  return m == Motion::Flying ? "flying" : m == Motion::Chattering ? "chattering" : "riding";
}

struct BeadState {
  Instant time;
  double z = 0.25;  ///< centre height
  double v = 0.0;   ///< vertical velocity
  Motion motion = Motion::Flying;
  Plate plate = Plate::Bottom;  ///< the plate it chatters on or rides (when not flying)
  Instant accumulation;         ///< when Chattering: the accumulation point
};

enum class EventKind : std::uint8_t {
  Impact,        ///< a collision with a plate
  Accumulation,  ///< a chattering sequence's limit: the bead starts riding
  LiftOff        ///< the plate lets a riding bead go
};

constexpr const char* to_string(EventKind k) noexcept {
  return k == EventKind::Impact ? "impact" : k == EventKind::Accumulation ? "accumulation" : "liftoff";
}

struct BounceEvent {
  EventKind kind = EventKind::Impact;
  Plate plate = Plate::Bottom;
  Instant time;
  double z = 0.0;               ///< bead centre height (= the plate's contact height)
  double v_before = 0.0;        ///< bead velocity just before
  double v_after = 0.0;         ///< and just after
  double plate_velocity = 0.0;  ///< the plate's velocity at that instant
  double time_error = 0.0;      ///< bound on the contact time's error, periods (Contact::time_error)

  double phase() const noexcept { return time.phase(); }
};

struct ChatterOptions {
  /// An accumulating sequence whose remaining duration 2w/(|a|(1-ε)) is below this many
  /// periods is summed in closed form. The neglected change of the plate acceleration
  /// over the window moves the accumulation point by O(window²) periods.
  double accumulation_window = 1e-7;
  void validate() const;
};

struct BounceOptions {
  ContactOptions contact;
  ChatterOptions chatter;
  /// Guard on events per simulated period (never reached by a valid bead: chattering
  /// is summed); a run past it stops with RunStatus::EventLimit instead of spinning.
  std::int64_t max_events_per_period = 100000;
  /// Guard on consecutive events at one instant (a stuck state).
  int max_events_at_one_instant = 16;
  void validate() const;
};

enum class RunStatus : std::uint8_t {
  Completed,       ///< reached the requested end
  RidingForever,   ///< riding a plate that never lets go (Γω² <= g): stopped at the end, riding
  ContactFailure,  ///< the contact solver gave up (reported, never expected)
  EventLimit,      ///< more events than max_events_per_period allows
  Stuck            ///< too many events at one instant
};

const char* to_string(RunStatus s) noexcept;

struct RunSummary {
  RunStatus status = RunStatus::Completed;
  std::int64_t impacts = 0;
  std::int64_t accumulations = 0;
  std::int64_t liftoffs = 0;
  double max_time_error = 0.0;  ///< largest contact-time error bound, periods
  std::string report() const;
};

/// Receives the trajectory as segments and events; subscribe only what a run needs.
class BounceObserver {
 public:
  virtual ~BounceObserver() = default;
  /// The bead moves from `from` (flight, chatter or ride) until `until`, with no event between.
  virtual void on_segment(const BeadState& /*from*/, const Instant& /*until*/) {}
  virtual void on_event(const BounceEvent& /*event*/) {}
};

/// Result of the one-period return map at bottom-plate impacts.
struct ReturnMapResult {
  enum class Status : std::uint8_t {
    Ok,           ///< smooth flight(s) to the next bottom impact
    NotApproaching,  ///< the incoming velocity does not approach the bottom plate
    NonSmooth,    ///< chattering or riding happened before the next bottom impact
    NoReturn      ///< no bottom impact within the allowed periods
  };
  Status status = Status::Ok;
  double velocity = 0.0;     ///< V': incoming velocity at the next bottom impact
  double phase = 0.0;        ///< φ': its plate phase, unwrapped (φ' = φ + ω·elapsed)
  int top_impacts = 0;       ///< top-plate impacts in between
  double time_error = 0.0;   ///< largest contact-time error bound, in periods
  bool ok() const noexcept { return status == Status::Ok; }
};

class BounceEngine {
 public:
  /// Validates params and options (throws ParameterError).
  explicit BounceEngine(const BeadPlateParams& params, BounceOptions options = {});

  /// Advance `state` to its next event or to `until`, whichever is first, notifying the
  /// observer. Returns the status (Completed means "still fine").
  RunStatus step(BeadState& state, const Instant& until, BounceObserver* observer, RunSummary& summary) const;

  /// Simulate `periods` periods from `state` (updated in place).
  RunSummary run(BeadState& state, double periods, BounceObserver* observer = nullptr) const;

  /// Every event of a `periods`-long run from `state` (updated in place).
  std::vector<BounceEvent> events(BeadState& state, double periods, RunSummary* summary = nullptr) const;

  /// The one-period map taken at bottom-plate impacts: a bead hitting the bottom plate at
  /// plate phase φ with incoming velocity V → its next bottom impact (V', φ').
  ReturnMapResult return_map(double velocity, double phase, double max_periods = 64.0) const;

  /// The bead's state at `t` inside the segment that starts at `from`.
  BeadState state_at(const BeadState& from, const Instant& t) const;

  /// A flying bead at height z with velocity v at time t (checked to lie between the plates).
  BeadState flying(double z, double v, Instant t = {}) const;

  const BeadPlateParams& params() const noexcept { return params_; }
  const BounceOptions& options() const noexcept { return options_; }
  const ContactSolver& solver() const noexcept { return solver_; }
  const PlateMotion& plates() const noexcept { return plates_; }

 private:
  // Apply an impact at `t` (bead at the plate with velocity v_before) and decide whether a
  // chattering sequence accumulates.
  BounceEvent impact(BeadState& state, Plate plate, const Instant& t, double v_before, double time_error) const;
  // Relative acceleration of the bead away from `plate` at `phase` (< 0: pressed against it).
  double separating_acceleration(Plate plate, double phase) const noexcept;
  // The instant a riding bead is let go; false when it never is.
  bool liftoff_time(Plate plate, const Instant& from, Instant& lift) const;

  BeadPlateParams params_;
  BounceOptions options_;
  ContactSolver solver_;
  PlateMotion plates_;
};

}  // namespace syncseg::core
