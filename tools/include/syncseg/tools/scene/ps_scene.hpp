#pragma once
// What the ps_analysis subcommands (window, orbit, windows-map, fig3, bench ps) share:
// the scene keys of the one-bead physics without Γ ([drive] frequency, [gap] H, gravity,
// [species.<name>] restitution), the window search options, the basin check options, the
// flags that override them, and the JSON and text forms of orbits, multipliers and
// window ends.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/io/gnuplot.hpp"  // render_figure, for the figures of every subcommand
#include "syncseg/tools/io/json.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/scene/output_location.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_flags.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {

// ---- schema pieces -------------------------------------------------------------------

/// name, description, gravity.
std::vector<KeySpec> ps_root_keys(const std::string& what);
/// [drive]: frequency, and the amplitude when `amplitude` (the orbit scene: one Γ).
TableSpec ps_drive_table(bool amplitude, double default_amplitude = 0.1);
/// [gap]: H.
TableSpec ps_gap_table();
/// [species.<name>]: restitution in [0, 1).
TableSpec ps_species_table(std::vector<std::string> default_entries);
/// [window]: ps::WindowOptions (the searched Γ range and the scan's resolution).
TableSpec ps_window_table();
/// [attractor]: the unique-attractor level (ps::BasinOptions, probe step, resolution).
TableSpec ps_attractor_table(bool enabled_by_default);
/// [output]: dir (and csv, a switch, when `csv_switch`).
TableSpec ps_output_table(bool csv_switch);

// ---- reading -------------------------------------------------------------------------

struct PsSpecies {
  std::string name;
  double restitution = 0.5;
};

/// ε of every species; each species' parameters are validated by ps (OrbitParams::validate).
std::vector<PsSpecies> read_ps_species(const SceneDocument& doc, const ps::OrbitParams& base);
/// f, H, g (restitution left at its default); validated, errors at the scene key.
ps::OrbitParams read_orbit_params(const SceneDocument& doc);
ps::OrbitParams with_restitution(ps::OrbitParams params, double restitution);
/// The [window] search options; InputError at window.gamma_high when the search, which reaches
/// orbits up to 2 x gamma_high, would go beyond what double precision resolves against the
/// smallest gap searched, `room` (core::kMaxAmplitudeOverRoom x H; `room_key` names H).
ps::WindowOptions read_window_options(const SceneDocument& doc, double room, const std::string& room_key = "gap.H");

struct AttractorRequest {
  bool enabled = true;
  ps::BasinOptions basin;
  double probe_step = 2.5e-3;
  double resolution = 1e-3;
  int samples() const noexcept { return basin.velocity_samples * basin.phase_samples; }
};
AttractorRequest read_attractor_request(const SceneDocument& doc);

// ---- figures -------------------------------------------------------------------------

/// The keys of a figure table: width, height, keep_script, title.
std::vector<KeySpec> figure_keys(std::int64_t width, std::int64_t height);

struct FigureOptions {
  std::int64_t width = 1200, height = 800;
  bool keep_script = false;
  std::string title;  ///< "" for the subcommand's own
};
FigureOptions read_figure_options(const SceneDocument& doc, const std::string& table);

/// gnuplot on PATH; otherwise InputError at `table` (the figure's scene table).
std::filesystem::path require_gnuplot(const SceneDocument& doc, const std::string& table);

/// The first lines of every figure script: terminal, output, title.
std::string figure_preamble(const FigureOptions& figure, const std::string& default_output, const std::string& title);

// ---- flags ---------------------------------------------------------------------------

/// --eps, --H, --f, --g: the physics flags of every ps subcommand. --eps e1[,e2,...]: one
/// value per species of the scene, in order; without species in the scene they name new
/// species A, B, C, ...
void add_physics_flags(SceneFlags& keys, CLI::App& sub, bool with_frequency = true);

/// --gamma-range LOW,HIGH → <table>.gamma_low, <table>.gamma_high.
void add_gamma_range_flag(SceneFlags& keys, CLI::App& sub, const std::string& table, const std::string& help);

// ---- reports -------------------------------------------------------------------------

/// "fold", "pitchfork", "period_doubling", "grazing", "grazing_impact", "other_branch_fold",
/// "range_end", "none": BoundaryKind for scripts.
const char* kind_code(ps::BoundaryKind kind) noexcept;
/// Γω²/g (infinite at g = 0).
double peak_acceleration_over_g(const ps::OrbitParams& params, double gamma);

Json orbit_json(const ps::Orbit& orbit);
Json multipliers_json(const ps::Multipliers& m, double period);
/// What the orbit a window end carries is: "orbit" at the primary's own ends; at a unique-level
/// end that carries the other stable orbit, that orbit and what happens to it there, e.g.
/// "the other stable orbit, which disappears here as it grazes a plate". `high_end`: the
/// interval's upper end (the other orbit appears there as Γ rises) or its lower (it disappears).
std::string orbit_label(const ps::WindowEnd& end, bool high_end);
Json window_end_json(const ps::WindowEnd& end, const ps::OrbitParams& params, bool high_end);
Json interval_json(const ps::GammaInterval& interval, const ps::OrbitParams& params);

/// "φ1 = 1.2, φ2 = 4.4 rad; V = -36.6, V_top = 25.5; T1 = 0.0102 (0.5105 T), T2 = ..."
std::string orbit_text(const ps::Orbit& orbit, double period);
/// "λ = 0.99+0i, 0.06+0i; |λ|max = 0.99; condition numbers 1.2, 1.2; τ1 = 2.1 (105 T)"
std::string multipliers_text(const ps::Multipliers& m, double period);
/// "0.0524713680063 ± 6.9e-18" (12 significant digits, the bound in two).
std::string gamma_text(double gamma, double error);

}  // namespace syncseg::tools
