// `syncseg bounce`: K beads of one or more species in the dilute limit, each an
// independent one-bead run (core::BounceEngine), recording only what the scene asks
// for: altitude, impacts, phase_spread (CSV) and a figure (PNG, Figs. 1 and 2).

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/ensemble.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/figures/altitude.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/scene/bounce_scene.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_flags.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

const std::vector<std::string> kObservables = {"altitude", "impacts", "phase_spread", "figure"};

// Flags that override (or, without a scene, supply) scene values.
struct BounceFlags {
  std::string scene;
  std::vector<std::string> observe;
  bool quiet = false, scene_keys = false;
  SceneFlags keys;  ///< the flags that set scene keys
};

// ---- observers that write ------------------------------------------------------------

// Time in time units: periods / f rounds once (periods * T rounds T first: 0.7000000000000001).
double time_of(const core::EnsembleSpec& spec, double periods) { return periods / spec.plates.drive.frequency; }

class AltitudeCsv : public core::EnsembleObserver {
 public:
  AltitudeCsv(const std::filesystem::path& path, Metadata metadata, const core::EnsembleSpec& spec, std::int64_t n)
      : spec_(spec), per_period_(n), csv_(path, with_columns(std::move(metadata)), {"t", "bead", "species", "z"}) {}
  std::int64_t samples_per_period() const override { return per_period_; }
  void on_sample(const core::BeadTag& bead, const core::Instant& t, double z) override {
    csv_.row(time_of(spec_, t.periods()), bead.index, spec_.species[bead.species].name, z);
  }
  void close() { csv_.close(); }

 private:
  static Metadata with_columns(Metadata m) {
    m.push_back({"columns", "t: time; bead: index over all species; species: name; z: bead-centre height "
                            "(the bottom plate touches a bead centre at z = Gamma sin(omega t), the top at H + Gamma sin(omega t))", ""});
    return m;
  }
  const core::EnsembleSpec& spec_;
  std::int64_t per_period_;
  CsvWriter csv_;
};

class ImpactsCsv : public core::EnsembleObserver {
 public:
  ImpactsCsv(const std::filesystem::path& path, Metadata metadata, const core::EnsembleSpec& spec)
      : spec_(spec),
        csv_(path, with_columns(std::move(metadata)),
             {"t", "phase", "plate", "kind", "v_before", "v_after", "bead", "species"}) {}
  void on_event(const core::BeadTag& bead, const core::BounceEvent& e) override {
    csv_.row(time_of(spec_, e.time.periods()), e.phase(), core::to_string(e.plate),
             core::to_string(e.kind), e.v_before, e.v_after, bead.index, spec_.species[bead.species].name);
  }
  void close() { csv_.close(); }

 private:
  static Metadata with_columns(Metadata m) {
    m.push_back({"columns", "t: time; phase: plate phase omega t reduced to [0, 2 pi); plate: bottom|top; "
                            "kind: impact|accumulation (a chattering sequence ends, riding starts)|liftoff; "
                            "v_before, v_after: bead velocity; bead, species", ""});
    return m;
  }
  const core::EnsembleSpec& spec_;
  CsvWriter csv_;
};

void write_phase_spread(const std::filesystem::path& path, Metadata metadata, const core::EnsembleSpec& spec,
                        const core::PhaseSpreadByPeriod& spread) {
  metadata.push_back({"columns", "period: index from t = 0; t_start: its start time; species; impacts: bottom impacts "
                                 "in the period; mean_phase: circular mean of their plate phases; resultant: mean "
                                 "resultant length R in [0, 1]; spread: circular standard deviation sqrt(-2 ln R); nan in the "
                                 "three: no bottom impact in that period (the beads ride a plate)", ""});
  CsvWriter csv(path, metadata, {"period", "t_start", "species", "impacts", "mean_phase", "resultant", "spread"});
  const std::size_t n = spread.species_count();
  for (std::size_t i = 0; i < spread.sums().size(); ++i) {
    const core::CircularSum& c = spread.sums()[i];
    const std::int64_t period = spread.first_cycle() + std::int64_t(i / n);
    csv.row(period, time_of(spec, double(period)), spec.species[i % n].name, c.count(), c.mean_phase(),
            c.resultant(), c.spread());
  }
  csv.close();
}

// Altitude samples for the figure, kept in memory (figures show short windows).
// The figure draws at most this many beads of each species: more are an unreadable tangle,
// and a gnuplot script of 10^5 trajectories (600 MB) takes minutes. The CSVs keep them all.
constexpr std::int64_t kMaxDrawnBeads = 64;

class FigureSamples : public core::EnsembleObserver {
 public:
  FigureSamples(const core::EnsembleSpec& spec, std::int64_t n) : spec_(spec), per_period_(n) {
    for (std::size_t s = 0; s < spec.species.size(); ++s)
      for (std::int64_t k = 0; k < spec.species[s].beads; ++k) {
        slot_.push_back(k < kMaxDrawnBeads ? std::int64_t(series_.size()) : -1);
        if (k < kMaxDrawnBeads) series_.push_back({s, {}});
      }
  }
  std::int64_t samples_per_period() const override { return per_period_; }
  void on_sample(const core::BeadTag& bead, const core::Instant& t, double z) override {
    const std::int64_t slot = slot_[std::size_t(bead.index)];
    if (slot >= 0) series_[std::size_t(slot)].points.emplace_back(time_of(spec_, t.periods()), z);
  }
  std::vector<AltitudeSeries> take() { return std::move(series_); }

 private:
  const core::EnsembleSpec& spec_;
  std::int64_t per_period_;
  std::vector<std::int64_t> slot_;  // per bead: its series, or -1 when not drawn
  std::vector<AltitudeSeries> series_;
};

std::string default_title(const BounceScene& scene) {
  const auto& p = scene.ensemble.plates;
  std::vector<std::string> species;
  for (const auto& s : scene.ensemble.species)
    species.push_back(fmt::format("{} (ε = {}, {} beads)", s.name, format_number(s.restitution), s.beads));
  return fmt::format("{}: Γ = {}, f = {}, H = {}, g = {}; {}", scene.name, format_number(p.drive.amplitude),
                     format_number(p.drive.frequency), format_number(p.room), format_number(p.gravity),
                     join(species, ", "));
}

// ---- summary -------------------------------------------------------------------------

void print_summary(const BounceScene& scene, const core::EnsembleResult& result, const core::SpeciesTally& tally) {
  const core::EnsembleSpec& e = scene.ensemble;
  const auto& p = e.plates;
  fmt::print("{}: {} beads, {} periods recorded after {} transient (Γ = {}, f = {}, H = {}, g = {}; Γω²/g = {:.3g})\n",
             scene.name, e.bead_count(), e.recorded_periods, e.transient_periods, format_number(p.drive.amplitude),
             format_number(p.drive.frequency), format_number(p.room), format_number(p.gravity), 1.0 / p.gravity_ratio());
  for (std::size_t s = 0; s < e.species.size(); ++s) {
    const auto& sp = e.species[s];
    core::RunSummary total;
    std::int64_t beads_with_status = 0;
    for (const auto& b : result.beads) {
      if (b.tag.species != s) continue;
      total.impacts += b.summary.impacts;
      total.accumulations += b.summary.accumulations;
      total.liftoffs += b.summary.liftoffs;
      total.max_time_error = std::max(total.max_time_error, b.summary.max_time_error);
      if (total.status == core::RunStatus::Completed) total.status = b.summary.status;
      if (b.summary.status == total.status && total.status != core::RunStatus::Completed) ++beads_with_status;
    }
    const auto& t = tally.species()[s];
    const double per_period = double(t.impacts) / double(sp.beads * e.recorded_periods);
    const auto& last = t.last_period_bottom;
    fmt::print("  species {} (ε = {}, {} beads): {}; {:.3f} impacts per bead per period\n", sp.name,
               format_number(sp.restitution), sp.beads,
               last.count() > 0 ? fmt::format("final phase spread {:.3g} rad over {} bottom impacts in the last period",
                                              last.spread(), last.count())
                                : "no phase spread: no bottom impact in the last period (the beads ride a plate)",
               per_period);
    fmt::print("    run: {}{}\n", total.report(),
               beads_with_status > 0 ? fmt::format(" ({} of {} beads)", beads_with_status, sp.beads) : "");
  }
}

// ---- the subcommand ------------------------------------------------------------------

void run_bounce(const BounceFlags& flags, const Invocation& invocation) {
  if (flags.scene_keys) {
    std::cout << format_schema(bounce_scene_schema());
    return;
  }
  SceneDocument doc = load_scene(flags.scene, bounce_scene_schema(), flags.keys, flags.observe, kObservables);
  const BounceScene scene = read_bounce_scene(doc);
  const FolderLock lock(scene.output_dir, "output.dir", "--out");  // one run per folder, before any output
  const core::EnsembleSpec& spec = scene.ensemble;

  std::optional<std::filesystem::path> gnuplot;
  if (scene.figure) {
    gnuplot = find_on_path("gnuplot");
    if (!gnuplot)
      doc.fail("observe.figure", "[observe.figure] needs gnuplot, which is not on PATH (install gnuplot-nox, "
                                 "or drop the figure)");
  }

  Metadata metadata = run_metadata(invocation, scene.file.string());
  for (auto& m : bounce_scene_metadata(doc, scene)) metadata.push_back(std::move(m));

  // Everything below writes under temporary names; nothing is renamed into place unless
  // the whole run succeeds.
  OutputBatch batch(scene.output_dir);
  batch.track_as("bounce " + scene.name);
  std::optional<AltitudeCsv> altitude;
  std::optional<ImpactsCsv> impacts;
  std::optional<core::PhaseSpreadByPeriod> spread;
  std::optional<FigureSamples> figure_samples;
  core::SpeciesTally tally(spec);
  std::vector<core::EnsembleObserver*> observers{&tally};
  std::filesystem::path spread_path;
  if (scene.altitude) observers.push_back(&altitude.emplace(batch.stage("altitude.csv"), metadata, spec,
                                                              scene.altitude->samples_per_period));
  if (scene.impacts) observers.push_back(&impacts.emplace(batch.stage("impacts.csv"), metadata, spec));
  if (scene.phase_spread) {
    spread_path = batch.stage("phase_spread.csv");
    observers.push_back(&spread.emplace(spec));
  }
  if (scene.figure) observers.push_back(&figure_samples.emplace(spec, scene.figure->samples_per_period));

  Progress progress(scene.name == "bounce" ? "bounce" : "bounce " + scene.name, double(spec.bead_count() * spec.total_periods()), "bead-periods",
                    ProgressOptions{.quiet = flags.quiet});
  const core::EnsembleResult result = core::run_ensemble(spec, observers, [&](double done) { progress.update(done); });
  progress.finish();

  if (const core::BeadResult* failed = result.first_failure())
    throw RunError(fmt::format("bead {} (species {}) stopped at t = {}: {}", failed->tag.index,
                               spec.species[failed->tag.species].name,
                               format_number(time_of(spec, failed->final_state.time.periods())),
                               failed->summary.report()));

  if (altitude) altitude->close();
  if (impacts) impacts->close();
  if (spread) write_phase_spread(spread_path, metadata, spec, *spread);
  if (scene.figure) {
    const FigureRequest& f = *scene.figure;
    AltitudePlot plot;
    plot.title = f.title.empty() ? default_title(scene) : f.title;
    bool capped = false;
    for (const auto& sp : spec.species) capped = capped || sp.beads > kMaxDrawnBeads;
    if (capped) plot.title += fmt::format(" (the first {} beads of each species drawn)", kMaxDrawnBeads);
    plot.colour_by_species = f.style == FigureStyle::Species;
    plot.width = f.width;
    plot.height = f.height;
    plot.amplitude = spec.plates.drive.amplitude;
    plot.omega = spec.plates.drive.omega();
    plot.room = spec.plates.room;
    plot.t_begin = time_of(spec, double(spec.transient_periods));
    plot.t_end = time_of(spec, double(spec.total_periods()));
    for (const auto& s : spec.species) plot.species_names.push_back(s.name);
    plot.beads = figure_samples->take();
    render_figure(batch, *gnuplot, scene.name, altitude_plot_script(plot, scene.name + ".png"), f.keep_script);
  }

  const auto written = batch.commit();
  print_summary(scene, result, tally);
  print_written(written, batch);
}

}  // namespace

void register_bounce(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<BounceFlags>();
  CLI::App* sub = app.add_subcommand(
      "bounce",
      "Beads of one or more species between the vibrated plates in the dilute limit (each an independent "
      "one-bead run), merging into the n = 1 trajectory (paper Figs. 1 and 2). Flags override the scene; "
      "without a scene, flags and defaults make one. Records only what the scene's [observe] asks for.");
  sub->add_option("scene", flags->scene, "scene file (TOML); see --scene-keys for every key");
  SceneFlags& keys = flags->keys;
  keys.value<double>(*sub, "--gamma", "drive.amplitude", "plate amplitude Gamma (bead diameters)");
  keys.value<double>(*sub, "-f,--f,--frequency", "drive.frequency", "f (1/time unit)");
  keys.value<double>(*sub, "--H", "gap.H", "room for a bead centre (bead diameters)");
  keys.value<double>(*sub, "--g", "gravity", "g (980: time in s for 1 cm beads)");
  auto eps = std::make_shared<double>();
  keys.bind(sub->add_option("--eps", *eps, "species.<name>.restitution of the scene's only species (A without a scene)"),
            [eps](SceneDocument& doc, const std::string& flag) {
              const auto species = doc.entries("species");
              if (species.size() != 1)
                throw InputError(fmt::format("{}: the scene has {} species ({}): set species.<name>.restitution in "
                                             "the scene",
                                             flag, species.size(), join(species)));
              doc.set("species." + species.front() + ".restitution", *eps, flag);
            });
  auto beads = std::make_shared<std::int64_t>();
  keys.bind(sub->add_option("--beads", *beads, "species.<name>.beads: beads of every species"),
            [beads](SceneDocument& doc, const std::string& flag) {
              for (const auto& name : doc.entries("species")) doc.set("species." + name + ".beads", *beads, flag);
            });
  keys.value<std::int64_t>(*sub, "--periods", "run.periods", "periods recorded (after the transient)");
  keys.value<std::int64_t>(*sub, "--transient", "run.transient", "periods run before recording");
  keys.value<std::int64_t>(*sub, "--seed", "initial.seed", "");
  keys.value<double>(*sub, "--speed", "initial.speed", "initial v uniform in [-speed, speed]");
  keys.value<std::int64_t>(*sub, "--samples", "observe.altitude.samples_per_period", "(records the altitude)");
  sub->add_option("--observe", flags->observe,
                  "add observables: altitude, impacts, phase_spread, figure (comma-separated)")
      ->delimiter(',');
  keys.value<std::string>(*sub, "--figure-style", "observe.figure.style", "beads or species (draws the figure)");
  keys.value<std::string>(*sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_bounce(*flags, invocation); });
}

}  // namespace syncseg::tools
