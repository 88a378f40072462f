#pragma once
// The event-driven simulator: N hard spheres (diameter 1, mass 1) of several species,
// between two vibrated plates (bilayer) or in a periodic cube, simulated event by event.
//
// Events: bead-bead collisions (relative motion is straight: a quadratic), bead-plate
// impacts (core's first-contact solver, shared), cell crossings (a 2D x-y grid for the
// bilayer, whose gap is thinner than two beads; 3D for the cube), lift-offs of beads
// riding a plate, and rechecks that end a bounded prediction horizon. One pending event
// per bead, predicted only for the beads an event touched; stale events are recognised
// by collision counters (lazy invalidation).
//
// Time is kept as (whole rebase intervals, offset): the offset stays in [0, 2 intervals),
// so sin ωt is always evaluated on a reduced argument. The bilayer rebases every period.
//
// Inelastic collapse is stopped with the TC model (SystemParams::tc). A plate impact
// whose next flight would be shorter than tc while the plate presses the bead (so TC
// would make the following micro-bounces elastic and endless) ends in riding, core's
// state for a chattering sequence; the neglected bounce height is below |a| tc²/8.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/plates.hpp"
#include "syncseg/edmd/cells.hpp"
#include "syncseg/edmd/params.hpp"
#include "syncseg/edmd/scheduler.hpp"

namespace syncseg::edmd {

/// A bead's state at its own time `t` (positions advance lazily). 64 bytes: the hot data
/// of one bead in one cache line (an array of structs on purpose: every event reads all of
/// it for two beads).
struct alignas(64) Bead {
  double x = 0, y = 0, z = 0;
  double vx = 0, vy = 0, vz = 0;
  double t = 0;      ///< time of this state (rebased clock)
  double last = -std::numeric_limits<double>::infinity();  ///< previous collision (TC model)
};

enum class Motion : std::uint8_t { Flying, RidingBottom, RidingTop };

enum class EventType : std::uint8_t {
  None,     ///< nothing scheduled
  Pair,     ///< collision with a partner (or a Recheck when it has none)
  Bottom,   ///< impact on the bottom plate
  Top,      ///< impact on the top plate
  Cell,     ///< leaves its cell
  LiftOff   ///< a riding bead is let go by its plate
};

struct PairCollision {
  double time = 0.0;  ///< absolute
  std::uint32_t i = 0, j = 0;
  std::uint8_t species_i = 0, species_j = 0;
  double normal[3] = {0, 0, 0};  ///< unit vector from i to j
  double vi_before[3] = {0, 0, 0}, vj_before[3] = {0, 0, 0};
  double vi_after[3] = {0, 0, 0}, vj_after[3] = {0, 0, 0};
  double restitution = 0.0;      ///< ε used (1 when the TC model acted)
  bool tc_acted = false;
  /// A bead rode a plate, which took the vertical part of its impulse: the pair's
  /// horizontal energy ratio is then not the two-bead collision law's.
  bool held = false;
};

struct PlateImpact {
  double time = 0.0;  ///< absolute
  double phase = 0.0; ///< plate phase ωt in [0, 2π)
  std::uint32_t i = 0;
  std::uint8_t species = 0;
  core::Plate plate = core::Plate::Bottom;
  double v_before = 0.0, v_after = 0.0, plate_velocity = 0.0;
  bool tc_acted = false;
  bool starts_riding = false;
};

/// The revision of the trajectories the simulator computes: bumped by any change that alters
/// a run's events or states in any bit (a new event rule, reordered arithmetic, another random
/// stream). Finished runs are reused across builds only within one revision (the sweeps'
/// checkpoints carry it instead of the program's version); tests/edmd/trajectory_revision_test
/// pins a run's final state to it, so a change that moves trajectories fails there until
/// the revision is bumped.
inline constexpr std::uint32_t kTrajectoryRevision = 1;

class Simulation;

/// Output plugins subscribe to the event loop; each is called only for what it asks.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual bool wants_pairs() const { return false; }
  virtual bool wants_plates() const { return false; }
  virtual void on_pair(const PairCollision&) {}
  virtual void on_plate(const PlateImpact&) {}
  /// Absolute time of the next sample this observer wants (infinity: none).
  virtual double next_sample() const { return std::numeric_limits<double>::infinity(); }
  /// Called at next_sample() with the simulation synchronised (bead states at now).
  virtual void on_sample(const Simulation&) {}
  /// Checkpointing of the observer's accumulated data.
  virtual void save(std::ostream&) const {}
  virtual void load(std::istream&) {}
};

struct Counters {
  std::int64_t pair = 0, bottom = 0, top = 0, cell = 0, liftoff = 0, recheck = 0;
  std::int64_t stale = 0;     ///< popped events invalidated by a partner's collision
  std::int64_t tc_pair = 0, tc_plate = 0;  ///< TC model interventions
  std::int64_t ride_starts = 0;
  std::int64_t held_pair = 0;  ///< pair collisions with a bead riding a plate (held by it)
  std::int64_t contact_failures = 0;  ///< core solver gave up (should stay 0)
  std::int64_t crowded = 0;  ///< beads that entered a cell whose slots were full (a slower scan path)
  std::int64_t events() const noexcept { return pair + bottom + top + cell + liftoff + recheck + stale; }
  /// The sum over runs (every field: a new counter is summed without touching the callers).
  Counters& operator+=(const Counters& o) noexcept {
    pair += o.pair, bottom += o.bottom, top += o.top, cell += o.cell, liftoff += o.liftoff, recheck += o.recheck;
    stale += o.stale, tc_pair += o.tc_pair, tc_plate += o.tc_plate, ride_starts += o.ride_starts;
    held_pair += o.held_pair, contact_failures += o.contact_failures, crowded += o.crowded;
    return *this;
  }
  /// Collisions and impacts (what changes a velocity), the rate quoted in benchmarks.
  std::int64_t collisions() const noexcept { return pair + bottom + top; }
};
static_assert(sizeof(Counters) == 13 * sizeof(std::int64_t), "a new counter must be summed in operator+=");

struct InvariantReport {
  double max_overlap = 0.0;          ///< deepest bead-bead overlap (diameters)
  double max_plate_penetration = 0.0;
  std::int64_t overlaps = 0;         ///< pairs overlapping beyond the tolerance
  std::int64_t outside = 0;          ///< beads beyond a plate beyond the tolerance
  std::int64_t missed = 0;           ///< beads with a fresh pair or plate prediction earlier than the queue's next event
                                     ///< (but a pressed contact with a riding bead: its overlap is checked)
  bool ok() const noexcept { return overlaps == 0 && outside == 0 && missed == 0; }
  std::string report() const;
};

/// How run_until ended: at its time (Completed), at its time with contact-solver failures
/// in the run (Failed), or after its event budget, before its time (Paused: the clock at
/// the last event, beads not synchronised; calling again goes on exactly as if it had not
/// stopped, and says Failed at the end if failures happened).
enum class RunStatus : std::uint8_t { Completed, Failed, Paused };

/// A bead of a given initial configuration (time 0): position, velocity, species index.
struct InitialBead {
  double x = 0, y = 0, z = 0;
  double vx = 0, vy = 0, vz = 0;
  std::uint8_t species = 0;
};

class Simulation {
 public:
  /// Validates the parameters, places the beads (seeded, well mixed, no overlaps) and
  /// predicts every event.
  explicit Simulation(const SystemParams& params);
  /// Starts from the given configuration at t = 0 instead (ids in the given order). It
  /// must match params.counts species by species, lie inside the box (and between the
  /// plates at their t = 0 position, 0 <= z <= H), and hold no overlapping pair; else
  /// std::invalid_argument names the first bead at fault.
  Simulation(const SystemParams& params, const std::vector<InitialBead>& beads);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Subscribe an observer (not owned; must outlive the run).
  void add_observer(Observer* observer);

  /// Process events until the absolute time `until`; then all beads are synchronised there
  /// (unless Paused).
  /// At most `max_events` events are processed (then Paused; 0: no limit), so that callers
  /// can report progress or give up within a chunk whose events are many (an extreme drive).
  RunStatus run_until(double until, std::uint64_t max_events = std::numeric_limits<std::uint64_t>::max());

  /// Absolute simulation time.
  double time() const noexcept { return double(epoch_) * rebase_interval_ + now_; }
  /// The time to stamp on a sample scheduled at `scheduled`: that time itself when the clock
  /// is within a rounding of it (the clock is whole rebase intervals plus an offset, and a
  /// sample due a rounding after a run_until's end is taken at that end), else the clock.
  double sample_time(double scheduled) const noexcept;
  std::size_t size() const noexcept { return beads_.size(); }
  const SystemParams& params() const noexcept { return params_; }
  const Counters& counters() const noexcept { return counters_; }

  /// Bead state synchronised to now (position, velocity), id and species.
  struct BeadView {
    double x, y, z, vx, vy, vz;
    std::uint32_t id;
    std::uint8_t species;
    Motion motion;
  };
  BeadView bead(std::uint32_t i) const;

  /// Bring every bead's state to now and predict every event afresh. The run does this
  /// at each checkpoint time whether or not it writes, so that a resumed run repeats the
  /// uninterrupted one bit for bit.
  void synchronise();

  /// Overlaps, plate penetrations, and a full re-prediction compared with the queue.
  InvariantReport check_invariants(double tolerance = 1e-9) const;

  /// Binary checkpoint of the whole state, between any two events (load() rebuilds the queue).
  void save(std::ostream& out) const;
  /// Restore a checkpoint written by save() with the same parameters.
  void load(std::istream& in);

  /// Memory in use for beads, cells and the queue.
  std::size_t bytes() const noexcept;

  std::string report() const;

 private:
  /// A bead's pending events by kind; its queue key is the earliest of the three. Kept
  /// apart so that an event re-predicts only what it changed: a cell crossing keeps the
  /// plate prediction (the trajectory is the same) and scans only the newly adjacent cells.
  struct Pending {
    double pair;                  ///< bead-bead collision, or the Recheck of a riding horizon
    double cell;                  ///< cell crossing
    double wall;                  ///< plate impact or lift-off
    std::uint32_t partner;        ///< kNoPartner for a Recheck
    std::uint32_t partner_counter;
    std::uint8_t axis;
    std::int8_t direction;
    EventType wall_type;
    std::uint8_t unused;
  };
  static constexpr std::uint32_t kNoPartner = 0xffffffffu;

  void set_up();  // everything but the beads
  void place_beads();
  void adopt(const std::vector<InitialBead>& beads);
  void start_queue();  // queue and predictions for the placed beads, once the cells are built
  // f(i, j, distance) for every pair i < j in neighbouring cells (views: the beads at now).
  // (The inline members and this template are defined in edmd/src/simulation_internal.hpp.)
  template <class F>
  void for_each_near_pair(const std::vector<BeadView>& views, F&& f) const;
  void build_cells();
  void reorder();
  inline void advance(std::uint32_t i, double t) noexcept;  // free flight (or ride) of bead i to t
  inline void advance_copy(std::uint32_t i, Bead& b, double t) const noexcept;  // the same, on a copy
  inline Bead at_now(std::uint32_t i) const noexcept;
  double phase_at(double t) const noexcept { return omega_ * t; }

  // Predictions, from bead i's state `self` at now; they write into `p` only.
  void predict_pairs(std::uint32_t i, const Bead& self, Pending& p) const;
  // The contact time of bead i (state `self` at now, |v|_1 = speed) with bead j, as a scan
  // predicts it (`straight`: no bead rides); kNever for a riding pair with nothing before
  // `again`, when it is to be looked at again.
  inline double pair_time(std::uint32_t i, const Bead& self, double speed, std::uint32_t j, bool straight,
                          double& again) const;
  void scan_cell(std::uint32_t i, const Bead& self, int cell, Pending& p) const;
  void scan_cells(std::uint32_t i, const Bead& self, const int* cells, int count, Pending& p) const;
  // The earliest straight-line contact of bead `self` (state a) with the listed beads,
  // if earlier than `best`.
  void earliest_straight(const Bead& a, std::uint32_t self, const std::uint32_t* list, int count, double& best,
                         std::uint32_t& partner) const noexcept;
  void predict_cell(std::uint32_t i, const Bead& self, Pending& p) const;
  void predict_wall(std::uint32_t i, const Bead& self, Pending& p) const;
  double riding_pair_time(const Bead& self, std::uint32_t i, std::uint32_t j, double& again) const;
  // |a_i - a_j| for a flying bead (-g) and a riding one (the plate's, at most Γω²): the
  // bound riding_pair_time steps with, and so the closing speed a pressed pair can reach.
  double relative_acceleration_bound() const noexcept { return gravity_ + plates_.amplitude * omega_ * omega_; }
  void predict_all_of(std::uint32_t i);  // all three kinds, then schedule
  // Scans gather whole cells and evaluate the neighbours together unless a bead rides a
  // plate (pairs with it are not straight) or many beads wait in the grid's spill list.
  bool gathered_scans() const noexcept;
  // predict_all_of() for two beads that just collided, scanning the union's cells once:
  // `cells` and `table` from CellGrid::pair_union() (a collision does not change gathered_scans()).
  void predict_both(std::uint32_t i, std::uint32_t j, int* cells, int n_cells,
                    const std::vector<CellGrid::UnionCell>* table);
  inline void schedule(std::uint32_t i) noexcept;
  void predict_everything();

  void prefetch_bead(std::uint32_t i) const noexcept;  // start loading every array's entry of bead i
  void process(std::uint32_t i);
  void collide_pair(std::uint32_t i, std::uint32_t j);
  void impact_plate(std::uint32_t i, core::Plate plate);
  void cross_cell(std::uint32_t i);
  void lift_off(std::uint32_t i);
  void rebase();
  double next_sample_time() const;

  SystemParams params_;
  Geometry geometry_;
  double box_;
  double omega_ = 0.0;
  double gravity_ = 0.0;
  double rebase_interval_ = 1.0;
  std::int64_t epoch_ = 0;
  double now_ = 0.0;

  std::vector<Bead> beads_;
  std::vector<Pending> pending_;
  std::vector<std::uint32_t> counter_;
  std::vector<std::uint32_t> id_;
  std::vector<std::uint8_t> species_;
  std::vector<Motion> motion_;
  // The bead's previous collision was an impact on this plate (Flying: a bead, or none).
  // TC leaves an impact alone when the previous one was on the other plate: bounces across
  // a gap cannot collapse (each flight is at least the gap over the speed, and the speed
  // only shrinks), and made elastic they would never stop in a thin gap (H → 0).
  std::vector<Motion> last_plate_;
  std::int64_t riding_ = 0;        // beads riding a plate now
  std::vector<double> plate_eps_;  // per species
  std::vector<double> pair_eps_;   // species × species
  std::size_t n_species_ = 0;

  CellGrid grid_;
  Scheduler queue_;
  std::unique_ptr<core::ContactSolver> contact_;
  core::PlateMotion plates_;
  std::mt19937_64 rng_;
  mutable Counters counters_;
  std::uint64_t debug_events_ = 0;  // debug builds: events since the start, for invariant checks

  std::vector<Observer*> observers_, pair_observers_, plate_observers_;
};

}  // namespace syncseg::edmd
