// `syncseg simulate <scene> [--resume]`: the many-bead bilayer of the paper
// (edmd::Simulation), Figs. 4, 5 and 6. Runs `run.runs` independent seeds to `run.t_end`
// in chunks of simulated time (Simulation::run_until; splitting the calls does not change
// the trajectory), with progress and an ETA on stderr, invariant checks every
// `run.invariant_checks`, and a checkpoint every `run.checkpoint_interval`: at each
// checkpoint time the simulation is synchronised (whether or not the checkpoint is
// written), so that a run killed at any instant and resumed with --resume ends bit for
// bit where the uninterrupted run ends. Outputs are written at the end, all or nothing.
// SIGTERM, SIGINT or SIGHUP stop the run at its next chunk end or event-budget pause with a
// checkpoint of the state reached and exit 75 (cli/signals.hpp); the output folder is
// locked for the run's life (run/folder_lock.hpp).

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"

#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/signals.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/commands/simulate/outputs.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/io/xyz.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/run/checkpoint.hpp"
#include "syncseg/tools/run/folder_lock.hpp"
#include "syncseg/tools/run/simulate_run.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct SimulateFlags {
  std::string scene;
  bool resume = false, no_figures = false, quiet = false, scene_keys = false;
  std::vector<std::string> observe;
  SceneFlags keys;  ///< the flags that set scene keys
};

// ---- checkpoints -----------------------------------------------------------------------

std::string checkpoint_payload(const SimulateScene& scene, const SceneObservers& observers, const SimulateState& state,
                               const edmd::Simulation* sim, double wall_seconds) {
  BinaryWriter w;
  w.put_string(scene.fingerprint);
  w.put(std::uint32_t(scene.runs));
  w.put(state.run);
  w.put(state.next_checkpoint);
  w.put(state.next_check);
  w.put(state.checks_passed);
  w.put(state.max_overlap);
  w.put(state.max_penetration);
  w.put(wall_seconds);
  w.put(std::uint64_t(state.completed.size()));
  for (const auto& r : state.completed) {
    w.put(r.seed);
    w.put(r.time);
    w.put(r.counters);
    w.put_beads(r.final_state);
  }
  observers.save(w);
  std::string simulation;
  if (sim) {
    std::ostringstream out(std::ios::binary);
    sim->save(out);
    simulation = out.str();
  }
  w.put_string(simulation);
  return w.take();
}

// Restores `state` from a checkpoint payload; returns the current run's Simulation blob.
std::string restore(const SimulateScene& scene, SceneObservers& observers, SimulateState& state,
                    const std::string& payload, const fs::path& path) {
  BinaryReader r(payload);
  try {
    const std::string fingerprint = r.get_string();
    if (fingerprint != scene.fingerprint)
      throw InputError(fmt::format("{}: the checkpoint was written for another scene ({}); refusing to resume: run "
                                   "without --resume to start afresh",
                                   path.string(), fingerprint_difference(fingerprint, scene.fingerprint)));
    const auto runs = r.get<std::uint32_t>();
    if (runs != std::uint32_t(scene.runs)) throw std::runtime_error("run count differs");
    state.run = r.get<std::uint32_t>();
    state.next_checkpoint = r.get<std::uint64_t>();
    state.next_check = r.get<std::uint64_t>();
    state.checks_passed = r.get<std::int64_t>();
    state.max_overlap = r.get<double>();
    state.max_penetration = r.get<double>();
    state.wall_before = r.get<double>();
    const auto completed = r.get<std::uint64_t>();
    if (completed != state.run || state.run >= runs) throw std::runtime_error("corrupt run index");
    state.completed.resize(completed);
    for (auto& rec : state.completed) {
      rec.seed = r.get<std::uint64_t>();
      rec.time = r.get<double>();
      rec.counters = r.get<edmd::Counters>();
      rec.final_state = r.get_beads();
    }
    observers.start(scene, state.run);
    observers.load(scene, r, state.run);
    std::string simulation = r.get_string();
    if (!r.done()) throw std::runtime_error("trailing data");
    return simulation;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a usable checkpoint ({}); run without --resume to start afresh",
                                 path.string(), e.what()));
  }
}

// ---- the runs --------------------------------------------------------------------------

struct RunTotals {
  edmd::Counters at_start;  // counters already done when this process started (resume)
  double wall = 0.0;        // this process
  std::size_t bytes = 0;    // Simulation::bytes() of the last run
  std::int64_t checkpoints_written = 0;
  bool resumed = false;
};

edmd::Counters sum(const edmd::Counters& a, const edmd::Counters& b) {
  edmd::Counters c = a;
  return c += b;
}

void check_invariants(const SimulateScene& scene, SimulateState& state, const edmd::Simulation& sim) {
  const edmd::InvariantReport report = sim.check_invariants(scene.invariant_tolerance);
  state.max_overlap = std::max(state.max_overlap, report.max_overlap);
  state.max_penetration = std::max(state.max_penetration, report.max_plate_penetration);
  if (!report.ok())
    throw RunError(fmt::format("invariant check failed in run {} at t = {} (tolerance {}): {}", state.run + 1,
                               format_number(sim.time()), format_number(scene.invariant_tolerance), report.report()));
  ++state.checks_passed;
}

// A tick of the progress line: about 200 per run, on a fixed grid of simulated time.
double progress_tick(const SimulateScene& scene) { return scene.t_end / 200.0; }

// On SIGTERM, SIGINT or SIGHUP (seen at the next event-budget pause or chunk end): a
// checkpoint of the state reached, as it is (not synchronised: a checkpoint holds every
// pending event, and the resumed run goes on exactly as this one would have), then exit 75.
[[noreturn]] void interrupted(int signal, const SimulateScene& scene, const SceneObservers& observers,
                              const SimulateState& state, const edmd::Simulation& sim, double wall_seconds) {
  std::string where = fmt::format("run {} of {} at t = {}", state.run + 1, scene.runs, format_number(sim.time()));
  if (!scene.write_checkpoints)
    throw InterruptedError(fmt::format("interrupted by {} in {}: no checkpoint (run.checkpoints = false); nothing to "
                                       "resume",
                                       signal_name(signal), where));
  write_checkpoint_file(scene.checkpoint, CheckpointKind::Simulate,
                        checkpoint_payload(scene, observers, state, &sim, wall_seconds));
  throw InterruptedError(fmt::format("interrupted by {} in {}: checkpoint written to {}; resume with --resume",
                                     signal_name(signal), where, scene.checkpoint.string()));
}

RunTotals run_all(const SimulateScene& scene, SceneObservers& observers, SimulateState& state,
                  std::optional<std::string> simulation_blob, bool quiet) {
  RunTotals totals;
  totals.resumed = simulation_blob.has_value();
  const auto t0 = Clock::now();
  const double period = scene.system.period();
  const double periods_per_run = scene.t_end / period;
  Progress progress(fmt::format("simulate {}", scene.name), periods_per_run * scene.runs, "periods",
                    ProgressOptions{.quiet = quiet});
  for (const auto& r : state.completed) totals.at_start = sum(totals.at_start, r.counters);
  const double end_slack = scene.t_end * (1.0 - 1e-12);
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  for (; state.run < std::uint32_t(scene.runs); ++state.run) {
    edmd::SystemParams params = scene.system;
    params.seed += state.run;
    edmd::Simulation sim(params);
    observers.attach(scene, sim, state.run);
    if (simulation_blob && !simulation_blob->empty()) {
      std::istringstream in(*simulation_blob, std::ios::binary);
      try {
        sim.load(in);
      } catch (const std::exception& e) {
        throw InputError(fmt::format("{}: the simulation state does not load: {}", scene.checkpoint.string(), e.what()));
      }
      totals.at_start = sum(totals.at_start, sim.counters());
    }
    simulation_blob.reset();

    // Chunks end at the run's end, checkpoint times, invariant checks and progress ticks,
    // each on its own fixed grid of simulated time (indices, not times, are advanced: a
    // run_until(t) may end a rounding below t).
    const double tick = progress_tick(scene);
    std::uint64_t next_tick = std::uint64_t(std::floor(sim.time() / tick)) + 1;
    bool checked_at_end = false;
    const auto stop_if_signalled = [&] {
      if (const int signal = stop_signal(); signal != 0)
        interrupted(signal, scene, observers, state, sim, state.wall_before + elapsed());
    };
    while (true) {
      if (sim.time() >= scene.t_end) break;
      stop_if_signalled();
      // A checkpoint, check or tick within a rounding of t_end is at t_end: a sample due at
      // t_end is then taken at t_end itself, not an ulp before (k * (t_end / n) can come out
      // short). (No checkpoint is synchronised at t_end either way.)
      const auto on_grid = [&](double t) { return t >= end_slack ? scene.t_end : t; };
      const double t_checkpoint = on_grid(double(state.next_checkpoint) * scene.checkpoint_interval);
      const double t_check = on_grid(double(state.next_check) * scene.invariant_interval);
      const double t_tick = on_grid(double(next_tick) * tick);
      const double target = std::min({scene.t_end, t_checkpoint, t_check, t_tick});
      edmd::RunStatus status;
      while ((status = sim.run_until(target, kEventsBetweenProgress)) == edmd::RunStatus::Paused) {
        stop_if_signalled();
        progress.update(state.run * periods_per_run + sim.time() / period);
      }
      if (status != edmd::RunStatus::Completed)
        throw RunError(fmt::format("run {} stopped at t = {}: {}", state.run + 1, format_number(sim.time()),
                                   sim.report()));
      if (target == t_checkpoint) {
        ++state.next_checkpoint;
        if (t_checkpoint < end_slack) {
          // Synchronised at every checkpoint time, written or not: the trajectory is the same.
          sim.synchronise();
          if (scene.write_checkpoints) {
            write_checkpoint_file(scene.checkpoint, CheckpointKind::Simulate,
                                  checkpoint_payload(scene, observers, state, &sim, state.wall_before + elapsed()));
            ++totals.checkpoints_written;
          }
        }
      }
      if (target == t_check) {
        ++state.next_check;
        check_invariants(scene, state, sim);
        checked_at_end = target >= scene.t_end;
      }
      if (target == t_tick) ++next_tick;
      progress.update(state.run * periods_per_run + sim.time() / period);
      if (target >= scene.t_end) break;
    }
    if (!checked_at_end) check_invariants(scene, state, sim);
    RunRecord rec;
    rec.seed = params.seed;
    rec.time = sim.time();
    rec.counters = sim.counters();
    rec.final_state = beads_by_id(sim);
    state.completed.push_back(std::move(rec));
    totals.bytes = sim.bytes();
    state.next_checkpoint = 1;
    state.next_check = 1;
    // Between runs: a checkpoint that starts the next run afresh.
    if (state.run + 1 < std::uint32_t(scene.runs) && scene.write_checkpoints) {
      ++state.run;
      write_checkpoint_file(scene.checkpoint, CheckpointKind::Simulate,
                            checkpoint_payload(scene, observers, state, nullptr, state.wall_before + elapsed()));
      ++totals.checkpoints_written;
      --state.run;
    }
  }
  progress.finish();
  totals.wall = elapsed();
  return totals;
}

// ---- summary ---------------------------------------------------------------------------

std::string count(std::int64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

void print_summary(const SimulateScene& scene, const SceneObservers& observers, const SimulateState& state,
                   const RunTotals& totals) {
  const auto& p = scene.system;
  std::vector<std::string> species;
  for (std::size_t s = 0; s < scene.species_count(); ++s)
    species.push_back(fmt::format("{} {} (ε {})", scene.species_name(s), p.counts[s], format_number(p.restitution.plate[s])));
  fmt::print("{}: bilayer of {} beads ({}), L = {}, H = {}, Γ = {}, f = {}, g = {}; t = 0 to {}, {} run{} (seed {}{})\n",
             scene.name, p.total(), join(species), format_number(p.box), format_number(p.room),
             format_number(p.drive.amplitude), format_number(p.drive.frequency), format_number(p.gravity),
             format_number(scene.t_end), scene.runs, scene.runs == 1 ? "" : "s", p.seed,
             scene.runs == 1 ? "" : fmt::format("..{}", p.seed + std::uint64_t(scene.runs - 1)));
  edmd::Counters c;
  for (const auto& r : state.completed) c = sum(c, r.counters);
  fmt::print("  events: {} (pair {}, bottom {}, top {}, cell {}, lift-off {}, recheck {}, stale {})\n", count(c.events()),
             count(c.pair), count(c.bottom), count(c.top), count(c.cell), count(c.liftoff), count(c.recheck),
             count(c.stale));
  const double events = double(c.events() - totals.at_start.events());
  const double collisions = double(c.collisions() - totals.at_start.collisions());
  const double wall = std::max(totals.wall, 1e-9);
  fmt::print("  speed: {:.4g} events/s, {:.4g} collisions/s (pair + plate); wall time {}{}\n", events / wall,
             collisions / wall, format_duration(totals.wall),
             totals.resumed ? fmt::format(" since the resume ({} in all)", format_duration(state.wall_before + totals.wall))
                            : "");
  fmt::print("  TC model: {} pair and {} plate collisions made elastic; {} rides on a plate, {} pair collisions "
             "with a riding bead\n",
             count(c.tc_pair), count(c.tc_plate), count(c.ride_starts), count(c.held_pair));
  // Most collisions elastic by TC: beads pressed on one another, which is what a slow run
  // of such a scene spends its events on; say so rather than leave the user guessing.
  if (c.pair > 0 && 2 * c.tc_pair > c.pair)
    fmt::print("  note: TC made {:.0f}% of the pair collisions elastic: beads pressed on one another (ε near 0, or "
               "Γω² < g) are resolved as chains of micro-collisions, the events this run spent most on "
               "(edmd/README.md, \"Pressed contacts\")\n",
               100.0 * double(c.tc_pair) / double(c.pair));
  if (c.contact_failures > 0) fmt::print("  CONTACT SOLVER FAILURES: {}\n", c.contact_failures);
  fmt::print("  invariant checks: {} passed (tolerance {}; deepest overlap {:.3g}, deepest plate penetration {:.3g})\n",
             state.checks_passed, format_number(scene.invariant_tolerance), state.max_overlap, state.max_penetration);
  fmt::print("  memory: {:.1f} bytes per bead ({} in all)\n", double(totals.bytes) / double(p.total()),
             count(std::int64_t(totals.bytes)));
  fmt::print("  checkpoints: {} written this process{}\n", totals.checkpoints_written,
             scene.write_checkpoints ? fmt::format(" every {} time units", format_number(scene.checkpoint_interval))
                                     : " (run.checkpoints = false)");
  for (const auto& line : observers.summary(scene)) fmt::print("  {}\n", line);
}

// ---- the subcommand --------------------------------------------------------------------

void run_simulate(const SimulateFlags& flags, const Invocation& invocation) {
  const std::vector<std::string> species = scene_species(flags.scene);
  const auto schema = simulate_schema(species);
  if (flags.scene_keys) {
    std::cout << format_schema(*schema);
    return;
  }
  const SceneDocument doc = load_scene(flags.scene, *schema, flags.keys, flags.observe, observer_names());
  SimulateSetup setup = read_simulate(doc);
  const SimulateScene& scene = setup.scene;
  SceneObservers& observers = setup.observers;

  std::optional<fs::path> gnuplot;
  if (observers.any_figure() && !flags.no_figures) {
    for (const auto* binding : observer_bindings())
      if (const std::string table = binding->table_path(); doc.has(table) && doc.boolean(table + ".figure")) {
        gnuplot = require_gnuplot(doc, table);
        break;
      }
  }

  // SIGTERM, SIGINT, SIGHUP: a checkpoint, then exit 75. (In force before the lock file is
  // made, so that a run seen to hold the folder is one a signal stops at a checkpoint.)
  const StopSignals stop_signals;
  // Before anything is written: one run per folder (its outputs and its checkpoint's).
  const std::vector<FolderLock> locks = lock_folders({{scene.output_dir, "output.dir", "--out"},
                                                      {scene.checkpoint.parent_path(), "run.checkpoint", ""}});

  SimulateState state;
  std::optional<std::string> simulation_blob;
  if (flags.resume) {
    simulation_blob =
        restore(scene, observers, state, read_checkpoint_file(scene.checkpoint, CheckpointKind::Simulate), scene.checkpoint);
  } else {
    observers.start(scene, state.run);
    if (scene.write_checkpoints)
      note_checkpoint_replaced(scene.checkpoint, CheckpointKind::Simulate, "use --resume to continue it");
  }

  for (const auto& note : scene.notes) std::cerr << note << "\n";  // every check has passed: a bad input gives one line
  const RunTotals totals = run_all(scene, observers, state, std::move(simulation_blob), flags.quiet);

  Metadata metadata = run_metadata(invocation, scene.file.string());
  for (const auto& m : scene.metadata) metadata.push_back(m);
  OutputBatch batch(scene.output_dir);
  batch.track_as("simulate " + scene.name);
  write_simulate_outputs(scene, state, observers, metadata, batch, flags.no_figures ? std::nullopt : gnuplot);
  const auto written = batch.commit();

  std::error_code ec;
  const bool keep = scene.keep_checkpoint;
  // Only a checkpoint of this run's (written, or resumed from): with run.checkpoints = false
  // one found there is another run's.
  if (!keep && (scene.write_checkpoints || flags.resume)) fs::remove(scene.checkpoint, ec);
  remove_checkpoint_temporaries(scene.checkpoint);
  print_summary(scene, observers, state, totals);
  print_written(written, batch);
  if (keep && fs::exists(scene.checkpoint, ec)) fmt::print("kept {}\n", scene.checkpoint.string());
}

}  // namespace

void register_simulate(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "The many-bead bilayer between the vibrated plates, event by event (edmd::Simulation): snapshots (Fig. 5), "
      "collision angles (Fig. 4), plate phases and segregation (Fig. 6), as the scene's [observe] asks. "
      "Checkpointed; --resume continues a killed run to the same final state, bit for bit.");
  sub->add_option("scene", flags->scene, "scene file (TOML), e.g. data/scenes/fig5.toml; see --scene-keys");
  sub->add_flag("--resume", flags->resume, "continue from the scene's checkpoint (run.checkpoint)");
  SceneFlags& keys = flags->keys;
  keys.flag(*sub, "--keep-checkpoint", "run.keep_checkpoint", "keep the last checkpoint after a successful run");
  keys.value<double>(*sub, "--t-end", "run.t_end", "simulated time of each run");
  keys.value<std::int64_t>(*sub, "--runs", "run.runs", "independent seeds");
  keys.value<std::int64_t>(*sub, "--seed", "system.seed", "seed of the first run");
  keys.value<std::int64_t>(*sub, "--beads", "system.beads", "total beads (shared by fraction)");
  keys.value<double>(*sub, "--gamma", "drive.amplitude", "plate amplitude Gamma");
  sub->add_option("--observe", flags->observe,
                  fmt::format("add observers: {} (comma-separated)", join(observer_names())))
      ->delimiter(',');
  sub->add_flag("--no-figures", flags->no_figures, "skip every PNG (and the need for gnuplot)");
  keys.value<std::string>(*sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_simulate(*flags, invocation); });
}

}  // namespace syncseg::tools
