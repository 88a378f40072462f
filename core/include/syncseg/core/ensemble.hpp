#pragma once
// The dilute limit of the paper: K beads of one or more species, each an independent
// one-bead run with BounceEngine from a seeded, spread-out initial condition.
// No I/O: observers receive samples and events of the recorded window, and the
// subcommand decides what to write.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/circular.hpp"
#include "syncseg/core/params.hpp"

namespace syncseg::core {

struct SpeciesSpec {
  std::string name;
  double restitution = 0.5;  ///< bead–plate ε
  std::int64_t beads = 1;    ///< K for this species
};

struct EnsembleSpec {
  BeadPlateParams plates;  ///< drive, gap, gravity (its `restitution` is per species)
  BounceOptions engine;
  std::vector<SpeciesSpec> species;
  std::uint64_t seed = 1;
  /// Initial velocities are uniform in [-initial_speed, initial_speed].
  double initial_speed = 30.0;
  std::int64_t transient_periods = 0;  ///< simulated first, not recorded
  std::int64_t recorded_periods = 1;   ///< then simulated and recorded

  std::int64_t bead_count() const noexcept;
  std::int64_t total_periods() const noexcept { return transient_periods + recorded_periods; }
  BeadPlateParams params_of(std::size_t species) const;
  /// Throws ParameterError (core's validate for each species, then the counts).
  void validate() const;
};

struct InitialCondition {
  double z = 0.0;  ///< uniform across the gap at t = 0: (0, H)
  double v = 0.0;  ///< uniform in [-speed, speed]
};

/// `count` initial conditions from `seed` (std::mt19937_64 and core/random.hpp's uniforms:
/// the same with every standard library), drawn bead after bead as (z, v).
std::vector<InitialCondition> initial_conditions(std::uint64_t seed, std::int64_t count, double room, double speed);

struct BeadTag {
  std::int64_t index = 0;    ///< 0 .. K-1 over all species
  std::size_t species = 0;   ///< index into EnsembleSpec::species
};

class EnsembleObserver {
 public:
  virtual ~EnsembleObserver() = default;
  /// Altitude samples wanted per period (0: none): on_sample at t = k T / n, over the
  /// recorded window with both ends included.
  virtual std::int64_t samples_per_period() const { return 0; }
  virtual void on_sample(const BeadTag& /*bead*/, const Instant& /*t*/, double /*z*/) {}
  /// Every event at or after the start of the recorded window.
  virtual void on_event(const BeadTag& /*bead*/, const BounceEvent& /*event*/) {}
};

struct BeadResult {
  BeadTag tag;
  InitialCondition start;
  RunSummary summary;  ///< over the whole run, transient included
  BeadState final_state;
};

struct EnsembleResult {
  std::vector<BeadResult> beads;
  /// The first bead whose run failed (contact failure, event limit, stuck), or nullptr.
  /// Riding for ever is a physical outcome (Γω² <= g), not a failure.
  const BeadResult* first_failure() const noexcept;
};

/// Run every bead. `progress` (if set) is called with the bead-periods done so far.
EnsembleResult run_ensemble(const EnsembleSpec& spec, const std::vector<EnsembleObserver*>& observers,
                            const std::function<void(double bead_periods_done)>& progress = {});

/// Per species: impacts in the recorded window and the bottom-impact phases of the last
/// period (the "final phase spread"). Always cheap, so the summary always has it.
class SpeciesTally : public EnsembleObserver {
 public:
  explicit SpeciesTally(const EnsembleSpec& spec);
  void on_event(const BeadTag& bead, const BounceEvent& event) override;

  struct Tally {
    std::int64_t impacts = 0;  ///< recorded window, both plates
    CircularSum last_period_bottom;
  };
  const std::vector<Tally>& species() const noexcept { return tallies_; }

 private:
  std::int64_t last_cycle_;
  std::vector<Tally> tallies_;
};

/// Per recorded period and species: the circular spread of bottom-impact phases.
class PhaseSpreadByPeriod : public EnsembleObserver {
 public:
  explicit PhaseSpreadByPeriod(const EnsembleSpec& spec);
  void on_event(const BeadTag& bead, const BounceEvent& event) override;
  /// sums()[period * species_count + species], period counted from the window start.
  const std::vector<CircularSum>& sums() const noexcept { return sums_; }
  std::size_t species_count() const noexcept { return species_; }
  std::int64_t first_cycle() const noexcept { return first_cycle_; }

 private:
  std::int64_t first_cycle_;
  std::int64_t periods_;
  std::size_t species_;
  std::vector<CircularSum> sums_;
};

}  // namespace syncseg::core
