// `syncseg fig3`: the paper's Fig. 3 from core's engine (ps::phase_histogram): for each Γ,
// many beads of one species from spread-out initial conditions, the histogram of both
// plates' phases at the beads' impacts after a transient. A single phase per plate is PS.
// Written as CSV (gamma, plate, phase_bin_centre, count) and the per-Γ spread, and drawn
// (bottom plate dark, top plate gray, point area ∝ count) with the predicted windows of
// ps::find_windows (and the attractor level) marked.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/phase_histogram.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kTwoPi;

const TableSpec& fig3_scene_schema() {
  static const TableSpec schema = [] {
    const ps::PhaseHistogramOptions h;
    TableSpec root;
    root.keys = ps_root_keys("syncseg fig3");
    TableSpec histogram = table_spec(
        "histogram", "the simulation (ps::phase_histogram, core's engine)",
        {
            number_key("gamma_low", h.gamma_low, Range::at_least(0), "bead diameters", "first Gamma (inclusive)", true),
            number_key("gamma_high", h.gamma_high, Range::greater_than(0), "bead diameters", "last Gamma (inclusive)", true),
            integer_key("gamma_steps", 151, Range::between(2, 1e6), "", "values of Gamma, evenly spaced"),
            integer_key("beads", 30, Range::between(1, 1e6), "", "initial conditions per Gamma"),
            integer_key("transient_periods", h.transient_periods, Range::between(0, 1e8), "periods",
                        "simulated first and not recorded"),
            integer_key("record_periods", h.record_periods, Range::between(1, 1e7), "periods", "then recorded"),
            integer_key("phase_bins", h.phase_bins, Range::between(2, 100000), "", "phase bins over [0, 2 pi)"),
            number_key("velocity_span", h.velocity_span, Range::greater_than(0), "",
                       "initial v uniform in +- span max(Gamma omega, sqrt(g H)); z uniform in (0, H)", true),
            integer_key("seed", std::int64_t(h.seed), Range::at_least(0), "", "seed of the initial conditions"),
            number_key("single_phase_tolerance", 1e-3, Range::greater_than(0), "rad",
                       "a Gamma shows a single phase when every recorded bottom impact lies within this arc"),
        });
    TableSpec figure = table_spec("figure",
                                  "a PNG like the paper's Fig. 3: the phases of both plates at the impacts against "
                                  "Gamma (bottom dark, top gray, point area by count), predicted windows marked",
                                  figure_keys(1100, 750), true);
    TableSpec observe = table_spec("observe", "what to draw", {});
    observe.tables = {figure};
    root.tables = {ps_drive_table(false), ps_gap_table(), ps_species_table({"A"}), histogram,
                   ps_window_table(),     ps_attractor_table(false), observe,   ps_output_table(false)};
    return root;
  }();
  return schema;
}

struct Fig3Flags {
  std::string scene;
  bool quiet = false, scene_keys = false, no_figure = false;
  SceneFlags keys;  ///< the flags that set scene keys
};

// A vertical marker of the figure.
struct Marker {
  double gamma;
  std::string level;  // "stable", "unique", "attractor"
};

// The Γ values with a single phase: the first and last, and those between that are not.
struct SinglePhaseRange {
  double first = 0.0, last = 0.0;
  std::size_t count = 0, grid_points = 0;
  std::vector<double> exceptions;
};
std::optional<SinglePhaseRange> single_phase_range(const ps::PhaseHistogram& h, const std::vector<bool>& single) {
  const auto first = std::find(single.begin(), single.end(), true);
  if (first == single.end()) return std::nullopt;
  const auto last = std::find(single.rbegin(), single.rend(), true);
  const std::size_t i = std::size_t(first - single.begin()), j = single.size() - 1 - std::size_t(last - single.rbegin());
  SinglePhaseRange r;
  r.first = h.gammas[i];
  r.last = h.gammas[j];
  r.grid_points = j - i + 1;
  for (std::size_t k = i; k <= j; ++k) {
    if (single[k]) ++r.count;
    else r.exceptions.push_back(h.gammas[k]);
  }
  return r;
}

std::string figure_script(const FigureOptions& fig, const std::string& name, const std::string& title,
                          const ps::PhaseHistogram& h, int bins, double full, const std::vector<Marker>& markers) {
  std::string s = "# syncseg fig3 figure: plate phases at the impacts against Gamma (paper Fig. 3).\n";
  s += figure_preamble(fig, name + ".png", title);
  s += "set xlabel 'Γ (bead diameters)'\nset ylabel 'plate phase at the impacts (rad)'\n";
  const double dx = h.gammas.size() > 1 ? h.gammas[1] - h.gammas[0] : 0.01;
  s += fmt::format("set xrange [{}:{}]\nset yrange [0:2*pi]\n", format_number(h.gammas.front() - dx),
                   format_number(h.gammas.back() + dx));
  s += "set ytics ('0' 0, 'π/2' pi/2, 'π' pi, '3π/2' 3*pi/2, '2π' 2*pi)\n";
  s += "set key below left Left reverse maxcols 3\nset grid lc rgb '#e4e4e4'\n";
  // Point area ∝ count, full size for one impact per recorded period of every bead (a
  // single phase); chattering, with many impacts in one bin, is capped there.
  for (const char* plate : {"bottom", "top"}) {
    const auto& counts = std::string(plate) == "bottom" ? h.bottom : h.top;
    s += fmt::format("${} << EOD\n", plate);
    for (std::size_t k = 0; k < h.gammas.size(); ++k)
      for (int b = 0; b < bins; ++b) {
        const auto c = counts[k][std::size_t(b)];
        if (c == 0) continue;
        s += fmt::format("{} {} {}\n", format_number(h.gammas[k]), format_number((b + 0.5) * kTwoPi / bins),
                         format_number(0.3 + 1.2 * std::sqrt(std::min(1.0, double(c) / full))));
      }
    s += "EOD\n";
  }
  std::vector<std::string> clauses = {
      "$top using 1:2:3 with points pt 7 ps variable lc rgb '#a0a0a0' title 'top plate'",
      "$bottom using 1:2:3 with points pt 7 ps variable lc rgb '#1a1a1a' title 'bottom plate'",
  };
  struct Style {
    const char* level;
    const char* title;
    const char* style;
  };
  const Style styles[] = {
      {"stable", "predicted: stable period-1 window ends", "lw 1.5 dashtype 3 lc rgb '#1f5fa8'"},
      {"unique", "predicted: unique period-1 window ends", "lw 2 lc rgb '#c0392b'"},
      {"attractor", "predicted: unique attractor ends", "lw 1.5 dashtype 2 lc rgb '#2ca02c'"},
  };
  for (const auto& st : styles) {
    std::string block;
    for (const auto& m : markers)
      if (m.level == st.level) block += fmt::format("{} 0\n{} {}\n\n", format_number(m.gamma), format_number(m.gamma), format_number(kTwoPi));
    if (block.empty()) continue;
    s += fmt::format("${} << EOD\n{}EOD\n", st.level, block);
    clauses.push_back(fmt::format("${} using 1:2 with lines {} title {}", st.level, st.style, gnuplot_string(st.title)));
  }
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
}

// What a fig3 scene asks for, read and checked.
struct Fig3Scene {
  std::string name;
  std::string species;  ///< the one species drawn
  ps::OrbitParams params;
  ps::PhaseHistogramOptions histogram;
  double tolerance = 0.0;  ///< histogram.single_phase_tolerance
  ps::WindowOptions window;
  AttractorRequest attractor;
  std::optional<std::filesystem::path> gnuplot;  ///< set when the figure is drawn
  std::filesystem::path output_dir;
};

Fig3Scene read_fig3_scene(const SceneDocument& doc, bool no_figure) {
  Fig3Scene scene;
  scene.name = scene_name(doc, "fig3");
  const ps::OrbitParams base = read_orbit_params(doc);
  const auto species = read_ps_species(doc, base);
  if (species.size() != 1)
    doc.fail("species", fmt::format("fig3 draws one species; the scene has {} ({})", species.size(), [&] {
               std::vector<std::string> n;
               for (const auto& s : species) n.push_back(s.name);
               return join(n);
             }()));
  scene.species = species.front().name;
  scene.params = with_restitution(base, species.front().restitution);
  ps::PhaseHistogramOptions& h = scene.histogram;
  h.gamma_low = doc.number("histogram.gamma_low");
  h.gamma_high = doc.number("histogram.gamma_high");
  h.gamma_steps = int(doc.integer("histogram.gamma_steps"));
  h.beads = int(doc.integer("histogram.beads"));
  h.transient_periods = int(doc.integer("histogram.transient_periods"));
  h.record_periods = int(doc.integer("histogram.record_periods"));
  h.phase_bins = int(doc.integer("histogram.phase_bins"));
  h.velocity_span = doc.number("histogram.velocity_span");
  h.seed = std::uint64_t(doc.integer("histogram.seed"));
  doc.validate_with([&] { h.validate(); });
  // The engine runs at every Γ of the histogram: core refuses one beyond 2^32 H, which would
  // fail mid-run (histogram.gamma_high = 1e300 was an internal error).
  doc.validate_with([&] { core::require_resolved_gap(h.gamma_high, scene.params.room); },
                    {{"drive.amplitude", "histogram.gamma_high"}});
  if (double(h.gamma_steps) * double(h.beads) * double(h.transient_periods + h.record_periods) > 1e10)
    doc.fail("histogram", "gamma_steps x beads x (transient + record) periods is out of range: allowed at most 1e10");
  scene.tolerance = doc.number("histogram.single_phase_tolerance");
  scene.window = read_window_options(doc, scene.params.room);
  scene.attractor = read_attractor_request(doc);
  if (doc.has("observe.figure") && !no_figure) scene.gnuplot = require_gnuplot(doc, "observe.figure");
  scene.output_dir = scene_output_dir(doc, scene.name);
  return scene;
}

// The prediction and the simulation, with what the summary and the outputs derive from them.
struct Fig3Result {
  ps::WindowReport windows;
  std::optional<ps::AttractorWindow> attractor_window;
  ps::PhaseHistogram hist;
  std::vector<bool> single;  ///< per Γ: one bottom phase, no bead riding
  std::vector<std::int64_t> bottom_impacts, top_impacts;
  std::optional<SinglePhaseRange> run;
  std::vector<Marker> markers;  ///< the predicted ends inside the plotted range
  double predict_seconds = 0.0, simulate_seconds = 0.0;
};

Fig3Result compute_fig3(const Fig3Scene& scene, bool quiet) {
  const ps::PhaseHistogramOptions& h = scene.histogram;
  const AttractorRequest& attractor = scene.attractor;
  Fig3Result r;
  // The prediction first (fast), then the simulation.
  const double steps = double(h.gamma_steps) + 1.0 + (attractor.enabled ? double(h.gamma_steps) / 2.0 : 0.0);
  Progress progress("fig3 " + scene.name, steps, "steps", ProgressOptions{.quiet = quiet});
  const auto t0 = Clock::now();
  r.windows = ps::find_windows(scene.params, scene.window);
  double done = 1.0;
  progress.update(done);
  if (attractor.enabled && !r.windows.unique.empty()) {
    r.attractor_window = ps::unique_attractor_window(scene.params, r.windows, attractor.basin, attractor.probe_step,
                                                     attractor.resolution);
  }
  if (attractor.enabled) progress.update(done += double(h.gamma_steps) / 2.0);
  r.predict_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  r.hist = ps::phase_histogram(scene.params, h, [&](double f) { progress.update(done + f * double(h.gamma_steps)); });
  r.simulate_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  progress.finish();

  const ps::PhaseHistogram& hist = r.hist;
  r.single.assign(hist.gammas.size(), false);
  r.bottom_impacts.assign(hist.gammas.size(), 0);
  r.top_impacts.assign(hist.gammas.size(), 0);
  for (std::size_t k = 0; k < hist.gammas.size(); ++k) {
    for (int b = 0; b < h.phase_bins; ++b) {
      r.bottom_impacts[k] += hist.bottom[k][std::size_t(b)];
      r.top_impacts[k] += hist.top[k][std::size_t(b)];
    }
    r.single[k] =
        std::isfinite(hist.bottom_spread[k]) && hist.bottom_spread[k] < scene.tolerance && hist.riding_forever[k] == 0;
  }
  r.run = single_phase_range(hist, r.single);

  if (r.windows.stable) {
    r.markers.push_back({r.windows.stable->low.gamma, "stable"});
    r.markers.push_back({r.windows.stable->high.gamma, "stable"});
  }
  for (const auto& u : r.windows.unique) {
    r.markers.push_back({u.low.gamma, "unique"});
    r.markers.push_back({u.high.gamma, "unique"});
  }
  if (r.attractor_window)
    for (const auto& iv : r.attractor_window->intervals) {
      r.markers.push_back({iv.low, "attractor"});
      r.markers.push_back({iv.high, "attractor"});
    }
  // Only markers inside the plotted range.
  std::erase_if(r.markers, [&](const Marker& m) { return m.gamma < h.gamma_low || m.gamma > h.gamma_high; });
  return r;
}

std::vector<std::filesystem::path> write_fig3_outputs(const SceneDocument& doc, const Fig3Scene& scene,
                                                      const Fig3Result& r, const Invocation& invocation,
                                                      OutputBatch& batch) {
  const std::string& name = scene.name;
  const ps::PhaseHistogramOptions& h = scene.histogram;
  const ps::PhaseHistogram& hist = r.hist;
  Metadata metadata = run_metadata(invocation, doc.file().string());
  for (auto& m : doc.effective_values()) {
    if (m.key == "name") m.value = name;
    if (m.key == "output.dir") m.value = scene.output_dir.string();
    metadata.push_back(std::move(m));
  }
  for (const auto& m : r.markers)
    metadata.push_back({"predicted." + m.level, format_number(m.gamma), "bead diameters"});

  batch.track_as("fig3 " + name);
  {
    Metadata m = metadata;
    m.push_back({"columns", "gamma: plate amplitude; plate: bottom | top; phase_bin_centre: centre of the phase bin "
                            "(plate phase omega t in [0, 2 pi)); count: impacts of every bead on that plate in that bin "
                            "over the recorded periods",
                 ""});
    CsvWriter csv(batch.stage(name + ".csv"), m, {"gamma", "plate", "phase_bin_centre", "count"});
    for (std::size_t k = 0; k < hist.gammas.size(); ++k)
      for (const char* plate : {"bottom", "top"}) {
        const auto& counts = std::string(plate) == "bottom" ? hist.bottom[k] : hist.top[k];
        for (int b = 0; b < h.phase_bins; ++b)
          csv.row(hist.gammas[k], plate, (b + 0.5) * kTwoPi / h.phase_bins, counts[std::size_t(b)]);
      }
    csv.close();
  }
  {
    Metadata m = metadata;
    m.push_back({"columns", "gamma; bottom_spread: shortest arc holding every recorded bottom-impact phase (rad; 0 for "
                            "one phase, nan when there is none); riding_forever: beads that ended riding the plate; "
                            "bottom_impacts, top_impacts: recorded impacts of all beads; single_phase: 1 when "
                            "bottom_spread < single_phase_tolerance and no bead rides",
                 ""});
    CsvWriter csv(batch.stage(name + "_spread.csv"), m,
                  {"gamma", "bottom_spread", "riding_forever", "bottom_impacts", "top_impacts", "single_phase"});
    for (std::size_t k = 0; k < hist.gammas.size(); ++k)
      csv.row(hist.gammas[k], hist.bottom_spread[k], hist.riding_forever[k], r.bottom_impacts[k], r.top_impacts[k],
              r.single[k] ? 1 : 0);
    csv.close();
  }
  if (scene.gnuplot) {
    const ps::OrbitParams& params = scene.params;
    const FigureOptions fig = read_figure_options(doc, "observe.figure");
    const std::string title = fmt::format(
        "{}: plate phases at the impacts of {} (ε = {}), H = {}, f = {}, g = {}; {} beads per Γ after {} periods",
        name, scene.species, format_number(params.restitution), format_number(params.room),
        format_number(params.frequency), format_number(params.gravity), h.beads, h.transient_periods);
    render_figure(batch, *scene.gnuplot, name,
                  figure_script(fig, name, title, hist, h.phase_bins, double(h.beads) * double(h.record_periods),
                                r.markers),
                  fig.keep_script);
  }
  return batch.commit();
}

void print_fig3_summary(const Fig3Scene& scene, const Fig3Result& r) {
  const ps::PhaseHistogramOptions& h = scene.histogram;
  const ps::OrbitParams& params = scene.params;
  const ps::PhaseHistogram& hist = r.hist;
  fmt::print("{}: phase histogram of {} (ε = {}) at H = {}, f = {}, g = {}: {} values of Γ in [{}, {}], {} beads each, "
             "{} periods recorded after {}\n",
             scene.name, scene.species, format_number(params.restitution), format_number(params.room),
             format_number(params.frequency), format_number(params.gravity), h.gamma_steps, format_number(h.gamma_low),
             format_number(h.gamma_high), h.beads, h.record_periods, h.transient_periods);
  if (r.run) {
    fmt::print("  simulated: a single bottom phase (spread < {} rad, no bead riding) from Γ = {:.6g} to {:.6g} (grid "
               "spacing {:.3g}) at {} of those {} grid values\n",
               format_number(scene.tolerance), r.run->first, r.run->last,
               hist.gammas.size() > 1 ? hist.gammas[1] - hist.gammas[0] : 0.0, r.run->count, r.run->grid_points);
    if (!r.run->exceptions.empty()) {
      std::vector<std::string> listed;
      for (std::size_t k = 0; k < r.run->exceptions.size() && k < 8; ++k)
        listed.push_back(fmt::format("{:.4g}", r.run->exceptions[k]));
      fmt::print("    not at Γ = {}{} (a bead still in its transient, or on another attractor, after {} periods)\n",
                 join(listed), r.run->exceptions.size() > 8 ? ", ..." : "", h.transient_periods);
    }
  } else {
    fmt::print("  simulated: no Γ of the grid shows a single bottom phase (spread < {} rad)\n",
               format_number(scene.tolerance));
  }
  if (r.windows.stable)
    fmt::print("  predicted: stable {:.6g} < Γ < {:.6g}\n", r.windows.stable->low.gamma, r.windows.stable->high.gamma);
  for (const auto& u : r.windows.unique)
    fmt::print("  predicted: unique period-1 {:.6g} < Γ < {:.6g}\n", u.low.gamma, u.high.gamma);
  if (r.attractor_window)
    for (const auto& iv : r.attractor_window->intervals)
      fmt::print("  predicted: unique attractor {:.4g} < Γ < {:.4g} (± {})\n", iv.low, iv.high,
                 format_number(iv.resolution));
  if (!r.windows.stable) fmt::print("  predicted: no PS window in the searched range\n");
  fmt::print("  {:.3g} s prediction, {:.3g} s simulation\n", r.predict_seconds, r.simulate_seconds);
}

void run_fig3(const Fig3Flags& flags, const Invocation& invocation) {
  if (flags.scene_keys) {
    std::cout << format_schema(fig3_scene_schema());
    return;
  }
  SceneDocument doc = load_scene(flags.scene, fig3_scene_schema(), flags.keys);
  const Fig3Scene scene = read_fig3_scene(doc, flags.no_figure);
  const FolderLock lock(scene.output_dir, "output.dir", "--out");  // one run per folder, before any output
  const Fig3Result result = compute_fig3(scene, flags.quiet);
  OutputBatch batch(scene.output_dir);
  const auto written = write_fig3_outputs(doc, scene, result, invocation, batch);
  print_fig3_summary(scene, result);
  print_written(written, batch);
}

}  // namespace

void register_fig3(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<Fig3Flags>();
  CLI::App* sub = app.add_subcommand(
      "fig3",
      "The paper's Fig. 3 from core's engine: the phases of both plates at the impacts of many beads of one species "
      "against Gamma (ps::phase_histogram), as CSV and a PNG with the predicted windows marked. Flags override the "
      "scene.");
  sub->add_option("scene", flags->scene, "scene file (TOML), e.g. data/scenes/fig3.toml; see --scene-keys");
  SceneFlags& keys = flags->keys;
  add_physics_flags(keys, *sub);
  add_gamma_range_flag(keys, *sub, "histogram", "the simulated Gamma range");
  keys.value<std::int64_t>(*sub, "--steps", "histogram.gamma_steps", "values of Gamma");
  keys.value<std::int64_t>(*sub, "--beads", "histogram.beads", "initial conditions per Gamma");
  keys.toggle(*sub, "--attractor", "--no-attractor", "attractor.enabled", "also mark the unique-attractor ends");
  sub->add_flag("--no-figure", flags->no_figure, "skip the PNG even if the scene asks for it");
  keys.value<std::string>(*sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_fig3(*flags, invocation); });
}

}  // namespace syncseg::tools
