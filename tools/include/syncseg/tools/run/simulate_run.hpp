#pragma once
// What `syncseg simulate` carries through its runs (and its checkpoints): the observers,
// the record of every finished run, and the bookkeeping of the current one; and what it
// makes of them at the end (CSVs, figures, the summary lines).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {

struct RunRecord {
  std::uint64_t seed = 0;
  double time = 0.0;  ///< final time
  edmd::Counters counters;
  std::vector<edmd::Simulation::BeadView> final_state;  ///< sorted by id
};

struct SimulateState {
  // Observers: snapshots of the first run; collision angles and plate phases accumulated
  // over every run (one observer fed by each run in turn); segregation per run.
  std::unique_ptr<edmd::SnapshotObserver> snapshots;
  std::unique_ptr<edmd::CollisionAngleObserver> angles;
  std::unique_ptr<edmd::PlatePhaseObserver> phases;
  std::vector<std::unique_ptr<edmd::SegregationObserver>> segregation;

  std::vector<RunRecord> completed;
  std::uint32_t run = 0;               ///< the current run (0-based)
  std::uint64_t next_checkpoint = 1;   ///< the current run's next checkpoint is at this x interval
  std::uint64_t next_check = 1;        ///< its next invariant check, likewise
  std::int64_t checks_passed = 0;
  double max_overlap = 0.0, max_penetration = 0.0;
  double wall_before = 0.0;            ///< wall seconds spent before this process (resumed runs)

  /// The observers the scene asks for (segregation for runs 0..run).
  void make_observers(const SimulateScene& scene);
  /// The segregation observer of run `r`, made on first use.
  edmd::SegregationObserver* segregation_of(const SimulateScene& scene, std::uint32_t r);
};

/// Segregation over the runs: per sample time the mean and standard error over runs of
/// S, S_relabelled and L, the power-law fits, the verdicts and the pooled mobility.
struct SegregationAggregate {
  struct Point {
    double time = 0.0;
    double s = 0.0, s_error = 0.0, s_relabelled = 0.0, s_relabelled_error = 0.0;
    double length = 0.0, length_error = 0.0;
    int runs = 0;  ///< runs with a finite L at this time
  };
  std::vector<Point> points;
  std::vector<edmd::PowerLawFit> run_fits;
  std::vector<edmd::Verdict> verdicts;
  edmd::PowerLawFit mean_fit;              ///< of the mean L(t)
  double exponent_mean = 0.0, exponent_error = 0.0;  ///< over runs (error NaN for one run)
  int fitted_runs = 0;
  int segregated_runs = 0;
  bool segregated = false;                 ///< the majority verdict
  double ratio_mean = 0.0, ratio_error = 0.0, min_p = 1.0, max_p = 0.0, min_confidence = 0.0;
  std::vector<double> mobility_centres;
  std::vector<double> mobility[2], mobility_error[2];  ///< [0] early, [1] late
  std::vector<std::int64_t> mobility_samples[2];
};
SegregationAggregate aggregate_segregation(const SimulateScene& scene, const SimulateState& state);

/// Every CSV, XYZ and figure of the run, staged in `batch`. `gnuplot` empty: no figures.
void write_simulate_outputs(const SimulateScene& scene, const SimulateState& state, const Metadata& metadata,
                            OutputBatch& batch, const std::optional<std::filesystem::path>& gnuplot);

/// The observers' lines of the summary (indented, one finding each).
std::vector<std::string> observer_summary(const SimulateScene& scene, const SimulateState& state);

}  // namespace syncseg::tools
