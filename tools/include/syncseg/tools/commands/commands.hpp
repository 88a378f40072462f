#pragma once
// Every subcommand of `syncseg`, one file each, registered by main.cpp. A subcommand is
// thin: parse its flags, validate (scene + flags), call a library, write the outputs.
//
// Each register_<name> adds a CLI11 subcommand whose callback does the work; errors
// leave it as InputError (bad input, exit 2) or RunError (exit 1). The Invocation (the
// command line, for output headers) must outlive the parse.

#include <vector>

#include <CLI/CLI.hpp>

#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/scene/schema.hpp"
#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::tools {

/// `syncseg bounce [scene.toml] [flags]`: K beads in the dilute limit (Figs. 1 and 2).
void register_bounce(CLI::App& app, const Invocation& invocation);

/// `syncseg window [scene.toml] [flags]`: PS windows in Gamma at three levels, per species.
void register_window(CLI::App& app, const Invocation& invocation);
/// The schema of a `syncseg window` scene (the Python module's window() checks its keywords by it).
const TableSpec& window_scene_schema();

/// `syncseg orbit [scene.toml] [flags]`: every period-1 orbit at one Gamma.
void register_orbit(CLI::App& app, const Invocation& invocation);
/// The schema of a `syncseg orbit` scene, and what the subcommand reads from a checked one
/// (the Python module's orbit() reads its keywords so, for the CLI's messages).
const TableSpec& orbit_scene_schema();
struct OrbitScene {
  ps::OrbitParams base;  ///< f, H, g (each species sets its restitution)
  double gamma = 0.0;
  std::vector<PsSpecies> species;
  ps::OrbitSolverOptions options;
};
OrbitScene read_orbit_scene(const SceneDocument& doc);

/// `syncseg windows-map [scene.toml] [flags]`: the windows over f, H or g; Fig. 7; closed-form accuracy.
void register_windows_map(CLI::App& app, const Invocation& invocation);
/// The schema of a `syncseg windows-map` scene, and its physics as the subcommand reads a
/// checked one (the Python module's window_map() and closed_forms() read their keywords so).
const TableSpec& windows_map_scene_schema();
struct WindowsMapScene {
  ps::OrbitParams base;  ///< f, H, g (each species sets its restitution; the axis its parameter)
  std::vector<PsSpecies> species;
  ps::MapAxis axis = ps::MapAxis::Frequency;
  std::vector<double> values;  ///< ascending, without repeats
  ps::WindowOptions options;
};
WindowsMapScene read_windows_map_scene(const SceneDocument& doc);

/// `syncseg fig3 [scene.toml] [flags]`: plate phases at the impacts against Gamma (paper Fig. 3).
void register_fig3(CLI::App& app, const Invocation& invocation);

/// `syncseg simulate [scene.toml] [--resume] [flags]`: the many-bead bilayer (Figs. 4, 5, 6).
void register_simulate(CLI::App& app, const Invocation& invocation);

/// `syncseg phase-diagram [scene.toml] [--resume] [--jobs N]`: Fig. 7 by simulation, against the prediction.
void register_phase_diagram(CLI::App& app, const Invocation& invocation);

/// `syncseg bench <what>`: the group of benchmarks (commands/bench/).
void register_bench(CLI::App& app, const Invocation& invocation);
/// `syncseg bench core`: first-contact solves/s and one-bead collisions/s with the error achieved.
void register_bench_core(CLI::App& bench, const Invocation& invocation);
/// `syncseg bench ps`: one exact window and the Fig. 7 map against brute-force Gamma scans.
void register_bench_ps(CLI::App& bench, const Invocation& invocation);
/// `syncseg bench edmd`: events/s and collisions/s of the event-driven simulator against N.
void register_bench_edmd(CLI::App& bench, const Invocation& invocation);
/// `syncseg bench python`: the Python module's call overhead against the C++ calls it wraps.
void register_bench_python(CLI::App& bench, const Invocation& invocation);
/// `syncseg bench sweep`: a phase-diagram sweep's cost on threads and MPI ranks, projected to 1000 ranks.
void register_bench_sweep(CLI::App& bench, const Invocation& invocation);

/// `syncseg report <what>`: reports on the toolkit itself (commands/report/).
void register_report(CLI::App& app, const Invocation& invocation);

}  // namespace syncseg::tools
