// `syncseg window`: the PS windows in Γ of each species at fixed (H, f, g), at the three
// levels of ps_analysis/README.md — stable and unique period-1 (ps::find_windows, every end
// a root of its own boundary condition, to ~1e-16) and unique attractor
// (ps::unique_attractor_window, a bisected basin check, to a stated resolution) — with the
// paper's closed forms beside them, the mechanism at each end, and the orbit and its
// multipliers there. A text report by default, `--json` for scripts, and optionally a CSV
// of the window ends.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/json.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kNaN;


struct WindowFlags {
  std::string scene;
  bool json = false, quiet = false, scene_keys = false;
  SceneFlags keys;  ///< the flags that set scene keys
};

struct SpeciesResult {
  PsSpecies species;
  ps::OrbitParams params;
  ps::WindowReport windows;
  std::optional<ps::AttractorWindow> attractor;
  ps::ClosedFormWindow closed;
  double window_seconds = 0.0, attractor_seconds = 0.0;

  // exact/closed - 1 at the three ends that have a closed form; NaN when there is no such
  // end, or when it is of another kind (e.g. the end of the searched range).
  double rel_gamma_min() const {
    return windows.stable && windows.stable->low.kind == ps::BoundaryKind::Fold
               ? windows.stable->low.gamma / closed.gamma_min - 1.0
               : kNaN;
  }
  double rel_gamma_max_unique() const {
    if (windows.unique.empty()) return kNaN;
    const auto& high = windows.unique.back().high;
    return high.kind == ps::BoundaryKind::OtherBranchFold || high.kind == ps::BoundaryKind::Pitchfork
               ? high.gamma / closed.gamma_max - 1.0
               : kNaN;
  }
  double rel_gamma_max_stable() const {
    return windows.stable && windows.stable->high.kind != ps::BoundaryKind::RangeEnd
               ? windows.stable->high.gamma / closed.gamma_max - 1.0
               : kNaN;
  }
  // The largest error bound at the ends of the reported windows.
  double window_error() const {
    double e = 0.0;
    if (windows.stable) e = std::max({e, windows.stable->low.error, windows.stable->high.error});
    for (const auto& u : windows.unique) e = std::max({e, u.low.error, u.high.error});
    return e;
  }
};

struct WindowRun {
  std::string name, description;
  ps::OrbitParams base;
  ps::WindowOptions options;
  AttractorRequest attractor;
  std::vector<SpeciesResult> species;
  double seconds = 0.0;
};

// ---- text report ---------------------------------------------------------------------

std::string relative(double x) { return std::isnan(x) ? "-" : fmt::format("{:+.4g}", x); }

void print_end(const std::string& label, const ps::WindowEnd& e, bool high_end, const ps::OrbitParams& p) {
  fmt::print("    {:<22} Γ = {}, Γω²/g = {:.4g}: {}\n", label, gamma_text(e.gamma, e.error),
             peak_acceleration_over_g(p, e.gamma), ps::to_string(e.kind));
  fmt::print("    {:<22}   {}: {}\n", "", orbit_label(e, high_end), orbit_text(e.orbit, p.period()));
  fmt::print("    {:<22}   {}\n", "", multipliers_text(e.multipliers, p.period()));
}

void print_text(const WindowRun& run) {
  const auto& b = run.base;
  fmt::print("{}: PS windows in Γ at H = {}, f = {}, g = {}; Γ searched in [{}, {}]\n", run.name, format_number(b.room),
             format_number(b.frequency), format_number(b.gravity), format_number(run.options.gamma_low),
             format_number(run.options.gamma_high));
  for (const auto& r : run.species) {
    const auto& w = r.windows;
    fmt::print("\nspecies {} (ε = {})\n", r.species.name, format_number(r.species.restitution));
    if (!w.stable) {
      fmt::print("  no PS window in {} <= Γ <= {}: no stable admissible period-1 orbit in that range\n",
                 format_number(run.options.gamma_low), format_number(run.options.gamma_high));
      fmt::print("  closed forms (the g = 0 limit): Γ_min = {:.12g}, Γ_max = {:.12g}\n", r.closed.gamma_min,
                 r.closed.gamma_max);
      fmt::print("  {} orbit evaluations, {:.3g} s\n", w.orbit_evaluations, r.window_seconds);
      continue;
    }
    fmt::print("  {:<18} {:.12g} < Γ < {:.12g}\n", "stable", w.stable->low.gamma, w.stable->high.gamma);
    if (w.unique.empty()) fmt::print("  {:<18} none (another stable period-1 orbit throughout)\n", "unique period-1");
    for (const auto& u : w.unique) fmt::print("  {:<18} {:.12g} < Γ < {:.12g}\n", "unique period-1", u.low.gamma, u.high.gamma);
    // The pieces no level counts (WindowReport::other_stable), and whether another stable
    // orbit (the primary's or another piece's) coexists with each.
    for (const auto& piece : w.other_stable()) {
      const bool alone = std::none_of(w.pieces.begin(), w.pieces.end(), [&](const ps::StablePiece& other) {
        const bool itself = other.low.gamma == piece.low.gamma && other.high.gamma == piece.high.gamma;
        return !itself && other.low.gamma < piece.high.gamma && piece.low.gamma < other.high.gamma;
      });
      fmt::print("  {:<18} {:.12g} < Γ < {:.12g}  (not the primary orbit's piece: {} at its low end, {} at its high "
                 "end; {})\n",
                 "other stable", piece.low.gamma, piece.high.gamma, ps::to_string(piece.low.kind),
                 ps::to_string(piece.high.kind),
                 alone ? "the only stable period-1 orbit there" : "overlaps another stable piece");
    }
    if (r.attractor) {
      const auto& a = *r.attractor;
      if (a.intervals.empty()) fmt::print("  {:<18} none found\n", "unique attractor");
      for (const auto& iv : a.intervals) {
        fmt::print("  {:<18} {:.6g} < Γ < {:.6g}  (± {}: bisected basin check)\n", "unique attractor", iv.low, iv.high,
                   format_number(iv.resolution));
        fmt::print("  {:<18}   below: {}\n  {:<18}   above: {}\n", "", iv.low_reason, "", iv.high_reason);
      }
      fmt::print("  {:<18} {} basin checks of {} initial conditions ({} x {} in V, φ), {:.3g} s\n", "", a.basin_checks,
                 run.attractor.samples(), run.attractor.basin.velocity_samples, run.attractor.basin.phase_samples,
                 r.attractor_seconds);
    } else {
      fmt::print("  {:<18} not computed (--attractor or [attractor] enabled = true)\n", "unique attractor");
    }
    fmt::print("  closed forms (the g = 0 limit, σ = {:.6g}): Γ_min = {:.12g}, Γ_max = {:.12g}\n", r.closed.sigma,
               r.closed.gamma_min, r.closed.gamma_max);
    fmt::print("    exact/closed - 1: Γ_min vs stable low end {}; Γ_max vs unique high end {}, vs stable high end {}\n",
               relative(r.rel_gamma_min()), relative(r.rel_gamma_max_unique()), relative(r.rel_gamma_max_stable()));
    fmt::print("  window ends (mechanism, orbit and multipliers there):\n");
    print_end("stable low", w.stable->low, false, r.params);
    print_end("stable high", w.stable->high, true, r.params);
    for (std::size_t k = 0; k < w.unique.size(); ++k) {
      const std::string tag = w.unique.size() == 1 ? "unique" : fmt::format("unique #{}", k + 1);
      print_end(tag + " low", w.unique[k].low, false, r.params);
      print_end(tag + " high", w.unique[k].high, true, r.params);
    }
    fmt::print("  achieved error: {:.2g} in Γ at these ends; {:.2g} over every stable piece (max_error)\n",
               r.window_error(), w.max_error);
    fmt::print("  {} stable piece{}, {} orbit evaluations, {:.3g} s\n", w.pieces.size(), w.pieces.size() == 1 ? "" : "s",
               w.orbit_evaluations, r.window_seconds);
  }
  fmt::print("\ntotal {:.3g} s\n", run.seconds);
}

// ---- JSON ----------------------------------------------------------------------------

Json species_json(const SpeciesResult& r, const AttractorRequest& request) {
  const auto& w = r.windows;
  Json unique = Json::array();
  for (const auto& u : w.unique) unique.push_back(interval_json(u, r.params));
  Json attractor = Json{{"enabled", r.attractor.has_value()}};
  if (r.attractor) {
    Json intervals = Json::array();
    for (const auto& iv : r.attractor->intervals)
      intervals.push_back(Json{{"low", iv.low},
          {"high", iv.high},
          {"resolution", iv.resolution},
          {"below", iv.low_reason},
          {"above", iv.high_reason}});
    attractor["intervals"] = std::move(intervals);
    attractor["basin_checks"] = r.attractor->basin_checks;
    attractor["initial_conditions_per_check"] = request.samples();
    attractor["seconds"] = r.attractor_seconds;
  }
  Json pieces = Json::array();
  for (const auto& p : w.pieces)
    pieces.push_back(Json{{"low", p.low.gamma},
        {"high", p.high.gamma},
        {"low_kind", kind_code(p.low.kind)},
        {"high_kind", kind_code(p.high.kind)},
        {"primary", p.primary},
        {"symmetric_line", p.symmetric_line}});
  return Json{{"name", r.species.name},
      {"restitution", r.species.restitution},
      {"window_found", w.stable.has_value()},
      {"stable", w.stable ? interval_json(*w.stable, r.params) : Json()},
      {"unique", std::move(unique)},
      {"attractor", std::move(attractor)},
      {"closed_form", Json{{"sigma", r.closed.sigma},
    {"gamma_min", r.closed.gamma_min},
    {"gamma_max", r.closed.gamma_max},
    {"relative_difference", Json{{"gamma_min_vs_stable_low", r.rel_gamma_min()},
    {"gamma_max_vs_unique_high", r.rel_gamma_max_unique()},
    {"gamma_max_vs_stable_high", r.rel_gamma_max_stable()}}}}},
      {"error", r.window_error()},
      {"max_error", w.max_error},
      {"pieces", std::move(pieces)},
      {"orbit_evaluations", w.orbit_evaluations},
      {"seconds", r.window_seconds}};
}

Json run_json(const WindowRun& run, const std::vector<std::filesystem::path>& written) {
  Json species = Json::array();
  for (const auto& r : run.species) species.push_back(species_json(r, run.attractor));
  Json outputs = Json::array();
  for (const auto& p : written) outputs.push_back(p.string());
  return Json{{"program", "syncseg " + program_version()},
      {"command", "window"},
      {"name", run.name},
      {"description", run.description},
      {"parameters", Json{{"H", run.base.room},
    {"f", run.base.frequency},
    {"g", run.base.gravity},
    {"gamma_low", run.options.gamma_low},
    {"gamma_high", run.options.gamma_high}}},
      {"species", std::move(species)},
      {"seconds", run.seconds},
      {"outputs", std::move(outputs)}};
}

// ---- CSV -----------------------------------------------------------------------------

void write_ends_csv(const std::filesystem::path& path, Metadata metadata, const WindowRun& run) {
  metadata.push_back({"columns",
                      "species, restitution; level: stable | unique | attractor | closed_form; interval: index within "
                      "the level; end: low | high; gamma, error (bound on |error| in Gamma; for the attractor level the "
                      "bisection resolution); kind: fold | pitchfork | period_doubling | grazing | grazing_impact | "
                      "other_branch_fold | range_end | basin_check; gamma_omega2_over_g: Gamma omega^2 / g; the orbit "
                      "at the end (phi1, phi2, V, V_top, T1, T2) and its multipliers lambda1, lambda2 (re, im), "
                      "max_modulus, condition numbers, recovery_time tau1 = T / ln(1/max|lambda|); nan where a "
                      "column does not apply",
                      ""});
  CsvWriter csv(path, metadata,
                {"species", "restitution", "level", "interval", "end", "gamma", "error", "kind", "gamma_omega2_over_g",
                 "phi1", "phi2", "V", "V_top", "T1", "T2", "lambda1_re", "lambda1_im", "lambda2_re", "lambda2_im",
                 "max_modulus", "condition1", "condition2", "recovery_time"});
  for (const auto& r : run.species) {
    const auto& p = r.params;
    auto end_row = [&](const char* level, std::size_t k, const char* which, const ps::WindowEnd& e) {
      const auto& o = e.orbit;
      const auto& m = e.multipliers;
      csv.row(r.species.name, r.species.restitution, level, k, which, e.gamma, e.error, kind_code(e.kind),
              peak_acceleration_over_g(p, e.gamma), o.phi1, o.phi2, o.V, o.V_top, o.T1, o.T2, m.lambda[0].real(),
              m.lambda[0].imag(), m.lambda[1].real(), m.lambda[1].imag(), m.max_modulus, m.condition[0],
              m.condition[1], ps::recovery_time(m, p.period()));
    };
    auto bare_row = [&](const char* level, std::size_t k, const char* which, double gamma, double error,
                        const char* kind) {
      csv.row(r.species.name, r.species.restitution, level, k, which, gamma, error, kind,
              peak_acceleration_over_g(p, gamma), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN,
              kNaN, kNaN, kNaN);
    };
    if (r.windows.stable) {
      end_row("stable", 0, "low", r.windows.stable->low);
      end_row("stable", 0, "high", r.windows.stable->high);
    }
    for (std::size_t k = 0; k < r.windows.unique.size(); ++k) {
      end_row("unique", k, "low", r.windows.unique[k].low);
      end_row("unique", k, "high", r.windows.unique[k].high);
    }
    if (r.attractor)
      for (std::size_t k = 0; k < r.attractor->intervals.size(); ++k) {
        const auto& iv = r.attractor->intervals[k];
        bare_row("attractor", k, "low", iv.low, iv.resolution, "basin_check");
        bare_row("attractor", k, "high", iv.high, iv.resolution, "basin_check");
      }
    bare_row("closed_form", 0, "low", r.closed.gamma_min, 0.0, "fold");
    bare_row("closed_form", 0, "high", r.closed.gamma_max, 0.0, "pitchfork");
  }
  csv.close();
}

// ---- the subcommand ------------------------------------------------------------------

void run_window(const WindowFlags& flags, const Invocation& invocation) {
  if (flags.scene_keys) {
    std::cout << format_schema(window_scene_schema());
    return;
  }
  SceneDocument doc = load_scene(flags.scene, window_scene_schema(), flags.keys);

  WindowRun run;
  run.name = scene_name(doc, "window");
  run.description = doc.string("description");
  run.base = read_orbit_params(doc);
  const auto species = read_ps_species(doc, run.base);
  run.options = read_window_options(doc, run.base.room);
  run.attractor = read_attractor_request(doc);
  const bool csv = doc.boolean("output.csv");
  // Checked before the search, as every output folder is, but only when something is written.
  const std::filesystem::path output_dir = csv ? scene_output_dir(doc, run.name) : std::filesystem::path();
  // One run per folder, before any output (only --csv writes one).
  const auto lock = lock_folder_of(csv ? output_dir / "windows.csv" : std::filesystem::path(), "output.dir", "--out");

  const double steps = double(species.size()) * (run.attractor.enabled ? 2.0 : 1.0);
  Progress progress("window " + run.name, steps, "steps", ProgressOptions{.quiet = flags.quiet});
  double done = 0.0;
  const auto start = Clock::now();
  for (const auto& s : species) {
    SpeciesResult r;
    r.species = s;
    r.params = with_restitution(run.base, s.restitution);
    r.closed = ps::closed_form_window(s.restitution, run.base.room);
    const auto t0 = Clock::now();
    r.windows = ps::find_windows(r.params, run.options);
    r.window_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    progress.update(++done);
    if (run.attractor.enabled) {
      if (!r.windows.unique.empty()) {
        const auto t1 = Clock::now();
        r.attractor = ps::unique_attractor_window(r.params, r.windows, run.attractor.basin, run.attractor.probe_step,
                                                  run.attractor.resolution,
                                                  [&](double fraction) { progress.update(done + fraction); });
        r.attractor_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
      } else {
        r.attractor = ps::AttractorWindow{};
      }
      progress.update(++done);
    }
    run.species.push_back(std::move(r));
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  progress.finish();

  std::vector<std::filesystem::path> written;
  if (csv) {
    Metadata metadata = run_metadata(invocation, doc.file().string());
    for (auto& m : doc.effective_values()) {
      if (m.key == "name") m.value = run.name;
      if (m.key == "output.dir") m.value = output_dir.string();
      metadata.push_back(std::move(m));
    }
    OutputBatch batch(output_dir);
    write_ends_csv(batch.stage("windows.csv"), metadata, run);
    written = batch.commit();
  }
  if (flags.json) {
    std::cout << dump_json(run_json(run, written)) << std::endl;
  } else {
    print_text(run);
    for (const auto& p : written) fmt::print("wrote {}\n", p.string());
  }
}

}  // namespace

const TableSpec& window_scene_schema() {
  static const TableSpec schema = [] {
    TableSpec root;
    root.keys = ps_root_keys("syncseg window");
    root.tables = {ps_drive_table(false), ps_gap_table(),         ps_species_table({"A"}),
                   ps_window_table(),     ps_attractor_table(true), ps_output_table(true)};
    return root;
  }();
  return schema;
}

void register_window(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<WindowFlags>();
  CLI::App* sub = app.add_subcommand(
      "window",
      "PS windows in Gamma for each species at fixed (H, f, g): stable and unique period-1 (exact: every end a root "
      "of its boundary condition, error ~1e-16) and unique attractor (a bisected basin check), with the paper's "
      "closed forms, the mechanism at each end, and the orbit and multipliers there. Flags override the scene.");
  sub->add_option("scene", flags->scene, "scene file (TOML), e.g. data/scenes/paper.toml; see --scene-keys");
  add_physics_flags(flags->keys, *sub);
  add_gamma_range_flag(flags->keys, *sub, "window", "the searched Gamma range");
  flags->keys.toggle(*sub, "--attractor", "--no-attractor", "attractor.enabled",
                     "compute the unique-attractor level (default on)");
  flags->keys.flag(*sub, "--csv", "output.csv", "also write <output.dir>/windows.csv");
  flags->keys.value<std::string>(*sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub->add_flag("--json", flags->json, "print a JSON document on stdout instead of the text report");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_window(*flags, invocation); });
}

}  // namespace syncseg::tools
