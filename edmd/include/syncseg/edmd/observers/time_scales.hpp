#pragma once
// The paper's two time scales, measured per species (its criterion for PS to survive in a
// layer: τ1 < τ2).
//
// τ2, the mean free time between bead–bead collisions: a species' bead-time in the window
// [start, now] over the collisions its beads took part in (a collision of two beads of one
// species counts twice: once for each bead).
//
// τ1, the time a bead takes to get back on the period-1 orbit after a collision knocks it off.
// A plate impact is a *return* when it comes one period (within `lock_tolerance` periods)
// after the bead's last impact on that plate, with exactly one impact on the other plate
// between: the bead bounces between the plates once per period. A bead is locked after a
// return; an impact that is not one knocks it off, and the episode runs from its cause (its
// last collision, if one came after its previous impact; else that impact) to its next
// return. τ1 is the censored estimate (time in episodes, ended or still open at now) / (ended
// episodes). Collisions between locked beads are often gentle (they move alike): they count
// in τ2 but start no episode; `knocked_off` over `collisions` is the share that do.
// The linear rate from the multipliers cannot see the size of the kick, which grows with H
// through the collision angle; this measures the whole return.
//
// Plate impacts that end such a return count as locked whether or not a collision came before:
// their share, and the circular mean of their bottom-plate phases, say whether and where the
// species is in PS in the many-bead layer (the prediction's test without the prediction).
//
// The horizontal granular temperature of each species (mean of (vx² + vy²)/2 over its beads,
// sampled every `interval` from `start`) feeds the Enskog estimate of τ2 beside it.

#include <cstdint>
#include <istream>
#include <limits>
#include <ostream>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

struct TimeScaleOptions {
  double start = 0.0;             ///< collisions, recoveries and samples from this time on
  double interval = 1.0;          ///< time between temperature samples
  double lock_tolerance = 0.02;   ///< plate-to-plate return within this many periods of one period
  void validate() const;
};

/// One species' measured time scales in [start, now].
struct SpeciesTimeScales {
  std::int64_t beads = 0;
  std::int64_t collisions = 0;          ///< bead–bead collisions its beads took part in
  std::int64_t knocked_off = 0;         ///< episodes begun: a locked bead's impact that was not a return
  std::int64_t knocked_by_collision = 0;  ///< of which with a collision since the previous impact
  std::int64_t recoveries = 0;          ///< episodes ended by a return
  double recovering_time = 0.0;         ///< bead-time in episodes (ended, or open at now)
  double completed_time = 0.0;          ///< of which in ended ones
  double temperature = std::numeric_limits<double>::quiet_NaN();  ///< mean horizontal (vx² + vy²)/2
  std::int64_t temperature_samples = 0;
  double window = 0.0;                  ///< now - start
  /// Plate impacts, and of them those that end a return (one period after the last on that
  /// plate, one on the other between): the share of the species' bounces that are period-1.
  std::int64_t impacts = 0, locked_impacts = 0;
  /// Of the locked impacts on the bottom plate: their number and Σ cos, Σ sin of the plate phase.
  std::int64_t locked_bottom = 0;
  double phase_cos = 0.0, phase_sin = 0.0;
  /// Mean free time between collisions (infinity without any).
  double mean_free_time() const noexcept;
  /// The censored exponential estimate of the return time (infinity without an ended episode).
  double return_time() const noexcept;
  /// Episodes begun by a collision over the collisions (NaN without collisions).
  double knock_off_fraction() const noexcept;
  /// locked_impacts / impacts (NaN without impacts).
  double locked_fraction() const noexcept;
  /// Circular mean plate phase (in [0, 2π)) of the locked bottom impacts, and its spread
  /// 1 - R (0: all at one phase); NaN without any.
  double locked_phase() const noexcept;
  double locked_phase_spread() const noexcept;
};

/// The Enskog mean free time of species s in a two-dimensional mixture of disks of unit
/// diameter at number densities `density` (per unit area) and horizontal temperatures
/// `temperature` (per degree of freedom, unit mass), at total area fraction `area_fraction`
/// (Henderson's contact value g = (1 - 7φ/16) / (1 - φ)²): 1 / Σ_t 2 n_t g √(π (T_s + T_t) / 2).
double enskog_mean_free_time(std::size_t s, const std::vector<double>& density, const std::vector<double>& temperature,
                             double area_fraction);

class TimeScaleObserver : public Observer {
 public:
  TimeScaleObserver(const SystemParams& params, TimeScaleOptions options);
  bool wants_pairs() const override { return true; }
  bool wants_plates() const override { return true; }
  void on_pair(const PairCollision& c) override;
  void on_plate(const PlateImpact& p) override;
  double next_sample() const override { return next_; }
  void on_sample(const Simulation& sim) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  /// Each species' time scales over [start, now] (recoveries still open count up to now).
  std::vector<SpeciesTimeScales> species(double now) const;
  const TimeScaleOptions& options() const noexcept { return options_; }

 private:
  struct BeadTrack {
    double collided = -std::numeric_limits<double>::infinity();  ///< time of its last collision
    double last_impact[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    double episode_start = 0.0;              ///< of the episode under way
    std::int32_t other_impacts[2] = {0, 0};  ///< impacts on the other plate since the last on this one
    std::uint8_t locked = 0, in_episode = 0;
    std::uint8_t unused[6] = {0, 0, 0, 0, 0, 0};  // no padding: the checkpoint's bytes are all defined
  };
  TimeScaleOptions options_;
  double period_ = 1.0;
  double next_ = 0.0;
  std::vector<std::uint8_t> species_of_;  ///< by bead id
  std::vector<BeadTrack> tracks_;         ///< by bead id
  std::vector<SpeciesTimeScales> totals_;
  std::vector<double> temperature_sum_;
};

}  // namespace syncseg::edmd
