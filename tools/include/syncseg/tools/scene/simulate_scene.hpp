#pragma once
// The scene of `syncseg simulate`: the many-bead bilayer of the paper (edmd::Simulation),
// its run (end time, independent seeds, checkpoints, invariant checks) and the [observe]
// table, whose sub-tables the observers' bindings (observers/) declare and read. Defaults
// are the paper's: 3136 beads, half A (ε 0.5) and half B (ε 0.8), L = 60, H = 0.5, Γ = 0.1,
// f = 50, g = 980, ε_AA 0.5, ε_BB 0.8, ε_AB 0.7. `syncseg simulate --scene-keys` prints
// the schema; data/scenes/fig4.toml, fig5.toml, fig6_*.toml are examples.
//
// The [pairs] table holds one key per pair of the scene's species ("AB = 0.7"), so the
// schema depends on the species the scene names: simulate_scene_schema(species).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "syncseg/edmd/params.hpp"
#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/schema.hpp"

namespace syncseg::tools {

/// Events a run processes between looks at its progress line (and, in a sweep, at whether
/// to give up): ~1 s at the simulator's rates, however long a chunk of simulated time is.
inline constexpr std::uint64_t kEventsBetweenProgress = std::uint64_t(1) << 20;

struct FigureRequestOptions {
  bool enabled = true;
  FigureOptions figure;
};

/// An observer table's figure keys: `figure` (draw `what`) and the looks of figure_keys.
std::vector<KeySpec> figure_request_keys(std::int64_t width, std::int64_t height, const std::string& what);
/// Those keys of `table`, as read.
FigureRequestOptions read_figure_request(const SceneDocument& doc, const std::string& table);

struct SimulateScene {
  std::string name, description;
  std::filesystem::path file;        ///< empty when run from flags and defaults
  std::filesystem::path output_dir;  ///< out/<name> unless [output] dir says otherwise
  edmd::SystemParams system;         ///< the first run's (seed = system.seed; run k uses seed + k)

  double t_end = 90.0;
  int runs = 1;
  double checkpoint_interval = 4.5;   ///< resolved (0 in the scene: t_end / 20)
  bool write_checkpoints = true;
  bool keep_checkpoint = false;
  std::filesystem::path checkpoint;   ///< resolved path
  double invariant_interval = 9.0;    ///< resolved (0 in the scene: t_end / 10)
  double invariant_tolerance = 1e-9;

  /// Keys whose value an observer's reader resolved ("observe.snapshots.times" without the
  /// times beyond run.t_end): the output headers and the fingerprint show these values.
  std::map<std::string, std::string> resolved;

  /// Every key with its effective (resolved) value and unit, for output headers.
  Metadata metadata;
  /// What a checkpoint must match to be resumed: every value that shapes the run, one
  /// "key = value" line each (output locations, figure looks and the description excluded).
  std::string fingerprint;
  /// Notes for stderr about what the reader resolved (e.g. snapshots beyond a --t-end).
  std::vector<std::string> notes;

  std::size_t species_count() const noexcept { return system.restitution.size(); }
  const std::string& species_name(std::size_t s) const { return system.restitution.species[s]; }
};

/// The species a scene file names in its [species] table (sorted, as the reader lists
/// them), or the default A, B when it names none (or there is no file).
std::vector<std::string> scene_species(const std::filesystem::path& file);

/// Simulate: a `syncseg simulate` scene. PhaseDiagram: the bilayer part of a
/// `syncseg phase-diagram` scene: no [drive] (each point of the sweep sets it), a [verdict]
/// table instead of [observe.*] (the segregation observer that each run always has), no
/// checkpoint_interval (the sweep checkpoints between runs), an empty [observe] table for
/// the sweep's own outputs, and t_end 20 by default.
enum class SceneFlavour { Simulate, PhaseDiagram };

/// The declared keys of a scene whose species are `species`. `observer_tables` are the
/// observers' own (observers/: one binding each): Simulate, the [observe.<name>] tables;
/// PhaseDiagram, the tables that stand for the segregation observer ([verdict]), after [run].
std::shared_ptr<const TableSpec> simulate_scene_schema(const std::vector<std::string>& species, SceneFlavour flavour,
                                                       const std::vector<TableSpec>& observer_tables);

/// Read a checked document (doc.check(*simulate_scene_schema(...)) first). Physics is
/// validated by edmd's validate(); errors are InputError at the key. `read_observers` reads
/// the observers' tables (each binding's, in observers/) once the scene's own keys are read,
/// before the output headers (scene.metadata, which show what it put in scene.resolved).
/// PhaseDiagram: the drive is left at the paper's (the caller sets it per point and
/// validates), and no derived drive values are added to the metadata.
SimulateScene read_simulate_scene(const SceneDocument& doc, SceneFlavour flavour,
                                  const std::function<void(SimulateScene&)>& read_observers);

/// Only the system a checked Simulate scene describes ([system], [drive], [species.*],
/// [pairs]), read and validated as read_simulate_scene reads it, without the run, its
/// outputs or its observers: so nothing about output folders is checked (the Python
/// module's keyword-built Simulation).
edmd::SystemParams read_simulate_system(const SceneDocument& doc);

}  // namespace syncseg::tools
