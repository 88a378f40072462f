// `syncseg phase-diagram <scene> [--resume] [--jobs N]`: the paper's Fig. 7 by simulation.
// The many-bead bilayer (edmd::Simulation) is run at every point (f, Γ) of a grid, `runs`
// seeds each, for every bilayer of the grid's optional axes of area fraction and gap H, and each run's segregated/mixed verdict (edmd::SegregationObserver against
// random relabellings) is taken at its end. A point's verdict over its seeds is segregated,
// mixed or undecided (prediction.hpp's point_verdict). The verdicts are set against the
// predicted regions (ps::window_map, one per H) at four levels (stable, unique period-1,
// unique attractor, closed forms) by two rules (prediction.hpp): the strict rule (every species in PS: segregated,
// none: mixed, some: open) and the paper's (also segregated in the gray band, where some
// species are past their window's top and the others in PS). Outputs: phase_diagram.csv (a
// row per point), phase_diagram_runs.csv (a row per run), phase_diagram_history.csv (with
// verdict.history_interval) and, with [observe.figure], the verdicts drawn over the
// predicted regions (stars segregated, triangles mixed, circles undecided).
//
// The runs are independent: `--jobs` runs them on several threads, and the results do
// not depend on it (run k of every point uses seed system.seed + k). As runs finish the
// sweep's checkpoint is rewritten (atomically, at most every 2 s, and at the end); it
// holds the finished runs keyed by (f, Γ, φ, H, k), so `--resume` after a kill, or after the
// grid or the run count was changed, runs only what it does not hold. SIGTERM, SIGINT or
// SIGHUP abandon the runs under way, checkpoint the finished ones and exit 75.
//
// Beyond one machine (jobs/distributed.hpp): under `mpirun -n N` rank 0 hands the runs to
// ranks 1..N-1 (longest expected first), collects their results and alone writes the
// checkpoint and the outputs; `--shard k/n` runs one share of the grid into
// <output.dir>/shard-k-of-n/shard.bin, and `phase-diagram merge` joins the shards into the
// outputs of a one-process sweep. The rows are the same whichever way the runs were done.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/observers/time_scales.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/signals.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/commands/phase_diagram/cost_model.hpp"
#include "syncseg/tools/commands/phase_diagram/prediction.hpp"
#include "syncseg/tools/figures/regions.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/jobs/distributed.hpp"
#include "syncseg/tools/jobs/jobs.hpp"
#include "syncseg/tools/run/checkpoint.hpp"
#include "syncseg/tools/run/folder_lock.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"
#include "syncseg/tools/observers/segregation.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
using core::kNaN;
const std::vector<std::string> kOutputs = {"figure"};
constexpr double kMaxGridValues = 10000;  // per axis: more is a typo (each point is a simulation)
// The checkpoint's own format (inside write_checkpoint_file's frame).
constexpr std::uint32_t kSweepCheckpointFormat = 2;  // 2: history, time scales, grid axes, program
// Relative distance below t_end within which a chunk's end is t_end (a few ulps, far less
// than any chunk: at most 10^6 invariant checks or 50 ticks per run).
constexpr double kEndSnap = 1e-12;
// Runs in one sweep: more is a typo (points x runs, each a simulation).
constexpr double kMaxSweepRuns = 1e6;
// Seconds between checkpoint writes: each holds every finished run, so writing after every
// run would cost O(runs^2) for a long sweep of short runs.
constexpr double kCheckpointSeconds = 2.0;
// A shard's runs: <output.dir>/shard-k-of-n/ (a folder each, so shards may run at once).
constexpr const char* kShardFile = "shard.bin";

// The paper's Fig. 7 axes, coarsely: f from 20 to 100, Γ from 0.05 to 0.3.
const std::vector<double> kDefaultFrequencies = {20, 30, 50, 70, 100};
const std::vector<double> kDefaultAmplitudes = {0.05, 0.1, 0.15, 0.2, 0.25, 0.3};

std::shared_ptr<const TableSpec> phase_diagram_schema(const std::vector<std::string>& species) {
  TableSpec root = *simulate_scene_schema(species, SceneFlavour::PhaseDiagram, {verdict_table()});
  TableSpec grid = table_spec(
      "grid", "the points (f, Gamma) simulated: every frequency with every amplitude",
      {
          number_list_key("frequencies", kDefaultFrequencies, Range::greater_than(0), "1/time unit",
                          "plate frequencies f (sorted, duplicates dropped)"),
          number_list_key("amplitudes", kDefaultAmplitudes, Range::at_least(0), "bead diameters",
                          "plate amplitudes Gamma (sorted, duplicates dropped)"),
          number_list_key("area_fractions", {}, Range::open(0, 1), "",
                          "bead area fractions phi (unset: the system's own): beads = round(phi 4 L^2 / pi), shared "
                          "among the species as system.beads is; the axis holds the area fraction of the rounded "
                          "count (sorted, duplicates dropped)"),
          number_list_key("gaps", {}, Range::greater_than(0), "bead diameters",
                          "gaps H (unset: system.H), each as system.H; the prediction is searched at each "
                          "(sorted, duplicates dropped)"),
      });
  TableSpec time_scales = table_spec(
      "time_scales",
      "measure the paper's two time scales in every run (edmd::TimeScaleObserver), per species: tau2, the mean free "
      "time between bead-bead collisions (and its Enskog estimate from the measured horizontal temperature), and "
      "tau1, the time a bead takes to get back on the period-1 orbit after a collision",
      {
          number_key("from", 0.5, Range::from_below(0, 1), "",
                     "measure over [from x t_end, t_end] (the layer's state, not its start)"),
          integer_key("samples", 20, Range::between(1, 100000), "", "temperature samples in that window"),
          number_key("lock_tolerance", edmd::TimeScaleOptions{}.lock_tolerance, Range::open(0, 0.5),
                     "periods",
                     "a bead is back on its orbit when it hits a plate twice, one period apart within this, with one "
                     "impact on the other plate between"),
      },
      true);
  TableSpec window = ps_window_table();
  window.help = "the predicted regions' window search (ps::WindowOptions), per species at each frequency";
  TableSpec figure = table_spec("figure",
                                "a PNG like the paper's Fig. 7: the verdicts (stars segregated, triangles mixed, "
                                "circles undecided) over the predicted PS regions in the Gamma-f plane",
                                figure_keys(1100, 800), true);
  figure.keys.push_back(integer_key("gamma_grid", 240, Range::between(10, 10000), "",
                                    "unused since the shading became polygons between the window ends (accepted for older scenes)"));
  figure.keys.push_back(number_key("gamma_max", 0.0, Range::at_least(0), "bead diameters",
                                   "top of the Gamma axis; 0 for 1.15 x the largest amplitude simulated"));
  figure.keys.push_back(integer_key("frequencies", 30, Range::between(2, 10000), "",
                                    "frequencies (log-spaced over the grid's, and the grid's own) of the shading"));
  for (auto& t : root.tables) {
    if (t.name == "observe") t.tables.push_back(figure);
    if (t.name == "run")
      t.keys.push_back(number_key("early_stop_hold", 0.0, Range::at_least(0), "time units",
                                  "0: every run goes to t_end; > 0: a run ends once its verdict (sampled every "
                                  "verdict.history_interval) has held this long"));
  }
  // [grid] and [window] before [observe], [output].
  auto at = std::find_if(root.tables.begin(), root.tables.end(), [](const TableSpec& t) { return t.name == "verdict"; });
  at = root.tables.insert(at + 1, grid);
  at = root.tables.insert(at + 1, time_scales);
  at = root.tables.insert(at + 1, window);
  // Off by default: seconds a species x frequency, where a sweep's other prediction is ~1 s.
  TableSpec attractor = ps_attractor_table(false);
  attractor.help = "the unique-attractor level of the prediction, per species at each grid frequency and gap "
                   "(ps::unique_attractor_window, as `syncseg window`): " + attractor.help;
  root.tables.insert(at + 1, attractor);
  return std::make_shared<const TableSpec>(std::move(root));
}

struct PhaseFlags {
  std::string scene;
  bool resume = false, no_figures = false, quiet = false, scene_keys = false;
  std::int64_t jobs = 0;
  std::string shard;                ///< --shard k/n ("": the whole grid)
  std::vector<std::string> shards;  ///< merge: shard files or folders
  std::vector<std::string> observe;
  SceneFlags keys;  ///< the flags that set scene keys
};

// ---- the sweep's tasks and their results -----------------------------------------------

// A run's key: (f, Γ, area fraction, H, run).
using RunKey = std::tuple<double, double, double, double, std::uint32_t>;

// The area fraction of a bilayer's beads, N π / 4 / L² (the runs' records hold it so: a
// grid's default axis value must be this, bit for bit, to find the records of a checkpoint).
double area_fraction_of(const edmd::SystemParams& p) {
  return double(p.total()) * std::numbers::pi / 4.0 / (p.box * p.box);
}

struct Task {
  double frequency = 0.0, amplitude = 0.0;
  double area_fraction = 0.0, room = 0.0;  ///< the bilayer (a Slice of the grid)
  std::uint32_t run = 0;  ///< 0-based; seed = system.seed + run
  RunKey key() const { return {frequency, amplitude, area_fraction, room, run}; }
};

// A task as sent to an MPI rank.
std::string task_payload(const Task& t) {
  BinaryWriter w;
  w.put(t.frequency);
  w.put(t.amplitude);
  w.put(t.area_fraction);
  w.put(t.room);
  w.put(t.run);
  return w.take();
}

Task task_of(const std::string& payload) {
  BinaryReader in(payload);
  Task t;
  t.frequency = in.get<double>();
  t.amplitude = in.get<double>();
  t.area_fraction = in.get<double>();
  t.room = in.get<double>();
  t.run = in.get<std::uint32_t>();
  if (!in.done()) throw std::runtime_error("MPI: a corrupt task");
  return t;
}

// A run's expected cost, to hand out the long runs first (only the order depends on it):
// cost_model.hpp's, in proportion to the beads (relative to the scene's, so a grid without an
// area-fraction axis has the costs, and so the order and the shards, it had before the axis).
double expected_cost(const Task& t, const edmd::SystemParams& system) {
  const double beads = t.area_fraction / area_fraction_of(system);
  return expected_run_cost(t.frequency, t.amplitude, system.gravity) * beads;
}

struct RunResult {
  double frequency = 0.0, amplitude = 0.0;
  std::uint32_t run = 0;
  std::uint64_t seed = 0;
  double time = 0.0;  ///< the run's end
  double verdict_time = kNaN;  ///< of the sample the verdict is taken from (t_end)
  double statistic = kNaN, relabelled_mean = kNaN, length = kNaN;
  edmd::Verdict verdict;
  std::int64_t events = 0, collisions = 0, tc_interventions = 0, checks_passed = 0;
  double max_overlap = 0.0, max_penetration = 0.0;
  double wall_seconds = 0.0;
  double area_fraction = kNaN, room = kNaN;  ///< the run's bilayer (the grid's axes beyond f and Γ)
  std::string program;                       ///< the build that ran it
  bool stopped_early = false;                ///< by run.early_stop_hold, at `time` < t_end
  /// The verdict at every sample (verdict.history_interval), the last at `verdict_time`.
  std::vector<double> history_time, history_ratio;
  std::vector<std::uint8_t> history_segregated;
  std::vector<edmd::SpeciesTimeScales> time_scales;  ///< per species, with [time_scales]
  /// By the record's own bilayer: the runs of a checkpoint written before the grid had these
  /// axes are found at the grid's default ones (the system's own).
  RunKey key() const { return {frequency, amplitude, area_fraction, room, run}; }
};

void put_result(BinaryWriter& w, const RunResult& r) {
  w.put(r.frequency);
  w.put(r.amplitude);
  w.put(r.run);
  w.put(r.seed);
  w.put(r.time);
  w.put(r.verdict_time);
  w.put(r.statistic);
  w.put(r.relabelled_mean);
  w.put(r.length);
  w.put(std::uint8_t(r.verdict.segregated));
  w.put(r.verdict.ratio);
  w.put(r.verdict.p_value);
  w.put(r.verdict.confidence);
  w.put(r.events);
  w.put(r.collisions);
  w.put(r.tc_interventions);
  w.put(r.checks_passed);
  w.put(r.max_overlap);
  w.put(r.max_penetration);
  w.put(r.wall_seconds);
  w.put(r.area_fraction);
  w.put(r.room);
  w.put_string(r.program);
  w.put(std::uint8_t(r.stopped_early));
  w.put_vector(r.history_time);
  w.put_vector(r.history_ratio);
  w.put_vector(r.history_segregated);
  w.put_vector(r.time_scales);
}

RunResult get_result(BinaryReader& in) {
  RunResult r;
  r.frequency = in.get<double>();
  r.amplitude = in.get<double>();
  r.run = in.get<std::uint32_t>();
  r.seed = in.get<std::uint64_t>();
  r.time = in.get<double>();
  r.verdict_time = in.get<double>();
  r.statistic = in.get<double>();
  r.relabelled_mean = in.get<double>();
  r.length = in.get<double>();
  r.verdict.segregated = in.get<std::uint8_t>() != 0;
  r.verdict.ratio = in.get<double>();
  r.verdict.p_value = in.get<double>();
  r.verdict.confidence = in.get<double>();
  r.events = in.get<std::int64_t>();
  r.collisions = in.get<std::int64_t>();
  r.tc_interventions = in.get<std::int64_t>();
  r.checks_passed = in.get<std::int64_t>();
  r.max_overlap = in.get<double>();
  r.max_penetration = in.get<double>();
  r.wall_seconds = in.get<double>();
  r.area_fraction = in.get<double>();
  r.room = in.get<double>();
  r.program = in.get_string();
  r.stopped_early = in.get<std::uint8_t>() != 0;
  in.get_vector(r.history_time);
  in.get_vector(r.history_ratio);
  in.get_vector(r.history_segregated);
  if (r.history_ratio.size() != r.history_time.size() || r.history_segregated.size() != r.history_time.size())
    throw std::runtime_error("corrupt verdict history");
  in.get_vector(r.time_scales);
  return r;
}

// What a finished run depends on besides (f, Γ, k): the program's version and every value
// that shapes a run (the grid, the run count, outputs and the prediction's search excluded).
std::string run_fingerprint(const SimulateScene& scene) {
  // The trajectories' revision, not the program's version: a build whose runs move in no bit
  // (edmd::kTrajectoryRevision, pinned by a test) may go on with another's runs, each run
  // keeping the version that ran it (the runs CSV's `program` column).
  std::string out = fmt::format("edmd.trajectory_revision = {}\n", edmd::kTrajectoryRevision);
  for (const auto& line : split(scene.fingerprint, '\n')) {
    if (line.empty()) continue;
    const std::string key = line.substr(0, line.find(" = "));
    if (key.rfind("grid.", 0) == 0 || key.rfind("window.", 0) == 0 || key.rfind("attractor.", 0) == 0 ||
        key.rfind("observe.", 0) == 0 || key == "run.runs")
      continue;
    out += line + "\n";
  }
  return out;
}

using Results = std::map<RunKey, RunResult>;

std::string checkpoint_payload(const std::string& fingerprint, const Results& results) {
  BinaryWriter w;
  w.put(kSweepCheckpointFormat);
  w.put_string(fingerprint);
  w.put(std::uint64_t(results.size()));
  for (const auto& [key, r] : results) put_result(w, r);
  return w.take();
}

// `what_now`: the advice when refused (resuming: start afresh; merging: other shards).
Results restore(const std::string& fingerprint, const std::string& payload, const fs::path& path,
                const std::string& what_now = "refusing to resume: run without --resume to start afresh") {
  BinaryReader in(payload);
  try {
    if (in.get<std::uint32_t>() != kSweepCheckpointFormat) throw std::runtime_error("not a phase-diagram checkpoint");
    const std::string saved = in.get_string();
    if (saved != fingerprint)
      throw InputError(fmt::format("{}: the checkpoint was written for other runs ({}); {}", path.string(),
                                   fingerprint_difference(saved, fingerprint), what_now));
    const auto n = in.get<std::uint64_t>();
    if (n > (std::uint64_t(1) << 32)) throw std::runtime_error("corrupt run count");
    Results results;
    for (std::uint64_t k = 0; k < n; ++k) {
      RunResult r = get_result(in);
      results.emplace(r.key(), r);
    }
    if (!in.done()) throw std::runtime_error("trailing data");
    return results;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(
        fmt::format("{}: not a usable phase-diagram checkpoint ({}); {}", path.string(), e.what(),
                    what_now.substr(what_now.find(": ") + 2)));
  }
}

// One run of one point: the scene's bilayer at (f, Γ), seed system.seed + k, to t_end,
// invariant checks on the scene's grid and at the end; `advance` is told the simulated
// time done since its last call (for the progress line); nothing when `stopping` was raised
// before the end (abandoned). Pure of I/O: safe on any thread.
// What every run of a sweep shares besides its bilayer.
// A bilayer of the grid: an area fraction and a gap (the axes beyond f and Γ).
struct Slice {
  double area_fraction = 0.0, room = 0.0;
  std::size_t gap = 0;  ///< its H's index in Sweep::gaps (and its window map's)
  edmd::SystemParams system;  ///< the scene's bilayer with these beads and this H
};

const Slice& slice_of(const std::vector<Slice>& slices, double area_fraction, double room) {
  for (const auto& s : slices)
    if (s.area_fraction == area_fraction && s.room == room) return s;
  throw std::logic_error(fmt::format("phase-diagram: no bilayer of the grid at area fraction {}, H = {}",
                                     format_number(area_fraction), format_number(room)));
}

struct RunSetup {
  const SimulateScene& scene;
  const std::vector<Slice>& slices;
  const edmd::SegregationOptions& verdict;
  std::optional<edmd::TimeScaleOptions> time_scales;  ///< [time_scales]: measured when set
  double early_stop_hold = 0.0;                       ///< run.early_stop_hold (0: off)
};

// Of the verdict samples, the earliest from which the verdict has not changed (the index).
std::size_t verdict_held_since(const std::vector<edmd::SegregationSample>& samples, double threshold) {
  std::size_t since = samples.size();
  while (since > 0 && edmd::is_segregated(samples[since - 1], threshold) == edmd::is_segregated(samples.back(), threshold))
    --since;
  return since;
}

std::optional<RunResult> run_task(const RunSetup& setup, const Task& task, const std::function<void(double)>& advance,
                                  const JobContext& stopping) {
  const SimulateScene& scene = setup.scene;
  const auto t0 = Clock::now();
  edmd::SystemParams p = slice_of(setup.slices, task.area_fraction, task.room).system;
  p.drive.amplitude = task.amplitude;
  p.drive.frequency = task.frequency;
  p.seed += task.run;
  edmd::Simulation sim(p);
  edmd::SegregationObserver seg(p, setup.verdict);
  sim.add_observer(&seg);
  std::optional<edmd::TimeScaleObserver> time_scales;
  if (setup.time_scales) sim.add_observer(&time_scales.emplace(p, *setup.time_scales));
  RunResult r;
  r.frequency = task.frequency;
  r.amplitude = task.amplitude;
  r.run = task.run;
  r.seed = p.seed;
  r.area_fraction = area_fraction_of(p);
  r.room = p.room;
  r.program = program_version();
  const auto where = [&] {
    const std::string bilayer = setup.slices.size() > 1 ? fmt::format(", φ = {}, H = {}", format_number(task.area_fraction),
                                                                       format_number(task.room))
                                                        : "";
    return fmt::format("f = {}, Γ = {}{}, run {} (seed {})", format_number(task.frequency),
                       format_number(task.amplitude), bilayer, task.run + 1, p.seed);
  };
  auto check = [&] {
    const edmd::InvariantReport report = sim.check_invariants(scene.invariant_tolerance);
    r.max_overlap = std::max(r.max_overlap, report.max_overlap);
    r.max_penetration = std::max(r.max_penetration, report.max_plate_penetration);
    if (!report.ok())
      throw RunError(fmt::format("invariant check failed at {}, t = {} (tolerance {}): {}", where(),
                                 format_number(sim.time()), format_number(scene.invariant_tolerance), report.report()));
    ++r.checks_passed;
  };
  // Chunks end at invariant checks and progress ticks, each on a fixed grid of simulated
  // time (indices advanced, not times: run_until(t) may end a rounding below t).
  const double tick = scene.t_end / 50.0;
  std::uint64_t next_check = 1, next_tick = 1;
  double reported = 0.0;
  bool checked_at_end = false;
  while (sim.time() < scene.t_end && !stopping.stopping()) {
    // A grid time within a rounding of t_end is t_end: the verdict's sample must fall in the
    // last chunk, at t_end itself (k * (t_end / n) can come out an ulp short of it).
    const auto on_grid = [&](double t) { return t >= scene.t_end * (1.0 - kEndSnap) ? scene.t_end : t; };
    const double t_check = on_grid(double(next_check) * scene.invariant_interval);
    const double t_tick = on_grid(double(next_tick) * tick);
    // With an early stop, every verdict sample ends a chunk (the stop falls on one).
    const double t_sample = setup.early_stop_hold > 0.0 ? std::min(seg.next_sample(), scene.t_end) : scene.t_end;
    const double target = std::min({scene.t_end, t_check, t_tick, t_sample});
    edmd::RunStatus status;
    while ((status = sim.run_until(target, kEventsBetweenProgress)) == edmd::RunStatus::Paused) {
      if (stopping.stopping()) return std::nullopt;  // abandoned mid-chunk
      advance(sim.time() - reported);
      reported = sim.time();
    }
    if (status != edmd::RunStatus::Completed)
      throw RunError(fmt::format("{} stopped at t = {}: {}", where(), format_number(sim.time()), sim.report()));
    if (target == t_check) {
      ++next_check;
      check();
      checked_at_end = target >= scene.t_end;
    }
    if (target == t_tick) ++next_tick;
    advance(target - reported);
    reported = target;
    if (target >= scene.t_end) break;
    if (setup.early_stop_hold > 0.0 && !seg.samples().empty()) {
      const auto& samples = seg.samples();
      const std::size_t since = verdict_held_since(samples, setup.verdict.threshold);
      // Held "this long" up to the samples' rounding (0.6 - 0.2 is an ulp short of 0.4).
      if (samples.back().time - samples[since].time >= setup.early_stop_hold - kEndSnap * scene.t_end) {
        r.stopped_early = true;
        advance(scene.t_end - reported);  // the progress line counts the time not run as done
        break;
      }
    }
  }
  if (sim.time() < scene.t_end && !r.stopped_early && stopping.stopping()) return std::nullopt;  // abandoned
  if (!checked_at_end) check();
  if (sim.counters().contact_failures > 0)
    throw RunError(fmt::format("{}: {} contact-solver failures", where(), sim.counters().contact_failures));
  r.time = sim.time();
  if (seg.samples().empty() || (!r.stopped_early && seg.samples().back().time != scene.t_end))
    throw RunError(fmt::format("{}: internal error: no segregation sample at t_end = {}", where(),
                               format_number(scene.t_end)));
  {
    const auto& last = seg.samples().back();
    r.verdict_time = last.time;
    r.statistic = last.statistic;
    r.relabelled_mean = last.relabelled_mean;
    r.length = last.length;
  }
  r.verdict = seg.verdict();
  for (const auto& s : seg.samples()) {
    r.history_time.push_back(s.time);
    r.history_ratio.push_back(s.relabelled_mean > 0.0 ? s.statistic / s.relabelled_mean : 0.0);
    r.history_segregated.push_back(edmd::is_segregated(s, setup.verdict.threshold) ? 1 : 0);
  }
  if (time_scales) r.time_scales = time_scales->species(sim.time());
  const edmd::Counters& c = sim.counters();
  r.events = c.events();
  r.collisions = c.collisions();
  r.tc_interventions = c.tc_pair + c.tc_plate;
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

// ---- points: runs pooled, against the prediction -----------------------------------------

// The region in words and as a CSV code, with the species' names.
std::string region_text(ps::Region r, const std::vector<std::string>& species) {
  const bool two = species.size() == 2;
  switch (r) {
    case ps::Region::AllPS: return two ? fmt::format("{} and {} in PS", species[0], species[1]) : "all species in PS";
    case ps::Region::FirstOnly: return fmt::format("only {} in PS", species[0]);
    case ps::Region::OtherOnly: return two ? fmt::format("only {} in PS", species[1]) : "only other species in PS";
    case ps::Region::None: return "none in PS";
  }
  return "?";
}

std::string region_code(ps::Region r, const std::vector<std::string>& species) {
  switch (r) {
    case ps::Region::AllPS: return "all";
    case ps::Region::FirstOnly: return "only_" + species[0];
    case ps::Region::OtherOnly: return species.size() == 2 ? "only_" + species[1] : "others_only";
    case ps::Region::None: return "none";
  }
  return "?";
}

// A point's prediction at one level.
struct LevelPrediction {
  bool computed = true;  ///< false: the attractor level with [attractor] enabled = false
  ps::Region region = ps::Region::None;
  Expected paper = Expected::Mixed, strict = Expected::Open;
  double boundary_distance = core::kInf;  ///< in Γ, to the nearest window end of any species
};

// A species' two time scales at a point: τ1 from the multipliers and as measured, τ2 as
// measured and Enskog's (means over the runs; NaN without [time_scales]).
struct SpeciesTimes {
  double tau1_orbit = kNaN, tau1_measured = kNaN, tau2_measured = kNaN, tau2_enskog = kNaN;
};

// Points closer than this in Γ to a predicted boundary (of that level) are counted apart in
// the agreement table: the map's own boundary error is ~1e-6, so nearness here is about the
// simulation (finite layers, noise, a window end seen through collisions), a tenth of the
// paper's window widths (~0.1 in Γ).
constexpr double kNearBoundary = 0.01;

struct Point {
  double frequency = 0.0, amplitude = 0.0, accel_over_g = 0.0;
  double area_fraction = 0.0, room = 0.0;  ///< the bilayer (Slice)
  std::vector<const RunResult*> runs;
  int segregated_runs = 0;
  double ratio_mean = 0.0, ratio_error = kNaN, p_min = 1.0, p_max = 0.0;
  SeedInterval ratio;                       ///< S/S_relabelled over the runs, 95% Student t
  PointVerdict decided = PointVerdict::Undecided;
  double held_since = kNaN;                 ///< the latest of the runs' history_held_since
  std::array<LevelPrediction, std::size(kPredictionLevels)> levels;  ///< by PredictionLevel
  std::vector<SpeciesTimes> times;          ///< per species
  ps::Region region = ps::Region::None;     ///< unique period-1 level
  const LevelPrediction& at(PredictionLevel l) const { return levels[std::size_t(l)]; }
  std::string verdict() const { return verdict_text(decided); }
  Expected expected() const { return at(PredictionLevel::UniquePeriod1).strict; }
  /// The strict rule at the unique period-1 level: "yes", "no", or "" where open or undecided.
  std::string agrees() const { return agreement(expected(), decided); }
};

// The Enskog mean free time of each species in a run, from its measured temperatures.
std::vector<double> enskog_free_times(const RunResult& r, const edmd::SystemParams& system) {
  std::vector<double> density, temperature, out;
  for (std::size_t s = 0; s < r.time_scales.size(); ++s) {
    density.push_back(double(r.time_scales[s].beads) / (system.box * system.box));
    temperature.push_back(r.time_scales[s].temperature);
  }
  for (std::size_t s = 0; s < r.time_scales.size(); ++s)
    out.push_back(edmd::enskog_mean_free_time(s, density, temperature, r.area_fraction));
  return out;
}

// The prediction at one gap H: the window map (at the grid's frequencies and the figure's)
// and, at the grid's frequencies, each species' unique-attractor level.
struct GapPrediction {
  double room = 0.0;
  ps::WindowMap map;
  std::map<double, std::vector<ps::AttractorWindow>> attractor;  ///< by grid frequency; empty when off
  int basin_checks = 0;
};
using Prediction = std::vector<GapPrediction>;  // by Sweep::gaps

// What make_points needs of the sweep besides the runs.
struct PointInputs {
  const Prediction& prediction;              ///< by Slice::gap
  const std::vector<Slice>& slices;
  const ps::OrbitParams& base;               ///< the prediction's physics (room set per slice)
  const std::vector<ps::SpeciesSpec>& spec;  ///< per species
  const edmd::SystemParams& system;
  double threshold = 2.0;                    ///< verdict.threshold
};

// The points of every slice (in Sweep::slices' order), f, then Γ.
std::vector<Point> make_points(const std::vector<double>& frequencies, const std::vector<double>& amplitudes,
                               int runs, const Results& results, const PointInputs& in) {
  std::vector<Point> points;
  const std::size_t species = in.spec.size();
  for (const Slice& slice : in.slices)
  for (const double f : frequencies) {
    const GapPrediction& gp = in.prediction.at(slice.gap);
    const auto mp =
        std::find_if(gp.map.points.begin(), gp.map.points.end(), [&](const auto& m) { return m.axis_value == f; });
    if (mp == gp.map.points.end()) throw std::logic_error("phase-diagram: no window map point at a grid frequency");
    const auto attractor = gp.attractor.find(f);
    for (const double a : amplitudes) {
      Point pt;
      pt.frequency = f;
      pt.amplitude = a;
      pt.area_fraction = slice.area_fraction;
      pt.room = slice.room;
      const double omega = 2.0 * std::numbers::pi * f;
      pt.accel_over_g = in.system.gravity > 0.0 ? a * omega * omega / in.system.gravity
                                                : std::numeric_limits<double>::infinity();
      for (int k = 0; k < runs; ++k)
        pt.runs.push_back(&results.at({f, a, slice.area_fraction, slice.room, std::uint32_t(k)}));
      double sum = 0.0, sum2 = 0.0;
      std::vector<double> ratios;
      std::vector<bool> segregated;
      for (const auto* r : pt.runs) {
        pt.segregated_runs += r->verdict.segregated ? 1 : 0;
        sum += r->verdict.ratio;
        sum2 += r->verdict.ratio * r->verdict.ratio;
        pt.p_min = std::min(pt.p_min, r->verdict.p_value);
        pt.p_max = std::max(pt.p_max, r->verdict.p_value);
        ratios.push_back(r->verdict.ratio);
        segregated.push_back(r->verdict.segregated);
      }
      const double n = double(runs);
      pt.ratio_mean = sum / n;
      if (runs > 1) pt.ratio_error = std::sqrt(std::max(0.0, (sum2 - n * pt.ratio_mean * pt.ratio_mean) / (n - 1)) / n);
      pt.ratio = seed_interval(ratios);
      pt.decided = point_verdict(segregated, pt.ratio, in.threshold);
      pt.held_since = 0.0;
      for (const auto* r : pt.runs)
        pt.held_since = std::max(pt.held_since, history_held_since(r->history_time, r->history_segregated));
      if (pt.runs.front()->history_time.empty()) pt.held_since = kNaN;
      for (const PredictionLevel level : kPredictionLevels) {
        LevelPrediction& lp = pt.levels[std::size_t(level)];
        std::vector<GammaIntervals> intervals;
        if (level == PredictionLevel::Attractor) {
          lp.computed = attractor != gp.attractor.end();
          if (!lp.computed) continue;
          for (const auto& w : attractor->second) intervals.push_back(attractor_intervals(w));
        } else {
          for (const auto& w : mp->species) intervals.push_back(level_intervals(w, level));
        }
        std::vector<Standing> standings;
        for (const auto& iv : intervals) standings.push_back(standing_in(iv, a));
        lp.region = region_of(standings);
        lp.paper = paper_rule(standings);
        lp.strict = strict_rule(standings);
        lp.boundary_distance = boundary_distance_of(intervals, a);
      }
      pt.region = pt.at(PredictionLevel::UniquePeriod1).region;
      // τ1 by the multipliers of the stable period-1 orbit at (f, Γ), per species (none at Γ = 0).
      pt.times.resize(species);
      for (std::size_t s = 0; s < species; ++s) {
        ps::OrbitParams op = in.base;
        op.room = slice.room;
        op.restitution = in.spec[s].restitution;
        op.frequency = f;
        pt.times[s].tau1_orbit = a > 0.0 ? multiplier_tau1(ps::all_orbits(op, a)) : core::kInf;
      }
      if (!pt.runs.front()->time_scales.empty()) {
        for (std::size_t s = 0; s < species; ++s) {
          SpeciesTimes& t = pt.times[s];
          t.tau1_measured = t.tau2_measured = t.tau2_enskog = 0.0;
          for (const auto* r : pt.runs) {
            const std::vector<double> enskog = enskog_free_times(*r, slice.system);
            t.tau1_measured += r->time_scales.at(s).return_time() / n;
            t.tau2_measured += r->time_scales.at(s).mean_free_time() / n;
            t.tau2_enskog += enskog.at(s) / n;
          }
        }
      }
      points.push_back(pt);
    }
  }
  return points;
}

// ---- outputs -------------------------------------------------------------------------

// A row whose width is known only at run time (per-species columns), field by field.
struct RowFields {
  std::vector<std::string> fields;
  void put(double v) { fields.push_back(csv_field(v)); }
  void put(std::int64_t v) { fields.push_back(std::to_string(v)); }
  void put(const std::string& v) { fields.push_back(csv_field(v)); }
  template <class... T>
  void add(const T&... values) {
    (put(values), ...);
  }
};

// The columns of each prediction level (suffixed with its level_code).
constexpr const char* kLevelColumns[] = {"region_", "paper_", "strict_", "agrees_paper_", "agrees_strict_",
                                         "boundary_distance_"};

void write_points_csv(const fs::path& path, Metadata metadata, const std::vector<Point>& points,
                      const std::vector<std::string>& species, double threshold) {
  metadata.push_back(
      {"columns",
       fmt::format(
           "f, gamma: the point; area_fraction, H: its bilayer (grid.area_fractions, grid.gaps); gamma_omega2_over_g: peak plate acceleration over g; runs; segregated_runs: runs whose "
           "verdict is segregated; verdict: segregated or mixed where every run says so and (two or more runs) the 95% "
           "Student-t interval of S/S_relabelled over the runs, [ratio_ci_low, ratio_ci_high], lies wholly on that side "
           "of verdict.threshold = {}; undecided where the runs disagree or that interval holds the threshold; "
           "ratio_mean, ratio_error: S/S_relabelled over the runs (standard error, nan for one run); p_min, p_max: the "
           "runs' p-values against random relabellings; held_since: the latest, over the runs, of the time from which "
           "the run's verdict history (verdict.history_interval) has not changed (nan without history); "
           "predicted_region (unique period-1 level, ps::classify): all (every species in PS), only_<species> (only "
           "that one), others_only (three or more species: {} not in PS, some other in PS), none; expected: the strict "
           "rule there, segregated (all), mixed (none) or open; agrees: yes/no, empty where open or undecided; then for "
           "each level L of stable (the primary orbit's stable interval), unique (unique period-1 intervals), attractor "
           "(unique attractor, ps::unique_attractor_window; every attractor_ field empty with [attractor] enabled = "
           "false) and closed (closed forms, Gamma_min fold to Gamma_max pitchfork): region_L as predicted_region; paper_L: the paper's "
           "rule, segregated where every species is in PS or where some are and every other is past its window's top "
           "(the gray band), else mixed; strict_L: the strict rule; agrees_paper_L, agrees_strict_L; "
           "boundary_distance_L: in Gamma to the nearest window end of any species at that level (inf without any); "
           "then per species s: tau1_orbit_s = T / ln(1/max|lambda|) of the stable admissible period-1 orbit at (f, "
           "Gamma) (the slowest if several; inf where there is none), T = 1/f; and with [time_scales], means over the "
           "runs: tau1_s measured (the return to the orbit after a collision), tau2_s measured (mean free time between "
           "bead-bead collisions), tau2_enskog_s; tau1_over_tau2_s = tau1_s / tau2_s and tau1_orbit_over_tau2_s = "
           "tau1_orbit_s / tau2_s (the paper's criterion: PS survives for tau1 < tau2)",
           format_number(threshold), species.front()),
       ""});
  std::vector<std::string> header = {"f", "gamma", "gamma_omega2_over_g", "runs", "segregated_runs", "verdict",
                                     "ratio_mean", "ratio_error", "ratio_ci_low", "ratio_ci_high", "p_min", "p_max",
                                     "held_since", "predicted_region", "expected", "agrees"};
  header.insert(header.begin() + 2, {"area_fraction", "H"});
  for (const PredictionLevel level : kPredictionLevels)
    for (const char* c : kLevelColumns) header.push_back(c + std::string(level_code(level)));
  for (const auto& name : species)
    for (const char* c : {"tau1_orbit_", "tau1_", "tau2_", "tau2_enskog_", "tau1_over_tau2_", "tau1_orbit_over_tau2_"})
      header.push_back(c + name);
  CsvWriter csv(path, metadata, header);
  for (const auto& p : points) {
    RowFields row;
    row.add(p.frequency, p.amplitude, p.area_fraction, p.room, p.accel_over_g, std::int64_t(p.runs.size()), std::int64_t(p.segregated_runs),
            p.verdict(), p.ratio_mean, p.ratio_error, p.ratio.low(), p.ratio.high(), p.p_min, p.p_max, p.held_since,
            region_code(p.region, species), std::string(expected_text(p.expected())), p.agrees());
    for (const PredictionLevel level : kPredictionLevels) {
      const LevelPrediction& l = p.at(level);
      if (!l.computed) {
        for (std::size_t k = 0; k < std::size(kLevelColumns); ++k) row.put(std::string());
        continue;
      }
      row.add(region_code(l.region, species), std::string(expected_text(l.paper)), std::string(expected_text(l.strict)),
              agreement(l.paper, p.decided), agreement(l.strict, p.decided), l.boundary_distance);
    }
    for (const SpeciesTimes& t : p.times)
      row.add(t.tau1_orbit, t.tau1_measured, t.tau2_measured, t.tau2_enskog, t.tau1_measured / t.tau2_measured,
              t.tau1_orbit / t.tau2_measured);
    csv.row_fields(row.fields);
  }
  csv.close();
}

// `scales`: the runs measured [time_scales].
void write_runs_csv(const fs::path& path, Metadata metadata, const std::vector<Point>& points,
                    const std::vector<std::string>& species, bool scales, const edmd::SystemParams& system) {
  std::string columns =
      "f, gamma, run (1-based), seed; area_fraction: of the run's beads (N pi / 4 / L^2), H: the gap's travel; t_end: "
      "the run's end (before run.t_end if it stopped early); stopped_early: 1 where run.early_stop_hold ended it; "
      "verdict_time: the time of the sample the verdict is taken from; S, S_relabelled_mean: the segregation "
      "statistic and its mean over random relabellings there; ratio = S/S_relabelled_mean; p_value, confidence = "
      "1 - p; segregated: the verdict (1/0); L: the characteristic length (bead diameters); events, collisions (pair + "
      "plate), tc_interventions (collisions made elastic by the TC model), invariant_checks passed, max_overlap, "
      "max_plate_penetration; program: the build that ran it";
  if (scales)
    columns += "; per species s, over [time_scales.from x t_end, t_end]: tau2_s, the mean free time between "
               "bead-bead collisions (time units; inf without any); tau2_enskog_s, Enskog's for disks at the run's area "
               "fraction and measured temperatures; tau1_s, the mean time back to the period-1 orbit after a "
               "collision (censored exponential estimate; inf if no bead got back); knocked_off_s, the share of the "
               "species' bead-bead collisions that knock a locked bead off its orbit; temperature_s, the mean horizontal "
               "(vx^2 + vy^2)/2; collisions_s, the bead-collisions counted; locked_s, the share of plate impacts that "
               "end a period-1 return (one period after the last on that plate, one on the other between); phase_s, "
               "the circular mean plate phase of the locked bottom impacts (rad, in [0, 2 pi)), phase_spread_s its "
               "1 - R";
  metadata.push_back({"columns", columns, ""});
  std::vector<std::string> header = {"f", "gamma", "run", "seed", "area_fraction", "H", "t_end", "stopped_early",
                                     "verdict_time", "S", "S_relabelled_mean", "ratio", "p_value", "confidence",
                                     "segregated", "L", "events", "collisions", "tc_interventions", "invariant_checks",
                                     "max_overlap", "max_plate_penetration", "program"};
  if (scales)
    for (const auto& name : species)
      for (const char* c : {"tau2_", "tau2_enskog_", "tau1_", "knocked_off_", "temperature_", "collisions_", "locked_",
                            "phase_", "phase_spread_"})
        header.push_back(c + name);
  CsvWriter csv(path, metadata, header);
  for (const auto& p : points)
    for (const auto* r : p.runs) {
      RowFields row;
      row.add(r->frequency, r->amplitude, std::int64_t(r->run + 1), std::int64_t(r->seed), r->area_fraction, r->room,
              r->time, std::int64_t(r->stopped_early), r->verdict_time, r->statistic, r->relabelled_mean,
              r->verdict.ratio, r->verdict.p_value, r->verdict.confidence, std::int64_t(r->verdict.segregated),
              r->length, r->events, r->collisions, r->tc_interventions, r->checks_passed, r->max_overlap,
              r->max_penetration, r->program);
      if (scales) {
        const std::vector<double> enskog = enskog_free_times(*r, system);
        for (std::size_t s = 0; s < species.size(); ++s) {
          const edmd::SpeciesTimeScales t = s < r->time_scales.size() ? r->time_scales[s] : edmd::SpeciesTimeScales{};
          row.add(t.mean_free_time(), s < enskog.size() ? enskog[s] : kNaN, t.return_time(), t.knock_off_fraction(),
                  t.temperature, t.collisions, t.locked_fraction(), t.locked_phase(), t.locked_phase_spread());
        }
      }
      csv.row_fields(row.fields);
    }
  csv.close();
}

// A row per verdict sample of every run (with verdict.history_interval > 0).
void write_history_csv(const fs::path& path, Metadata metadata, const std::vector<Point>& points) {
  metadata.push_back({"columns",
                      "f, gamma, area_fraction, H, run (1-based), seed; time: of the sample; ratio: S/S_relabelled_mean there; "
                      "segregated: the verdict it gives (1/0: S above every relabelling and ratio > verdict.threshold)",
                      ""});
  CsvWriter csv(path, metadata, {"f", "gamma", "area_fraction", "H", "run", "seed", "time", "ratio", "segregated"});
  for (const auto& p : points)
    for (const auto* r : p.runs)
      for (std::size_t k = 0; k < r->history_time.size(); ++k)
        csv.row(r->frequency, r->amplitude, r->area_fraction, r->room, std::int64_t(r->run + 1), std::int64_t(r->seed), r->history_time[k],
                r->history_ratio[k], std::int64_t(r->history_segregated[k]));
  csv.close();
}

// The figure of one slice (its points and its gap's map), drawn to `output_name`.
std::string figure_script(const FigureOptions& fig, const SceneDocument& doc, const SimulateScene& scene,
                          const Slice& slice, const ps::WindowMap& map, const std::vector<Point>& points, double top,
                          const std::string& output_name) {
  const auto& p = slice.system;
  std::vector<std::string> names, labels;
  for (std::size_t s = 0; s < scene.species_count(); ++s) {
    names.push_back(scene.species_name(s));
    labels.push_back(fmt::format("{} (ε = {})", scene.species_name(s), format_number(p.restitution.plate[s])));
  }
  RegionsPlot plot;
  plot.comment = "syncseg phase-diagram figure: simulated verdicts over the predicted PS regions (paper Fig. 7).";
  plot.output_name = output_name;
  plot.title = fmt::format("{}: {} beads of {} (φ = {:.3g}), L = {}, H = {}; verdict at t = {}{}", scene.name,
                           p.total(), join(labels), slice.area_fraction, format_number(p.box), format_number(p.room),
                           format_number(scene.t_end),
                           scene.runs > 1 ? fmt::format(", {} runs", scene.runs) : "");
  plot.axis_label = "f (1/time unit)";
  plot.log_scale = true;
  plot.gamma_grid = doc.integer("observe.figure.gamma_grid");
  plot.gamma_max = top;
  std::string data = "$verdicts << EOD\n";
  for (const auto& pt : points)
    data += fmt::format("{} {} {}\n", format_number(pt.frequency), format_number(pt.amplitude), pt.verdict());
  data += "EOD\n";
  plot.overlay_data = data;
  std::vector<std::string> tics;  // the simulated frequencies (a log axis would label only the decades)
  for (const auto& pt : points)
    if (tics.empty() || tics.back() != format_number(pt.frequency)) tics.push_back(format_number(pt.frequency));
  plot.settings = fmt::format("set xtics ({})\n", join(tics, ", "));
  // Each kind drawn twice, a larger black mark under a coloured one, to show on any shade.
  auto marks = [&](const std::string& kind, int type, double size, const char* colour, const std::string& title) {
    const std::string using_ =
        fmt::format("$verdicts using 1:(strcol(3) eq '{}' ? $2 : NaN)", kind);
    plot.overlay_clauses.push_back(fmt::format("{} with points pt {} ps {} lw 4 lc rgb '#000000' notitle", using_, type,
                                               format_number(size)));
    plot.overlay_clauses.push_back(fmt::format("{} with points pt {} ps {} lw 2 lc rgb '{}' title {}", using_, type,
                                               format_number(size), colour, gnuplot_string(title)));
  };
  marks("segregated", 3, 2.6, "#ffb000", "simulated: segregated");
  marks("mixed", 8, 2.2, "#3399ff", "simulated: mixed");
  marks("undecided", 6, 2.2, "#ff66cc", "simulated: undecided (runs disagree, or the threshold within the 95% interval)");
  return regions_figure_script(fig, plot, map, names);
}

// ---- the subcommand ------------------------------------------------------------------

std::vector<double> grid_values(const SceneDocument& doc, const char* key) {
  std::vector<double> v = doc.numbers(key);
  if (v.empty()) doc.fail(key, fmt::format("key '{}' is empty: give at least one value", key));
  if (double(v.size()) > kMaxGridValues)
    doc.fail_out_of_range(key, fmt::format("{} values", v.size()), fmt::format("at most {}", format_number(kMaxGridValues)));
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// A phase-diagram scene, read and checked: the bilayer, the grid, the prediction's inputs.
struct Sweep {
  SimulateScene scene;
  edmd::SegregationOptions verdict;  ///< [verdict]: the segregation observer each run has
  std::optional<edmd::TimeScaleOptions> time_scales;  ///< [time_scales], when the scene has it
  double early_stop_hold = 0.0;                       ///< run.early_stop_hold
  double history_interval = 0.0;                      ///< verdict.history_interval
  std::vector<std::string> names;    ///< in the scene's order: the prediction's first species is names[0]
  std::vector<double> frequencies, amplitudes;  ///< the grid, sorted
  std::vector<double> area_fractions, gaps;     ///< the grid's bilayers' axes, sorted (the system's own when unset)
  std::vector<Slice> slices;                    ///< every area fraction with every gap
  ThreadJobsOptions jobs;
  ps::OrbitParams base;  ///< the prediction's physics (restitution, frequency, room set per species and point)
  std::vector<ps::SpeciesSpec> spec;
  ps::WindowOptions window;
  AttractorRequest attractor;  ///< [attractor]: the unique-attractor level
  std::optional<fs::path> gnuplot;  ///< set when the figure is drawn
  std::vector<double> map_axis;     ///< the grid's frequencies and, for the figure's shading, more
};

// The scene's bilayer with `total` beads, shared among the species in the scene's shares
// (as system.beads is: every species but the last rounded, the last the rest).
edmd::SystemParams with_beads(edmd::SystemParams p, std::int64_t total) {
  const std::int64_t scene_total = p.total();
  std::int64_t assigned = 0;
  for (std::size_t s = 0; s + 1 < p.counts.size(); ++s) {
    const double share = double(p.counts[s]) / double(scene_total);
    p.counts[s] = std::min<std::int64_t>(total - assigned, std::llround(share * double(total)));
    assigned += p.counts[s];
  }
  p.counts.back() = total - assigned;
  return p;
}

// grid.area_fractions and grid.gaps: the bilayers of the sweep (each validated as the
// scene's, errors naming the list element), every area fraction with every gap.
void read_bilayers(const SceneDocument& doc, Sweep& sweep) {
  const edmd::SystemParams& system = sweep.scene.system;
  std::vector<edmd::SystemParams> by_fraction;
  if (doc.has("grid.area_fractions")) {
    grid_values(doc, "grid.area_fractions");  // not empty, not too many
    const std::vector<double> given = doc.numbers("grid.area_fractions");
    for (std::size_t i = 0; i < given.size(); ++i) {
      const std::string key = fmt::format("grid.area_fractions[{}]", i);
      const double beads = std::round(given[i] * 4.0 * system.box * system.box / std::numbers::pi);
      // φ < 1 keeps the count far below edmd's 2^31 (L < 16385); validate() checks it fits.
      if (beads < 1.0)
        doc.fail_out_of_range(key, format_number(given[i]),
                              fmt::format("an area fraction of at least one bead in L = {}", format_number(system.box)));
      // edmd's own limit, said in φ (its message would give the bead count as the value).
      const double cells = std::floor(system.box) * std::floor(system.box);
      if (beads > cells)
        doc.fail_out_of_range(key, format_number(given[i]),
                              fmt::format("at most floor(L)^2 = {} beads in L = {} (this is {})", cells,
                                          format_number(system.box), beads));
      edmd::SystemParams p = with_beads(system, std::int64_t(beads));
      for (std::size_t s = 0; s < p.counts.size(); ++s)
        if (p.counts[s] < 1)
          doc.fail(key, fmt::format("key '{}' = {}: {} beads leave species {} none", key, format_number(given[i]),
                                    std::int64_t(beads), sweep.names[s]));
      doc.validate_with([&] { p.validate(); }, {{"beads", key}});
      by_fraction.push_back(p);
    }
  } else {
    by_fraction.push_back(system);  // as it is: its area fraction is the records' (area_fraction_of)
  }
  std::vector<double> gaps = {system.room};
  if (doc.has("grid.gaps")) {
    gaps = grid_values(doc, "grid.gaps");
    const std::vector<double> given = doc.numbers("grid.gaps");
    for (std::size_t j = 0; j < given.size(); ++j)
      for (const auto& b : by_fraction) {
        edmd::SystemParams p = b;
        p.room = given[j];
        doc.validate_with([&] { p.validate(); }, {{"gap.H", fmt::format("grid.gaps[{}]", j)}});
      }
  }
  std::sort(by_fraction.begin(), by_fraction.end(),
            [](const auto& x, const auto& y) { return area_fraction_of(x) < area_fraction_of(y); });
  for (const auto& b : by_fraction)
    if (sweep.area_fractions.empty() || sweep.area_fractions.back() != area_fraction_of(b)) {
      sweep.area_fractions.push_back(area_fraction_of(b));
      for (std::size_t j = 0; j < gaps.size(); ++j) {
        Slice slice{area_fraction_of(b), gaps[j], j, b};
        slice.system.room = gaps[j];
        sweep.slices.push_back(slice);
      }
    }
  sweep.gaps = gaps;
}

Sweep read_sweep(const SceneDocument& doc, const PhaseFlags& flags) {
  Sweep sweep;
  SimulateScene& scene = sweep.scene;
  scene = read_simulate_scene(doc, SceneFlavour::PhaseDiagram,
                              [&](SimulateScene& s) { sweep.verdict = read_verdict(doc, s); });
  std::vector<std::string>& names = sweep.names;
  for (std::size_t s = 0; s < scene.species_count(); ++s) names.push_back(scene.species_name(s));
  const std::vector<double>& frequencies = sweep.frequencies = grid_values(doc, "grid.frequencies");
  const std::vector<double>& amplitudes = sweep.amplitudes = grid_values(doc, "grid.amplitudes");
  read_bilayers(doc, sweep);
  // Every point must make a valid bilayer; an error names the list element as written.
  const std::vector<double> given_f = doc.numbers("grid.frequencies"), given_a = doc.numbers("grid.amplitudes");
  for (std::size_t i = 0; i < given_f.size(); ++i)
    for (std::size_t j = 0; j < given_a.size(); ++j) {
      for (const Slice& slice : sweep.slices) {
        edmd::SystemParams p = slice.system;
        p.drive.frequency = given_f[i];
        p.drive.amplitude = given_a[j];
        doc.validate_with([&] { p.validate(); }, {{"drive.frequency", fmt::format("grid.frequencies[{}]", i)},
                                                  {"drive.amplitude", fmt::format("grid.amplitudes[{}]", j)}});
      }
    }
  sweep.history_interval = doc.number("verdict.history_interval");
  sweep.early_stop_hold = doc.number("run.early_stop_hold");
  if (sweep.early_stop_hold > 0.0 && sweep.history_interval == 0.0)
    doc.fail("run.early_stop_hold",
             fmt::format("key 'run.early_stop_hold' = {} needs verdict.history_interval > 0: the verdict is taken at "
                         "t_end only, so there is no verdict to hold before it",
                         format_number(sweep.early_stop_hold)));
  if (doc.has("time_scales")) {
    edmd::TimeScaleOptions& o = sweep.time_scales.emplace();
    o.start = doc.number("time_scales.from") * scene.t_end;
    o.interval = (scene.t_end - o.start) / double(doc.integer("time_scales.samples"));
    o.lock_tolerance = doc.number("time_scales.lock_tolerance");
    doc.validate_with([&] { o.validate(); }, {{"time_scales.start", "time_scales.from"},
                                              {"time_scales.interval", "time_scales.samples"}});
  }
  sweep.jobs = ThreadJobsOptions{.threads = flags.jobs};
  sweep.jobs.validate();
  const double sweep_runs =
      double(frequencies.size()) * double(amplitudes.size()) * double(sweep.slices.size()) * double(scene.runs);
  if (sweep_runs > kMaxSweepRuns)
    doc.fail("run.runs", fmt::format("{} frequencies x {} amplitudes{} x {} runs = {:.3g} runs: allowed at most {:.3g} "
                                     "in one sweep",
                                     frequencies.size(), amplitudes.size(),
                                     sweep.slices.size() > 1 ? fmt::format(" x {} bilayers", sweep.slices.size()) : "",
                                     scene.runs, sweep_runs, kMaxSweepRuns));

  // The prediction: the windows of every species at the grid's frequencies (and, for the
  // figure's shading, at log-spaced ones across them).
  ps::OrbitParams& base = sweep.base;
  base.room = scene.system.room;
  base.gravity = scene.system.gravity;
  base.frequency = frequencies.front();
  std::vector<ps::SpeciesSpec>& spec = sweep.spec;
  for (std::size_t s = 0; s < scene.species_count(); ++s)
    spec.push_back({scene.species_name(s), scene.system.restitution.plate[s]});
  // The prediction's parameters at every grid frequency (the analytic solver has its own
  // limits, e.g. ε < 1); an error names the list element as written.
  const bool gap_axis = doc.has("grid.gaps");
  const std::vector<double> given_h = gap_axis ? doc.numbers("grid.gaps") : std::vector<double>{base.room};
  const auto gap_key = [&](std::size_t j) { return gap_axis ? fmt::format("grid.gaps[{}]", j) : std::string("system.H"); };
  for (const auto& s : spec)
    for (std::size_t i = 0; i < given_f.size(); ++i)
      for (std::size_t j = 0; j < given_h.size(); ++j) {
        ps::OrbitParams p = base;
        p.restitution = s.restitution;
        p.frequency = given_f[i];
        p.room = given_h[j];
        doc.validate_with([&] { p.validate(); }, {{"gap.H", gap_key(j)}, {"gravity", "system.gravity"},
                                                  {"drive.frequency", fmt::format("grid.frequencies[{}]", i)},
                                                  {"restitution", "species." + s.name + ".restitution"}});
      }
  // The search's limits hold at every gap (the smallest is the strictest).
  for (std::size_t j = 0; j < given_h.size(); ++j) sweep.window = read_window_options(doc, given_h[j], gap_key(j));
  const ps::WindowOptions& window_options = sweep.window;
  sweep.attractor = read_attractor_request(doc);
  // The windows are searched in [gamma_low, gamma_high] only: a grid amplitude outside would
  // be classified against clipped windows. Γ = 0 (no drive, no PS) is exact.
  for (std::size_t j = 0; j < given_a.size(); ++j) {
    const double a = given_a[j];
    if (a != 0.0 && (a < window_options.gamma_low || a > window_options.gamma_high))
      doc.fail_out_of_range(fmt::format("grid.amplitudes[{}]", j), format_number(a),
                            fmt::format("0 or within the predicted windows' search range [window.gamma_low, "
                                        "window.gamma_high] = [{}, {}]",
                                        format_number(window_options.gamma_low),
                                        format_number(window_options.gamma_high)));
  }
  const bool figure = doc.has("observe.figure") && !flags.no_figures;
  if (figure) sweep.gnuplot = require_gnuplot(doc, "observe.figure");
  std::vector<double>& map_axis = sweep.map_axis = frequencies;
  if (figure) {
    const auto n = doc.integer("observe.figure.frequencies");
    const double lo = frequencies.front() / 1.25, hi = frequencies.back() * 1.25;
    for (std::int64_t k = 0; k < n; ++k) {
      // Only for the looks: a shading frequency the solver refuses is left out.
      const double f = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * double(k) / double(n - 1));
      bool valid = true;
      for (const auto& sp : spec)
        for (const double room : sweep.gaps) {
          ps::OrbitParams p = base;
          p.restitution = sp.restitution;
          p.frequency = f;
          p.room = room;
          try {
            p.validate();
          } catch (const std::exception&) {
            valid = false;
          }
        }
      if (valid) map_axis.push_back(f);
    }
    std::sort(map_axis.begin(), map_axis.end());
    map_axis.erase(std::unique(map_axis.begin(), map_axis.end()), map_axis.end());
  }

  if (figure) {
    const double gamma_max = doc.number("observe.figure.gamma_max");
    if (gamma_max > 0.0 && gamma_max < amplitudes.back())
      doc.fail_out_of_range("observe.figure.gamma_max", format_number(gamma_max),
                            fmt::format("0 (automatic) or >= the largest grid amplitude, {}",
                                        format_number(amplitudes.back())));
  }

  return sweep;
}

std::string run_name(const RunKey& key) {
  return fmt::format("(f = {}, Γ = {}, φ = {}, H = {}, run {})", format_number(std::get<0>(key)),
                     format_number(std::get<1>(key)), format_number(std::get<2>(key)), format_number(std::get<3>(key)),
                     std::get<4>(key) + 1);
}

// What running a sweep's runs did, for the summary.
struct SweepRuns {
  std::vector<Task> todo;  ///< the runs simulated by this process
  std::size_t reused = 0;  ///< the grid's runs that came from the checkpoint
  double wall = 0.0;
  std::size_t threads = 1;
  std::int64_t checkpoints_written = 0;
};

// Where this process keeps its finished runs: the scene's checkpoint, or a shard's file.
fs::path checkpoint_path(const Sweep& sweep, const std::optional<ShardOptions>& shard) {
  return shard ? sweep.scene.output_dir / shard->name() / kShardFile : sweep.scene.checkpoint;
}

// The grid's runs, or a shard's share of them (by expected cost: every shard gets long and
// short runs alike).
std::vector<Task> sweep_tasks(const Sweep& sweep, const std::optional<ShardOptions>& shard) {
  std::vector<Task> all;
  for (const Slice& slice : sweep.slices)
    for (const double f : sweep.frequencies)
      for (const double a : sweep.amplitudes)
        for (int k = 0; k < sweep.scene.runs; ++k)
          all.push_back(Task{f, a, slice.area_fraction, slice.room, std::uint32_t(k)});
  if (!shard) return all;
  std::vector<double> costs;
  for (const auto& t : all) costs.push_back(expected_cost(t, sweep.scene.system));
  std::vector<Task> mine;
  for (const std::size_t i : shard->select(costs)) mine.push_back(all[i]);
  return mine;
}

// The runs the checkpoint holds (with --resume), then the rest, longest expected first, on
// this process's threads or (rank 0 under mpirun) on the other ranks; every finished run is
// added to `results` and, at most every kCheckpointSeconds and at the end, to the checkpoint.
SweepRuns run_sweep(const Sweep& sweep, const PhaseFlags& flags, const std::optional<ShardOptions>& shard,
                    MpiWorld* world, Results& results) {
  const SimulateScene& scene = sweep.scene;
  SweepRuns out;
  const std::string fingerprint = run_fingerprint(scene);
  const fs::path checkpoint = checkpoint_path(sweep, shard);
  const bool write_checkpoints = scene.write_checkpoints || shard;  // a shard's file is its product
  if (flags.resume) {
    results = restore(fingerprint, read_checkpoint_file(checkpoint, CheckpointKind::PhaseDiagram), checkpoint);
  } else {
    if (write_checkpoints)
      note_checkpoint_replaced(checkpoint, CheckpointKind::PhaseDiagram, "use --resume to reuse its runs");
  }
  for (const auto& note : scene.notes) std::cerr << note << "\n";  // every check has passed: a bad input gives one line
  std::vector<Task>& todo = out.todo;
  std::size_t& reused = out.reused;
  for (const Task& t : sweep_tasks(sweep, shard)) {
    if (results.count(t.key())) ++reused;
    else todo.push_back(t);
  }
  std::vector<double> costs;
  for (const auto& t : todo) costs.push_back(expected_cost(t, scene.system));
  {
    std::vector<Task> ordered;
    for (const std::size_t i : longest_first(costs)) ordered.push_back(todo[i]);
    todo = std::move(ordered);
    std::sort(costs.begin(), costs.end(), std::greater<>());
  }
  if (reused > 0)
    std::cerr << fmt::format("resumed: {} of {} runs from {}\n", reused, reused + todo.size(), checkpoint.string());

  const auto t0 = Clock::now();
  Progress progress(fmt::format("phase-diagram {}", scene.name), double(todo.size()) * scene.t_end,
                    "simulated time units", ProgressOptions{.quiet = flags.quiet});
  double done = 0.0;  // simulated time, under the jobs' lock like results and the checkpoint
  std::int64_t& checkpoints_written = out.checkpoints_written;
  // The checkpoint holds every finished run and is rewritten whole: at most every
  // kCheckpointSeconds (a kill loses at most the runs of that long), and at the end.
  Clock::time_point last_write{};
  bool unwritten = false;
  auto write_checkpoint = [&] {  // under the jobs' lock, or after them
    write_checkpoint_file(checkpoint, CheckpointKind::PhaseDiagram, checkpoint_payload(fingerprint, results));
    ++checkpoints_written;
    last_write = Clock::now();
    unwritten = false;
  };
  std::vector<std::optional<RunResult>> finished(todo.size());
  auto keep = [&](std::size_t i) {
    results.emplace(finished[i]->key(), *finished[i]);
    unwritten = true;
    if (write_checkpoints && Clock::now() - last_write >= std::chrono::duration<double>(kCheckpointSeconds))
      write_checkpoint();
  };
  std::exception_ptr failure;
  if (world) {
    // Rank 0: the runs on ranks 1.., their results here (the only writer).
    std::vector<std::string> tasks;
    for (const auto& t : todo) tasks.push_back(task_payload(t));
    try {
      world->coordinate(
          tasks, costs,
          [&](std::size_t i, const std::string& bytes) {
            BinaryReader in(bytes);
            finished[i] = get_result(in);
            if (!in.done() || finished[i]->key() != todo[i].key())
              throw RunError(fmt::format("MPI: a corrupt result for {}", run_name(todo[i].key())));
            keep(i);
            done += scene.t_end;
            progress.update(done);
          },
          &stop_signal_flag());
    } catch (...) {
      failure = std::current_exception();
    }
    out.threads = std::size_t(world->size() - 1);
    // The coordinator's cost, for `syncseg bench sweep` and the README's projection.
    if (!todo.empty())
      std::cerr << fmt::format("MPI: {} worker ranks; {} messages, {} bytes received ({:.0f} per run), rank 0 busy "
                               "{:.3g} s ({:.3g} ms per run)\n",
                               world->size() - 1, world->messages_received(), world->bytes_received(),
                               double(world->bytes_received()) / double(todo.size()), world->busy_seconds(),
                               1e3 * world->busy_seconds() / double(todo.size()));
  } else {
    const RunSetup setup{scene, sweep.slices, sweep.verdict, sweep.time_scales, sweep.early_stop_hold};
    ThreadJobsOptions job_options = sweep.jobs;
    job_options.interrupt = &stop_signal_flag();  // SIGTERM, SIGINT, SIGHUP: the runs under way are abandoned
    ThreadJobs jobs(job_options);
    try {
      jobs.run(
          todo.size(),
          [&](std::size_t i, const JobContext& context) {
            finished[i] = run_task(setup, todo[i], [&](double dt) {
              const JobLock lock(context.shared);
              done += dt;
              progress.update(done);
            }, context);
            return finished[i].has_value();
          },
          keep);
    } catch (...) {
      failure = std::current_exception();
    }
    out.threads = jobs.parallelism();
  }
  progress.finish();
  const std::size_t abandoned = std::size_t(std::count(finished.begin(), finished.end(), std::nullopt));
  const int signal = failure || abandoned == 0 ? 0 : stop_signal();
  // Runs left undone without a failure: a signal here or (under mpirun) at a worker rank.
  const bool interrupted = !failure && abandoned > 0;
  // Interrupted: a checkpoint of what is finished, whatever it holds (none of this process's
  // runs, before the first finished), so that --resume picks up from here.
  if ((unwritten || interrupted) && write_checkpoints) {
    try {
      write_checkpoint();  // the runs finished since the last write (also when one failed)
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (interrupted)
    throw InterruptedError(fmt::format(
        "interrupted by {}: {}; {} of the {} runs to do finished, {} still to run; {}",
        signal != 0 ? signal_name(signal) : "a signal to a worker rank",
        write_checkpoints ? "checkpoint written to " + checkpoint.string() : "no checkpoint (run.checkpoints = false)",
        todo.size() - abandoned, todo.size(), abandoned,
        write_checkpoints ? "resume with --resume" : "nothing to resume"));
  out.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

// An MPI rank > 0: runs the tasks rank 0 hands out and sends back each result (the bytes of
// put_result); writes nothing.
void serve_sweep(const Sweep& sweep, MpiWorld& world) {
  const RunSetup setup{sweep.scene, sweep.slices, sweep.verdict, sweep.time_scales, sweep.early_stop_hold};
  world.serve(
      [&](const std::string& bytes, const JobContext& context) -> std::optional<std::string> {
        const std::optional<RunResult> r = run_task(setup, task_of(bytes), [](double) {}, context);
        if (!r) return std::nullopt;
        BinaryWriter w;
        put_result(w, *r);
        return w.take();
      },
      &stop_signal_flag());
  if (const int signal = stop_signal(); signal != 0)
    throw InterruptedError(fmt::format("MPI rank {}: interrupted by {}; rank 0 checkpoints the finished runs",
                                       world.rank(), signal_name(signal)));
}

// The CSVs and the figure, staged in `batch` and committed (all or nothing).
std::vector<fs::path> write_sweep_outputs(const SceneDocument& doc, const Sweep& sweep, const std::vector<Point>& points,
                                          const Prediction& prediction, const PhaseFlags& flags,
                                          const Invocation& invocation, OutputBatch& batch) {
  const SimulateScene& scene = sweep.scene;
  Metadata metadata = run_metadata(invocation, scene.file.string());
  for (const auto& m : scene.metadata) {
    metadata.push_back(m);
    if (m.key == "observe.figure" && flags.no_figures) metadata.back().value = "off (--no-figures)";
  }
  metadata.push_back({"prediction.level", "unique period-1 (ps::classify) for predicted_region, expected, agrees", ""});
  metadata.push_back({"prediction.levels", "stable, unique (period-1), closed (forms): the _L columns", ""});
  metadata.push_back({"prediction.near_boundary", format_number(kNearBoundary),
                      "Gamma: the summary's agreement counts points this close to a window end apart"});
  double max_error = 0.0;
  for (const auto& gp : prediction) max_error = std::max(max_error, gp.map.max_error);
  metadata.push_back({"prediction.max_error", fmt::format("{:.3g}", max_error), "bead diameters"});
  metadata.push_back({"prediction.attractor",
                      sweep.attractor.enabled
                          ? fmt::format("basin checks of {} initial conditions, probe step {}, resolution {}",
                                        sweep.attractor.samples(), format_number(sweep.attractor.probe_step),
                                        format_number(sweep.attractor.resolution))
                          : std::string("off ([attractor] enabled = false): the attractor_ columns are empty"),
                      ""});
  batch.track_as("phase-diagram " + scene.name);
  write_points_csv(batch.stage("phase_diagram.csv"), metadata, points, sweep.names, sweep.verdict.threshold);
  write_runs_csv(batch.stage("phase_diagram_runs.csv"), metadata, points, sweep.names, sweep.time_scales.has_value(),
                 scene.system);
  if (sweep.history_interval > 0.0) write_history_csv(batch.stage("phase_diagram_history.csv"), metadata, points);
  if (sweep.gnuplot) {
    const FigureOptions fig = read_figure_options(doc, "observe.figure");
    const double key_top = doc.number("observe.figure.gamma_max");
    const double top = key_top > 0.0 ? key_top : 1.15 * sweep.amplitudes.back() + (sweep.amplitudes.back() == 0.0 ? 0.1 : 0.0);
    // One figure per bilayer when there are several, each with its own points.
    for (const Slice& slice : sweep.slices) {
      const std::string base = sweep.slices.size() == 1 ? std::string("phase_diagram")
                                                        : fmt::format("phase_diagram_phi{:.3g}_H{}", slice.area_fraction,
                                                                      format_number(slice.room));
      std::vector<Point> mine;
      for (const auto& pt : points)
        if (pt.area_fraction == slice.area_fraction && pt.room == slice.room) mine.push_back(pt);
      render_figure(batch, *sweep.gnuplot, base,
                    figure_script(fig, doc, scene, slice, prediction.at(slice.gap).map, mine, top, base + ".png"),
                    fig.keep_script);
    }
  }
  return batch.commit();
}

// The agreement of every level under both rules with the decided verdicts, away from the
// level's boundaries and within kNearBoundary of one.
void print_level_agreement(const std::vector<Point>& points) {
  fmt::print("  agreement by level and rule (points decided and predicted definite; near: within {} in Γ of a window "
             "end of that level):\n",
             format_number(kNearBoundary));
  fmt::print("    {:<16} {:<7} {:>9} {:>9}\n", "level", "rule", "away", "near");
  for (const PredictionLevel level : kPredictionLevels)
    for (const bool paper : {true, false}) {
      if (!points.empty() && !points.front().at(level).computed) {
        fmt::print("    {:<16} {:<7} {:>9} {:>9}\n", level_text(level), paper ? "paper" : "strict", "off", "off");
        continue;
      }
      int agree[2] = {0, 0}, total[2] = {0, 0};  // [away, near]
      for (const auto& pt : points) {
        const LevelPrediction& l = pt.at(level);
        const std::string a = agreement(paper ? l.paper : l.strict, pt.decided);
        if (a.empty()) continue;
        const int near = l.boundary_distance < kNearBoundary ? 1 : 0;
        ++total[near];
        agree[near] += a == "yes" ? 1 : 0;
      }
      fmt::print("    {:<16} {:<7} {:>9} {:>9}\n", level_text(level), paper ? "paper" : "strict",
                 fmt::format("{}/{}", agree[0], total[0]), fmt::format("{}/{}", agree[1], total[1]));
    }
}

// How well τ1/τ2 < threshold separates segregated from mixed points, per species, by both τ1s.
void print_time_scale_separation(const std::vector<Point>& points, const std::vector<std::string>& names) {
  for (std::size_t s = 0; s < names.size(); ++s) {
    std::vector<double> measured, orbit;
    std::vector<bool> segregated;
    for (const auto& pt : points) {
      if (pt.decided == PointVerdict::Undecided || s >= pt.times.size()) continue;
      measured.push_back(pt.times[s].tau1_measured / pt.times[s].tau2_measured);
      orbit.push_back(pt.times[s].tau1_orbit / pt.times[s].tau2_measured);
      segregated.push_back(pt.decided == PointVerdict::Segregated);
    }
    const Separation m = best_threshold(measured, segregated), o = best_threshold(orbit, segregated);
    fmt::print("  τ1/τ2 of {} (segregated predicted below a threshold, best threshold): measured τ1 {:.3g} right of "
               "{} at {:.3g}; τ1 by the multipliers {:.3g} right of {} at {:.3g}\n",
               names[s], m.accuracy, m.count, m.threshold, o.accuracy, o.count, o.threshold);
  }
}

// Holds, as fractions of t_end, for which run.early_stop_hold is replayed on the histories.
constexpr double kReplayedHolds[] = {0.05, 0.1, 0.2, 0.4};

// run.early_stop_hold replayed on the full-length runs' histories (the rule is deterministic:
// the history says exactly where it would stop and what the verdict would be there).
void print_early_stop_replay(const std::vector<Point>& points, double t_end) {
  std::vector<const RunResult*> full;
  for (const auto& pt : points)
    for (const auto* r : pt.runs)
      if (!r->stopped_early && !r->history_time.empty()) full.push_back(r);
  if (full.empty()) return;
  fmt::print("  early stop replayed on the histories of {} full-length runs:\n", full.size());
  for (const double fraction : kReplayedHolds) {
    const double hold = fraction * t_end;
    int stopped = 0, changed = 0;
    double saved = 0.0;
    for (const auto* r : full) {
      const auto k = early_stop_sample(r->history_time, r->history_segregated, hold, t_end);
      if (!k) continue;
      ++stopped;
      changed += (r->history_segregated[*k] != 0) != r->verdict.segregated ? 1 : 0;
      saved += t_end - r->history_time[*k];
    }
    fmt::print("    hold {} ({} x t_end): {} runs stop early, {} with another verdict than the full run's; {:.3g}% of "
               "the simulated time saved\n",
               format_number(hold), format_number(fraction), stopped, changed,
               100.0 * saved / (t_end * double(full.size())));
  }
}

void print_sweep_summary(const Sweep& sweep, const std::vector<Point>& points, const Results& results,
                         const SweepRuns& runs, const Prediction& prediction, double predict_seconds) {
  const SimulateScene& scene = sweep.scene;
  const auto& p = scene.system;
  const bool slices = sweep.slices.size() > 1;
  fmt::print("{}: bilayer of {} beads, L = {}, H = {}, g = {}; {} frequencies x {} amplitudes{}, {} run{} each to t = "
             "{} (seed {}{})\n",
             scene.name, p.total(), format_number(p.box), format_number(p.room), format_number(p.gravity),
             sweep.frequencies.size(), sweep.amplitudes.size(),
             slices ? fmt::format(" x {} area fractions x {} gaps H", sweep.area_fractions.size(), sweep.gaps.size())
                    : "",
             scene.runs, scene.runs == 1 ? "" : "s", format_number(scene.t_end),
             p.seed, scene.runs == 1 ? "" : fmt::format("..{}", p.seed + std::uint64_t(scene.runs - 1)));
  fmt::print("  {:>8} {:>8} {:>8}  {:<28} {:<14} {:>16}  {}\n", "f", "Γ", "Γω²/g", "predicted (unique period-1)",
             "simulated", "S/S_relabelled", "agrees");
  int agree = 0, definite = 0, undecided = 0, open_segregated = 0, open = 0, below_g = 0, below_g_disagree = 0;
  const Point* slice_start = nullptr;  // of the slice being printed (with several)
  int slice_agree = 0, slice_definite = 0;
  const auto end_slice = [&] {
    if (slices && slice_start)
      fmt::print("    (φ = {:.4g}, H = {}: {} of {} definite points agree)\n", slice_start->area_fraction,
                 format_number(slice_start->room), slice_agree, slice_definite);
    slice_agree = slice_definite = 0;
  };
  for (const auto& pt : points) {
    if (slices && (!slice_start || pt.area_fraction != slice_start->area_fraction || pt.room != slice_start->room)) {
      end_slice();
      slice_start = &pt;
      fmt::print("  φ = {:.4g} ({} beads), H = {}:\n", pt.area_fraction,
                 slice_of(sweep.slices, pt.area_fraction, pt.room).system.total(), format_number(pt.room));
    }
    const std::string ratio = scene.runs > 1 ? fmt::format("{:.3g} ± {:.2g}", pt.ratio_mean, pt.ratio_error)
                                             : fmt::format("{:.3g}", pt.ratio_mean);
    std::string verdict = pt.verdict();
    if (pt.decided == PointVerdict::Undecided)
      verdict = fmt::format("undecided {}/{}", pt.segregated_runs, pt.runs.size());
    const std::string agrees = pt.agrees();
    fmt::print("  {:>8} {:>8} {:>8.3g}  {:<28} {:<14} {:>16}  {}\n", format_number(pt.frequency),
               format_number(pt.amplitude), pt.accel_over_g, region_text(pt.region, sweep.names), verdict, ratio,
               agrees.empty() ? (pt.expected() == Expected::Open ? "(open)" : "(undecided)") : agrees);
    if (pt.expected() == Expected::Open) {
      ++open;
      open_segregated += pt.decided == PointVerdict::Segregated ? 1 : 0;
    } else if (agrees.empty()) {
      ++undecided;
    } else {
      ++definite;
      ++slice_definite;
      agree += agrees == "yes" ? 1 : 0;
      slice_agree += agrees == "yes" ? 1 : 0;
      if (pt.accel_over_g < 1.0) {
        ++below_g;
        below_g_disagree += agrees == "no" ? 1 : 0;
      }
    }
  }
  end_slice();
  fmt::print("  agreement: {} of {} points where the prediction is definite (every species in PS: segregated; none: "
             "mixed){}{}\n",
             agree, definite,
             below_g > 0 && agree < definite
                 ? fmt::format("; {} of the {} disagreements at Γω² < g, where the paper does not claim agreement",
                               below_g_disagree, definite - agree)
                 : "",
             undecided > 0 ? fmt::format("; {} more undecided (runs disagree, or verdict.threshold within the 95% "
                                         "interval of S/S_relabelled: with 2 runs t = 12.7, 3 runs 4.30)",
                                         undecided)
                           : "");
  if (open > 0)
    fmt::print("  where only some species are in PS: {} of {} points segregated (the paper: A can drive B out of its "
               "bifurcation)\n",
               open_segregated, open);
  print_level_agreement(points);
  if (sweep.time_scales) print_time_scale_separation(points, sweep.names);
  if (sweep.history_interval > 0.0) print_early_stop_replay(points, scene.t_end);
  std::int64_t events = 0, tc = 0, checks = 0;  // of this sweep's runs (the checkpoint may hold others)
  double overlap = 0.0, penetration = 0.0, run_wall = 0.0;
  for (const auto& pt : points)
    for (const auto* r : pt.runs) {
      events += r->events;
      tc += r->tc_interventions;
      checks += r->checks_passed;
      overlap = std::max(overlap, r->max_overlap);
      penetration = std::max(penetration, r->max_penetration);
    }
  for (const auto& t : runs.todo) run_wall += results.at(t.key()).wall_seconds;
  if (runs.todo.empty())
    fmt::print("  runs: none simulated, all {} from the checkpoint\n", runs.reused);
  else
    fmt::print("  runs: {} simulated in {} on {} thread{} ({:.3g} s of run time each on average){}\n",
               runs.todo.size(), format_duration(runs.wall), runs.threads, runs.threads == 1 ? "" : "s",
               run_wall / double(runs.todo.size()),
               runs.reused > 0 ? fmt::format(", {} from the checkpoint", runs.reused) : "");
  fmt::print("  invariant checks: {} passed (tolerance {}; deepest overlap {:.3g}, deepest plate penetration {:.3g}); "
             "{} collisions made elastic by TC\n",
             checks, format_number(scene.invariant_tolerance), overlap, penetration, tc);
  std::size_t searches = 0;
  double max_error = 0.0;
  int basin_checks = 0;
  for (const auto& gp : prediction) {
    searches += gp.map.points.size() * sweep.spec.size();
    max_error = std::max(max_error, gp.map.max_error);
    basin_checks += gp.basin_checks;
  }
  fmt::print("  prediction: {} window searches{}, {} in {:.3g} s, largest boundary error {:.2g} in Γ\n", searches,
             slices ? fmt::format(" ({} gaps H)", prediction.size()) : "",
             sweep.attractor.enabled
                 ? fmt::format("unique-attractor level of {} species x {} frequencies by {} basin checks of {} initial "
                               "conditions",
                               sweep.spec.size() * prediction.size(), sweep.frequencies.size(), basin_checks,
                               sweep.attractor.samples())
                 : std::string("unique-attractor level off"),
             predict_seconds, max_error);
  std::error_code ec;
  if (scene.keep_checkpoint && fs::exists(scene.checkpoint, ec))
    fmt::print("  checkpoint kept: {} ({} finished runs; --resume reuses them; {} written this process)\n",
               scene.checkpoint.string(), results.size(), runs.checkpoints_written);
}

// The predicted regions (about a second): before the runs, so that a bad window search
// fails before them, not after. A signal here stops at the next window search.
// Per gap: the window map, then (with [attractor] enabled) the unique-attractor level of
// every species at every grid frequency (seconds each: on the progress line, and a signal
// stops between two of them).
Prediction predict(const Sweep& sweep, const PhaseFlags& flags, const std::string& unchanged) {
  const auto stop_between_searches = [&](double) {
    if (const int signal = stop_signal(); signal != 0)
      throw InterruptedError(fmt::format("interrupted by {} while predicting the regions, before any run: {}",
                                         signal_name(signal), unchanged));
  };
  const bool attractor = sweep.attractor.enabled;
  const double searches = double(sweep.gaps.size() * sweep.spec.size() * sweep.frequencies.size());
  Progress progress(fmt::format("phase-diagram {}: unique-attractor level", sweep.scene.name),
                    attractor ? searches : 0.0, "species x frequencies",
                    ProgressOptions{.quiet = flags.quiet || !attractor});
  double done = 0.0;
  Prediction out;
  for (const double room : sweep.gaps) {
    GapPrediction& gp = out.emplace_back();
    gp.room = room;
    ps::OrbitParams base = sweep.base;
    base.room = room;
    gp.map = ps::window_map(base, sweep.spec, ps::MapAxis::Frequency, sweep.map_axis, sweep.window,
                            stop_between_searches);
    if (!attractor) continue;
    for (const auto& mp : gp.map.points) {
      if (!std::binary_search(sweep.frequencies.begin(), sweep.frequencies.end(), mp.axis_value)) continue;
      std::vector<ps::AttractorWindow>& windows = gp.attractor[mp.axis_value];
      for (const auto& w : mp.species) {
        stop_between_searches(0.0);
        ps::OrbitParams p = mp.params;
        p.restitution = w.species.restitution;
        ps::WindowReport report;
        report.stable = w.stable;
        report.unique = w.unique;
        windows.push_back(report.unique.empty()
                              ? ps::AttractorWindow{}
                              : ps::unique_attractor_window(p, report, sweep.attractor.basin,
                                                            sweep.attractor.probe_step, sweep.attractor.resolution,
                                                            [&](double fraction) { progress.update(done + fraction); }));
        gp.basin_checks += windows.back().basin_checks;
        progress.update(++done);
      }
    }
  }
  progress.finish();
  return out;
}

// The points, the outputs and the summary of a sweep whose runs are all in `results`.
void finish_sweep(const SceneDocument& doc, const Sweep& sweep, const PhaseFlags& flags, const Invocation& invocation,
                  const Results& results, const SweepRuns& runs, const Prediction& prediction,
                  double predict_seconds) {
  const SimulateScene& scene = sweep.scene;
  const std::vector<Point> points =
      make_points(sweep.frequencies, sweep.amplitudes, scene.runs, results,
                  PointInputs{prediction, sweep.slices, sweep.base, sweep.spec, scene.system, sweep.verdict.threshold});
  OutputBatch batch(scene.output_dir);
  const auto written = write_sweep_outputs(doc, sweep, points, prediction, flags, invocation, batch);
  print_sweep_summary(sweep, points, results, runs, prediction, predict_seconds);
  print_written(written, batch);
}

void run_phase_diagram(const PhaseFlags& flags, const Invocation& invocation) {
  const std::vector<std::string> species = scene_species(flags.scene);
  const auto schema = phase_diagram_schema(species);
  if (flags.scene_keys) {
    std::cout << format_schema(*schema);
    return;
  }
  std::optional<ShardOptions> shard;
  if (!flags.shard.empty()) {
    shard = ShardOptions::parse(flags.shard);
    if (launched_ranks() > 1)
      throw InputError(fmt::format("--shard {}: a shard runs in one process; under mpirun run the whole grid "
                                   "(without --shard)",
                                   flags.shard));
  }
  const SceneDocument doc = load_scene(flags.scene, *schema, flags.keys, flags.observe, kOutputs);
  const Sweep sweep = read_sweep(doc, flags);
  const SimulateScene& scene = sweep.scene;
  // SIGTERM, SIGINT, SIGHUP: a checkpoint, then exit 75. (In force before the lock file is
  // made, so that a run seen to hold the folder is one a signal stops at a checkpoint.)
  const StopSignals stop_signals;
  MpiWorld* const world = shard ? nullptr : MpiWorld::get();
  if (world && !world->coordinator()) {
    serve_sweep(sweep, *world);  // no file of its own: rank 0 writes
    return;
  }
  if (shard) {
    // Only the shard's own folder: the shards of one sweep run at once beside each other.
    const fs::path folder = checkpoint_path(sweep, shard).parent_path();
    const std::vector<FolderLock> locks = lock_folders({{folder, "output.dir", "--out"}});
    Results results;
    const SweepRuns runs = run_sweep(sweep, flags, shard, nullptr, results);
    fmt::print("{}: shard {}/{}: {} runs simulated in {}, {} from its file, in {} (no points or figure: join the "
               "shards with `syncseg phase-diagram merge {} <shard folders or files>`)\n",
               scene.name, shard->index, shard->count, runs.todo.size(), format_duration(runs.wall), runs.reused,
               checkpoint_path(sweep, shard).string(), flags.scene);
    return;
  }
  // Before anything is written: one run per folder (its outputs and its checkpoint's).
  const std::vector<FolderLock> locks = lock_folders({{scene.output_dir, "output.dir", "--out"},
                                                      {scene.checkpoint.parent_path(), "run.checkpoint", ""}});

  const auto tp = Clock::now();
  // No run has started during the prediction, so the checkpoint is as it was.
  const Prediction prediction = predict(
      sweep, flags, flags.resume ? "the checkpoint is unchanged; resume with --resume" : "nothing was run or written");
  const double predict_seconds = std::chrono::duration<double>(Clock::now() - tp).count();

  Results results;  // every finished run, this grid's and (from the checkpoint) others'
  const SweepRuns runs = run_sweep(sweep, flags, std::nullopt, world, results);
  std::error_code ec;
  // Removed only when asked (run.keep_checkpoint = false) and only if it is this sweep's
  // (with run.checkpoints = false a checkpoint found there is someone else's); after the
  // outputs are written (finish_sweep throws before that on a failure).
  finish_sweep(doc, sweep, flags, invocation, results, runs, prediction, predict_seconds);
  if (!scene.keep_checkpoint && scene.write_checkpoints) fs::remove(scene.checkpoint, ec);
  remove_checkpoint_temporaries(scene.checkpoint);
}

// The shard files named on the command line: a file as it is; a folder, its shard.bin and
// every shard-*/shard.bin in it.
std::vector<fs::path> shard_files(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  for (const auto& input : inputs) {
    const fs::path p(input);
    std::error_code ec;
    if (!fs::is_directory(p, ec)) {
      if (!fs::exists(p, ec)) throw InputError(fmt::format("merge: {}: no such file or folder", input));
      files.push_back(p);
      continue;
    }
    std::vector<fs::path> found;
    if (fs::exists(p / kShardFile, ec)) found.push_back(p / kShardFile);
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_directory() && e.path().filename().string().rfind("shard-", 0) == 0 && fs::exists(e.path() / kShardFile))
        found.push_back(e.path() / kShardFile);
    if (found.empty())
      throw InputError(fmt::format("merge: {}: a folder without shard files ({} or shard-k-of-n/{})", input, kShardFile,
                                   kShardFile));
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

// `phase-diagram merge`: the shards' runs joined, then the outputs of a one-process sweep.
void run_merge(const PhaseFlags& flags, const Invocation& invocation) {
  const auto schema = phase_diagram_schema(scene_species(flags.scene));
  const SceneDocument doc = load_scene(flags.scene, *schema, flags.keys, flags.observe, kOutputs);
  const Sweep sweep = read_sweep(doc, flags);
  const SimulateScene& scene = sweep.scene;
  const std::string fingerprint = run_fingerprint(scene);
  Results results;
  std::map<RunKey, fs::path> source;
  const std::vector<fs::path> files = shard_files(flags.shards);
  for (const auto& file : files) {
    // restore refuses a shard of another scene, naming the file and the first difference.
    for (auto& [key, r] : restore(fingerprint, read_checkpoint_file(file, CheckpointKind::PhaseDiagram), file,
                                  "refusing the shard: merge only the shards of this scene, with the key flags they ran "
                                  "with")) {
      if (const auto at = source.find(key); at != source.end())
        throw InputError(fmt::format("merge: the run {} is in both {} and {}: merge each shard once", run_name(key),
                                     at->second.string(), file.string()));
      source.emplace(key, file);
      results.emplace(key, std::move(r));
    }
  }
  std::vector<std::string> missing;
  std::size_t grid_runs = 0;
  for (const Task& t : sweep_tasks(sweep, std::nullopt)) {
    ++grid_runs;
    if (!results.count(t.key())) missing.push_back(run_name(t.key()));
  }
  constexpr std::size_t kNamedMissing = 5;  // enough to tell which shard is missing
  if (!missing.empty())
    throw InputError(fmt::format("merge: {} of the grid's {} runs are in none of the {} shard files: {}{}; run (or "
                                 "--resume) the shards that hold them, then merge again",
                                 missing.size(), grid_runs, files.size(),
                                 join(std::vector<std::string>(missing.begin(),
                                                               missing.begin() + std::ptrdiff_t(std::min(
                                                                                     missing.size(), kNamedMissing))),
                                      ", "),
                                 missing.size() > kNamedMissing ? ", ..." : ""));
  const StopSignals stop_signals;
  const std::vector<FolderLock> locks = lock_folders({{scene.output_dir, "output.dir", "--out"}});
  const auto tp = Clock::now();
  const Prediction prediction = predict(sweep, flags, "nothing was written");
  const double predict_seconds = std::chrono::duration<double>(Clock::now() - tp).count();
  SweepRuns runs;
  runs.reused = grid_runs;
  std::cerr << fmt::format("merge: {} runs from {} shard files\n", grid_runs, files.size());
  finish_sweep(doc, sweep, flags, invocation, results, runs, prediction, predict_seconds);
}

}  // namespace

namespace {
// The flags that set scene keys, shared by phase-diagram and its merge (which must name the
// same runs to accept the shards).
void add_key_flags(CLI::App& sub, PhaseFlags& flags) {
  SceneFlags& keys = flags.keys;
  keys.value<std::vector<double>>(sub, "--frequencies", "grid.frequencies", "(comma-separated)");
  keys.value<std::vector<double>>(sub, "--amplitudes", "grid.amplitudes", "(comma-separated)");
  keys.value<double>(sub, "--t-end", "run.t_end", "simulated time of each run");
  keys.value<std::int64_t>(sub, "--runs", "run.runs", "independent seeds per point");
  keys.value<std::int64_t>(sub, "--seed", "system.seed", "seed of the first run of every point");
  keys.value<std::int64_t>(sub, "--beads", "system.beads", "total beads (shared by fraction)");
  keys.toggle(sub, "--attractor", "--no-attractor", "attractor.enabled",
              "the prediction's unique-attractor level (default off: seconds a species x frequency)");
  sub.add_option("--observe", flags.observe, "add outputs: figure")->delimiter(',');
  sub.add_flag("--no-figures", flags.no_figures, "skip the PNG (and the need for gnuplot)");
  keys.value<std::string>(sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub.add_flag("-q,--quiet", flags.quiet, "no progress line on stderr");
}
}  // namespace

void register_phase_diagram(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<PhaseFlags>();
  CLI::App* sub = app.add_subcommand(
      "phase-diagram",
      "The paper's Fig. 7 by simulation: the many-bead bilayer at every (f, Gamma) of a grid, each run's "
      "segregated/mixed verdict against random relabellings, set against the predicted PS regions (unique period-1 "
      "level). Runs in parallel (--jobs, or MPI ranks under mpirun, or --shard k/n then `merge`); checkpointed as "
      "runs finish (--resume reuses finished runs).");
  sub->add_option("scene", flags->scene, "scene file (TOML), e.g. data/scenes/fig7.toml; see --scene-keys");
  sub->add_flag("--resume", flags->resume, "reuse the finished runs in the scene's checkpoint (run.checkpoint)");
  flags->keys.flag(*sub, "--keep-checkpoint", "run.keep_checkpoint",
                   "= true (the default): keep the checkpoint (every finished run) after the sweep");
  sub->add_option("--jobs", flags->jobs, "threads running points at once (0: one per core; the results are the same)");
  sub->add_option("--shard", flags->shard,
                  "k/n: run only share k of n of the grid's runs into <output.dir>/shard-k-of-n/shard.bin (no "
                  "outputs; join the shards with `phase-diagram merge`)");
  add_key_flags(*sub, *flags);
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");

  auto merge_flags = std::make_shared<PhaseFlags>();
  CLI::App* merge = sub->add_subcommand(
      "merge",
      "Join the shards of a sweep (`phase-diagram --shard k/n`) into the outputs of a one-process sweep; refuses a "
      "shard of other runs, a run in two shards, and a grid with runs in none");
  merge->add_option("scene", merge_flags->scene, "the scene file the shards ran (with the same key flags)")->required();
  merge->add_option("shards", merge_flags->shards, "shard files, or folders holding shard-k-of-n/shard.bin")
      ->required();
  add_key_flags(*merge, *merge_flags);
  merge->callback([merge_flags, &invocation] { run_merge(*merge_flags, invocation); });
  sub->callback([flags, merge, &invocation] {
    if (merge->parsed()) return;  // the merge's own callback did the work
    run_phase_diagram(*flags, invocation);
  });
}

}  // namespace syncseg::tools
