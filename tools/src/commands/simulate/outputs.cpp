// `syncseg simulate`: what the observers' data become at the end of the runs — CSVs,
// extended XYZ, figures and the observers' summary lines.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/xyz.hpp"
#include "syncseg/tools/run/simulate_run.hpp"

namespace syncseg::tools {
namespace {

using core::kNaN;
constexpr double kDegree = 180.0 / std::numbers::pi;

struct MeanError {
  double mean = kNaN, error = kNaN;
  int n = 0;
};

// Mean and standard error of the finite values (error NaN below two values).
MeanError mean_error(const std::vector<double>& values) {
  MeanError m;
  double sum = 0.0;
  for (const double v : values)
    if (std::isfinite(v)) sum += v, ++m.n;
  if (m.n == 0) return m;
  m.mean = sum / m.n;
  if (m.n < 2) return m;
  double ss = 0.0;
  for (const double v : values)
    if (std::isfinite(v)) ss += (v - m.mean) * (v - m.mean);
  m.error = std::sqrt(ss / (m.n - 1) / m.n);
  return m;
}

std::string pair_label(const SimulateScene& scene, std::size_t a, std::size_t b) {
  return scene.species_name(a) + "-" + scene.species_name(b);
}

// Pairs of species in the observer's order (a <= b), with their index.
std::vector<std::pair<std::size_t, std::size_t>> species_pairs(std::size_t n) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b) out.emplace_back(a, b);
  return out;
}

// The paper's line styles: A-A solid, B-B dashed, A-B dotted.
Curve pair_style(std::size_t a, std::size_t b) {
  static const char* same_colours[] = {"#000000", "#555555", "#1f77b4", "#2ca02c"};
  static const char* cross_colours[] = {"#c0392b", "#9467bd", "#ff7f0e", "#8c564b"};
  Curve c;
  if (a == b) {
    c.dashtype = a == 0 ? 1 : (a == 1 ? 2 : int(3 + a));
    c.colour = same_colours[a % 4];
  } else {
    c.dashtype = 3;
    c.colour = cross_colours[(a + b - 1) % 4];
  }
  return c;
}

Metadata with_columns(Metadata m, const std::string& columns) {
  m.push_back({"columns", columns, ""});
  return m;
}

void render(OutputBatch& batch, const std::optional<std::filesystem::path>& gnuplot, const FigureRequestOptions& fig,
            const std::string& base, const std::string& script) {
  if (!gnuplot || !fig.enabled) return;
  render_figure(batch, *gnuplot, base, script, fig.figure.keep_script);
}

// A figure with nothing to plot (a run too short for its observable, or an observable that
// starts after the end) is left out with a note; gnuplot would refuse it and lose the run.
// Its CSV is written all the same.
bool nothing_to_plot(const std::optional<std::filesystem::path>& gnuplot, const FigureRequestOptions& fig,
                     const std::string& base, bool has_data, const std::string& why) {
  if (!gnuplot || !fig.enabled || has_data) return false;
  std::cerr << fmt::format("note: {}.png not drawn: nothing to plot ({})\n", base, why);
  return true;
}

std::string physics_title(const SimulateScene& scene) {
  const auto& p = scene.system;
  return fmt::format("{} beads, L = {}, H = {}, Γ = {}, f = {}", p.total(), format_number(p.box), format_number(p.room),
                     format_number(p.drive.amplitude), format_number(p.drive.frequency));
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RunError("cannot write " + path.string());
}

}  // namespace

// ---- state ---------------------------------------------------------------------------

void SimulateState::make_observers(const SimulateScene& scene) {
  if (scene.snapshots) snapshots = std::make_unique<edmd::SnapshotObserver>(scene.snapshots->times);
  if (scene.collision_angles)
    angles = std::make_unique<edmd::CollisionAngleObserver>(
        scene.species_count(), edmd::CollisionAngleOptions{scene.collision_angles->bins, scene.collision_angles->start});
  if (scene.plate_phases)
    phases = std::make_unique<edmd::PlatePhaseObserver>(scene.species_count(), scene.plate_phases->bins,
                                                        scene.plate_phases->start);
  segregation.clear();
  if (scene.segregation) segregation_of(scene, run);
}

edmd::SegregationObserver* SimulateState::segregation_of(const SimulateScene& scene, std::uint32_t r) {
  if (!scene.segregation) return nullptr;
  while (segregation.size() <= r) {
    edmd::SystemParams p = scene.system;
    p.seed += segregation.size();
    segregation.push_back(std::make_unique<edmd::SegregationObserver>(p, scene.segregation->options));
  }
  return segregation[r].get();
}

// ---- segregation over the runs ---------------------------------------------------------

SegregationAggregate aggregate_segregation(const SimulateScene& scene, const SimulateState& state) {
  SegregationAggregate agg;
  if (!scene.segregation || state.segregation.empty()) return agg;
  const auto& runs = state.segregation;
  std::size_t samples = std::numeric_limits<std::size_t>::max();
  for (const auto& r : runs) samples = std::min(samples, r->samples().size());
  for (std::size_t k = 0; k < samples; ++k) {
    std::vector<double> s, rel, len;
    for (const auto& r : runs) {
      const auto& x = r->samples()[k];
      s.push_back(x.statistic);
      rel.push_back(x.relabelled_mean);
      len.push_back(x.length);
    }
    SegregationAggregate::Point p;
    p.time = runs.front()->samples()[k].time;
    const MeanError ms = mean_error(s), mr = mean_error(rel), ml = mean_error(len);
    p.s = ms.mean, p.s_error = ms.error;
    p.s_relabelled = mr.mean, p.s_relabelled_error = mr.error;
    p.length = ml.mean, p.length_error = ml.error, p.runs = ml.n;
    agg.points.push_back(p);
  }
  const double from = scene.segregation->fit_from;
  std::vector<double> exponents, ratios;
  for (const auto& r : runs) {
    agg.run_fits.push_back(r->fit_length(from));
    agg.verdicts.push_back(r->verdict());
    if (agg.run_fits.back().points >= 3) exponents.push_back(agg.run_fits.back().exponent);
    ratios.push_back(agg.verdicts.back().ratio);
    agg.segregated_runs += agg.verdicts.back().segregated ? 1 : 0;
  }
  std::vector<std::pair<double, double>> mean_curve;
  for (const auto& p : agg.points)
    if (p.time >= from) mean_curve.emplace_back(p.time, p.length);
  agg.mean_fit = edmd::fit_power_law(mean_curve);
  const MeanError me = mean_error(exponents);
  agg.exponent_mean = me.mean, agg.exponent_error = me.error, agg.fitted_runs = me.n;
  const MeanError mr = mean_error(ratios);
  agg.ratio_mean = mr.mean, agg.ratio_error = mr.error;
  agg.segregated = 2 * agg.segregated_runs > int(runs.size());
  agg.max_p = 0.0;
  agg.min_p = 1.0;
  agg.min_confidence = 1.0;
  for (const auto& v : agg.verdicts) {
    agg.max_p = std::max(agg.max_p, v.p_value);
    agg.min_p = std::min(agg.min_p, v.p_value);
    agg.min_confidence = std::min(agg.min_confidence, v.confidence);
  }
  // Mobility: pooled over runs (per-run mean x samples), error over runs.
  agg.mobility_centres = runs.front()->mobility_centres();
  const std::size_t bins = agg.mobility_centres.size();
  for (int w = 0; w < 2; ++w) {
    agg.mobility[w].assign(bins, kNaN);
    agg.mobility_error[w].assign(bins, kNaN);
    agg.mobility_samples[w].assign(bins, 0);
    for (std::size_t b = 0; b < bins; ++b) {
      double sum = 0.0;
      std::int64_t count = 0;
      std::vector<double> per_run;
      for (const auto& r : runs) {
        const double m = r->mobility(w == 1)[b];
        const std::int64_t c = r->mobility_counts(w == 1)[b];
        per_run.push_back(m);
        if (c > 0) sum += m * double(c), count += c;
      }
      agg.mobility_samples[w][b] = count;
      if (count > 0) agg.mobility[w][b] = sum / double(count);
      agg.mobility_error[w][b] = mean_error(per_run).error;
    }
  }
  return agg;
}

// ---- outputs ---------------------------------------------------------------------------

void write_simulate_outputs(const SimulateScene& scene, const SimulateState& state, const Metadata& metadata,
                            OutputBatch& batch, const std::optional<std::filesystem::path>& gnuplot) {
  const std::size_t n_species = scene.species_count();
  XyzCell cell;
  cell.box = scene.system.box;
  cell.height = scene.system.room + 1.0;
  cell.species = scene.system.restitution.species;

  // The final state of every run (bit for bit: shortest round-trip numbers).
  {
    std::string text;
    for (std::size_t r = 0; r < state.completed.size(); ++r) {
      const RunRecord& rec = state.completed[r];
      text += xyz_frame(cell, rec.time, rec.final_state, {{"run", std::to_string(r + 1)}, {"seed", std::to_string(rec.seed)}});
    }
    write_text(batch.stage("final.xyz"), text);
  }

  // Events of every run.
  {
    CsvWriter csv(batch.stage("events.csv"),
                  with_columns(metadata, "run (1-based), seed, t_end; events by type: pair (bead-bead collisions), "
                                         "bottom, top (plate impacts), cell (cell crossings), liftoff, recheck (riding "
                                         "horizons), stale (invalidated predictions); tc_pair, tc_plate: collisions "
                                         "made elastic by the TC model; ride_starts; held_pair: pair collisions with a "
                                         "bead riding a plate; contact_failures (should be 0)"),
                  {"run", "seed", "t_end", "events", "collisions", "pair", "bottom", "top", "cell", "liftoff",
                   "recheck", "stale", "tc_pair", "tc_plate", "ride_starts", "held_pair", "contact_failures"});
    for (std::size_t r = 0; r < state.completed.size(); ++r) {
      const auto& rec = state.completed[r];
      const auto& c = rec.counters;
      csv.row(r + 1, rec.seed, rec.time, c.events(), c.collisions(), c.pair, c.bottom, c.top, c.cell, c.liftoff,
              c.recheck, c.stale, c.tc_pair, c.tc_plate, c.ride_starts, c.held_pair, c.contact_failures);
    }
    csv.close();
  }

  if (scene.snapshots && state.snapshots) {
    const auto& frames = state.snapshots->frames();
    std::string text;
    for (const auto& f : frames) text += xyz_frame(cell, f.time, f.beads, {{"run", "1"}});
    write_text(batch.stage("snapshots.xyz"), text);
    std::vector<ProjectionPanel> panels;
    for (const auto& f : frames) {
      ProjectionPanel panel;
      panel.time = f.time;
      panel.by_species.resize(n_species);
      for (const auto& b : f.beads) panel.by_species[b.species].emplace_back(b.x, b.y);
      panels.push_back(std::move(panel));
    }
    const std::string title = fmt::format("{}: x-y projections, {} dark, {} white; {}", scene.name,
                                          scene.species_name(0), n_species > 1 ? scene.species_name(1) : "-",
                                          physics_title(scene));
    if (!nothing_to_plot(gnuplot, scene.snapshots->figure, "snapshots", !panels.empty(), "no snapshot time was reached"))
      render(batch, gnuplot, scene.snapshots->figure, "snapshots",
           projection_script(scene.snapshots->figure.figure, "snapshots.png", title, scene.system.box,
                             scene.system.restitution.species, panels, int(scene.snapshots->columns)));
  }

  if (scene.collision_angles && state.angles) {
    const auto& obs = *state.angles;
    const auto pairs = species_pairs(n_species);
    const double width = 0.5 * std::numbers::pi / obs.bins();
    CsvWriter csv(batch.stage("collision_angles.csv"),
                  with_columns(metadata, "pair: the two species; bin; theta: bin centre, the angle between the "
                                         "horizontal plane and the line of centres (rad), theta_deg (degrees); count: "
                                         "collisions of that pair in the bin (all runs, t >= start); held: of count, those "
                                         "with a bead riding a plate (the plate takes part of the impulse); density: "
                                         "count / (total of the pair x bin width), 1/rad (nan: the pair never collided); eps_eff: mean ratio of the "
                                         "pair's horizontal kinetic energy after / before over the collisions not held "
                                         "(nan: none)"),
                  {"pair", "bin", "theta", "theta_deg", "count", "held", "density", "eps_eff"});
    std::vector<Curve> density, effective;
    int last_bin = 0;  // the x range ends a little past the last collision
    for (const auto& [a, b] : pairs) {
      const auto& counts = obs.counts(obs.pair_index(a, b));
      for (int k = 0; k < obs.bins(); ++k)
        if (counts[std::size_t(k)] > 0) last_bin = std::max(last_bin, k);
    }
    const double theta_max = std::min(90.0, 5.0 * std::ceil((last_bin + 1.5) * width * kDegree / 5.0));
    for (const auto& [a, b] : pairs) {
      const std::size_t p = obs.pair_index(a, b);
      const auto& counts = obs.counts(p);
      const auto eff = obs.effective_restitution(p);
      const std::int64_t total = obs.total(p);
      Curve d = pair_style(a, b), e = pair_style(a, b);
      d.label = fmt::format("{} ({} collisions)", pair_label(scene, a, b), total);
      e.label = pair_label(scene, a, b);
      for (int k = 0; k < obs.bins(); ++k) {
        const double dens = total > 0 ? double(counts[std::size_t(k)]) / (double(total) * width) : kNaN;
        csv.row(pair_label(scene, a, b), k, obs.bin_centre(k), obs.bin_centre(k) * kDegree, counts[std::size_t(k)],
                obs.held(p)[std::size_t(k)], dens, eff[std::size_t(k)]);
        d.points.emplace_back(obs.bin_centre(k) * kDegree, dens / kDegree);
        // The inset shows the bins with enough collisions for a mean (the CSV has them all).
        const double free = double(counts[std::size_t(k)] - obs.held(p)[std::size_t(k)]);
        const bool enough = free >= std::max(10.0, 1e-4 * double(total));
        e.points.emplace_back(obs.bin_centre(k) * kDegree, enough ? eff[std::size_t(k)] : kNaN);
      }
      density.push_back(std::move(d));
      effective.push_back(std::move(e));
    }
    csv.close();
    const std::string title = fmt::format("{}: collision angles for t >= {} ({}); inset: ε_eff(θ) in bins of >= max(10, 1e-4 n) collisions", scene.name,
                                          format_number(scene.collision_angles->start), physics_title(scene));
    std::int64_t collisions = 0;
    for (const auto& [a, b] : pairs) collisions += obs.total(obs.pair_index(a, b));
    if (!nothing_to_plot(gnuplot, scene.collision_angles->figure, "collision_angles", collisions > 0,
                         fmt::format("no pair collision at t >= observe.collision_angles.start = {}",
                                     format_number(scene.collision_angles->start))))
      render(batch, gnuplot, scene.collision_angles->figure, "collision_angles",
           collision_angle_script(scene.collision_angles->figure.figure, "collision_angles.png", title, density,
                                  effective, theta_max));
  }

  if (scene.plate_phases && state.phases) {
    const auto& obs = *state.phases;
    const double width = 2.0 * std::numbers::pi / obs.bins();
    CsvWriter csv(batch.stage("plate_phases.csv"),
                  with_columns(metadata, "species; plate: bottom | top; bin; phase: bin centre, the plate phase "
                                         "omega t in [0, 2 pi) at the impact (rad); count: impacts (all runs, t >= "
                                         "start); density: count / (impacts of the species on that plate x bin "
                                         "width), 1/rad (nan: no impact of the species on that plate)"),
                  {"species", "plate", "bin", "phase", "count", "density"});
    for (std::size_t s = 0; s < n_species; ++s) {
      std::vector<Curve> curves;
      for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top}) {
        const auto& counts = obs.counts(s, plate);
        const std::int64_t total = std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
        const char* name = plate == core::Plate::Bottom ? "bottom" : "top";
        Curve c;
        c.label = fmt::format("{} plate ({} impacts)", name, total);
        c.dashtype = plate == core::Plate::Bottom ? 1 : 2;
        c.colour = plate == core::Plate::Bottom ? "#000000" : "#8c8c8c";
        for (int k = 0; k < obs.bins(); ++k) {
          const double dens = total > 0 ? double(counts[std::size_t(k)]) / (double(total) * width) : kNaN;
          csv.row(scene.species_name(s), name, k, (k + 0.5) * width, counts[std::size_t(k)], dens);
          c.points.emplace_back(k * width, dens);  // steps: drawn from each bin's left edge
        }
        if (!c.points.empty()) c.points.emplace_back(2.0 * std::numbers::pi, c.points.back().second);
        curves.push_back(std::move(c));
      }
      const std::string base = "plate_phases_" + scene.species_name(s);
      const std::string title = fmt::format("{}: plate phases at the impacts of {} (ε = {}) for t >= {}; {}", scene.name,
                                            scene.species_name(s), format_number(scene.system.restitution.plate[s]),
                                            format_number(scene.plate_phases->start), physics_title(scene));
      bool impacts = false;
      for (const auto& c : curves)
        for (const auto& pt : c.points) impacts = impacts || std::isfinite(pt.second);
      if (!nothing_to_plot(gnuplot, scene.plate_phases->figure, base, impacts,
                           fmt::format("no impact of {} at t >= observe.plate_phases.start = {}", scene.species_name(s),
                                       format_number(scene.plate_phases->start))))
        render(batch, gnuplot, scene.plate_phases->figure, base,
             plate_phase_script(scene.plate_phases->figure.figure, base + ".png", title, curves));
    }
    csv.close();
  }

  if (scene.segregation && !state.segregation.empty()) {
    const SegregationAggregate agg = aggregate_segregation(scene, state);
    const int runs = int(state.segregation.size());
    {
      CsvWriter csv(batch.stage("segregation.csv"),
                    with_columns(metadata, fmt::format(
                        "t: sample time; over the {} run(s): S: occupancy-weighted mean square of the tile order "
                        "parameter psi = (n_{} - n_rest)/n, mean and standard error (nan for one run); S_relabelled: "
                        "the same with the species labels randomly permuted (a mixture); L: characteristic length "
                        "2 pi / k1 (bead diameters); L_runs: runs with a finite L", runs, scene.species_name(0))),
                    {"t", "S", "S_error", "S_relabelled", "S_relabelled_error", "L", "L_error", "L_runs"});
      for (const auto& p : agg.points)
        csv.row(p.time, p.s, p.s_error, p.s_relabelled, p.s_relabelled_error, p.length, p.length_error, p.runs);
      csv.close();
    }
    {
      CsvWriter csv(batch.stage("segregation_runs.csv"),
                    with_columns(metadata, "run (1-based), seed, t; S, S_relabelled (mean over relabellings), "
                                           "S_relabelled_max, L of that run"),
                    {"run", "seed", "t", "S", "S_relabelled", "S_relabelled_max", "L"});
      for (int r = 0; r < runs; ++r)
        for (const auto& s : state.segregation[std::size_t(r)]->samples())
          csv.row(r + 1, scene.system.seed + std::uint64_t(r), s.time, s.statistic, s.relabelled_mean,
                  s.relabelled_max, s.length);
      csv.close();
    }
    {
      CsvWriter csv(batch.stage("segregation_fit.csv"),
                    with_columns(metadata, fmt::format(
                        "run: 1-based, 'mean_curve' or 'over_runs'; L = prefactor t^exponent fitted in log-log over "
                        "t >= {}, exponent_error: its standard error, points: samples fitted; the verdict from the "
                        "last sample: segregated (1/0), ratio S/mean(S_relabelled), p_value (1 + relabellings with "
                        "S_rel >= S)/(M + 1), confidence 1 - p. Row 'mean_curve': the fit of the mean L(t), the "
                        "majority verdict, the mean ratio, the largest p and the smallest confidence; row 'over_runs': "
                        "the mean exponent and its standard error over the runs, points = runs fitted, segregated = "
                        "runs judged segregated, ratio = standard error of the ratio", format_number(scene.segregation->fit_from))),
                    {"run", "seed", "exponent", "exponent_error", "prefactor", "points", "segregated", "ratio",
                     "p_value", "confidence"});
      for (int r = 0; r < runs; ++r) {
        const auto& f = agg.run_fits[std::size_t(r)];
        const auto& v = agg.verdicts[std::size_t(r)];
        const bool ok = f.points >= 3;
        csv.row(std::to_string(r + 1), std::to_string(scene.system.seed + std::uint64_t(r)), ok ? f.exponent : kNaN,
                ok ? f.exponent_error : kNaN, ok ? f.prefactor : kNaN, f.points, v.segregated ? 1 : 0, v.ratio,
                v.p_value, v.confidence);
      }
      const auto& m = agg.mean_fit;
      const bool ok = m.points >= 3;
      csv.row("mean_curve", "", ok ? m.exponent : kNaN, ok ? m.exponent_error : kNaN, ok ? m.prefactor : kNaN,
              m.points, agg.segregated ? 1 : 0, agg.ratio_mean, agg.max_p, agg.min_confidence);
      csv.row("over_runs", "", agg.exponent_mean, agg.exponent_error, kNaN, agg.fitted_runs, agg.segregated_runs,
              agg.ratio_error, agg.max_p, agg.min_confidence);
      csv.close();
    }
    {
      const auto& o = scene.segregation->options;
      CsvWriter csv(batch.stage("mobility.csv"),
                    with_columns(metadata, fmt::format(
                        "window: early (samples with {} <= t < {}) or late (t >= {}); psi: bin centre of the local "
                        "order parameter of a bead's tile; mobility: mean horizontal kinetic energy (vx^2 + vy^2)/2 "
                        "of the beads in that bin, pooled over runs; mobility_error: standard error over runs (nan "
                        "for one run); samples: bead samples", format_number(o.early_from), format_number(o.early_to),
                        format_number(o.late_from))),
                    {"window", "psi", "mobility", "mobility_error", "samples"});
      for (int w = 0; w < 2; ++w)
        for (std::size_t b = 0; b < agg.mobility_centres.size(); ++b)
          csv.row(w == 0 ? "early" : "late", agg.mobility_centres[b], agg.mobility[w][b], agg.mobility_error[w][b],
                  agg.mobility_samples[w][b]);
      csv.close();
    }
    std::vector<ErrorPoint> points;
    for (const auto& p : agg.points) points.push_back({p.time, p.length, p.length_error});
    std::optional<PowerLawLine> line;
    if (agg.mean_fit.points >= 3) {
      double last = 0.0;
      for (const auto& p : agg.points) last = std::max(last, p.time);
      line = PowerLawLine{agg.mean_fit.prefactor, agg.mean_fit.exponent, std::max(scene.segregation->fit_from, 1e-12),
                          last,
                          fmt::format("L ∝ t^{:.3f} ± {:.3f}", agg.mean_fit.exponent,
                                      runs > 1 && std::isfinite(agg.exponent_error) ? agg.exponent_error
                                                                                    : agg.mean_fit.exponent_error)};
    }
    const std::string verdict = fmt::format("{} ({} of {} runs)", agg.segregated ? "segregated" : "mixed",
                                            agg.segregated_runs, runs);
    // (Log axes: only t > 0 and L > 0 can be drawn.)
    const bool lengths = std::any_of(points.begin(), points.end(),
                                     [](const ErrorPoint& q) { return q.x > 0.0 && q.y > 0.0 && std::isfinite(q.y); });
    if (!nothing_to_plot(gnuplot, scene.segregation->figure, "segregation", lengths,
                         "no sample with a characteristic length yet: the run is shorter than the observable needs"))
      render(batch, gnuplot, scene.segregation->figure, "segregation",
           length_script(scene.segregation->figure.figure, "segregation.png",
                         fmt::format("{}: characteristic length over {} run(s): {}; {}", scene.name, runs, verdict,
                                     physics_title(scene)),
                         points,
                         runs > 1 ? fmt::format("L(t), mean ± standard error over {} runs", runs) : "L(t), one run",
                         line));
    std::vector<ErrorPoint> early, late;
    for (std::size_t b = 0; b < agg.mobility_centres.size(); ++b) {
      early.push_back({agg.mobility_centres[b], agg.mobility[0][b], agg.mobility_error[0][b]});
      late.push_back({agg.mobility_centres[b], agg.mobility[1][b], agg.mobility_error[1][b]});
    }
    const auto finite = [](const ErrorPoint& q) { return std::isfinite(q.y); };
    if (!nothing_to_plot(gnuplot, scene.segregation->figure, "mobility",
                         std::any_of(early.begin(), early.end(), finite) || std::any_of(late.begin(), late.end(), finite),
                         "no mobility sample in the early or late window"))
      render(batch, gnuplot, scene.segregation->figure, "mobility",
           mobility_script(scene.segregation->figure.figure, "mobility.png",
                           fmt::format("{}: mobility against the local order parameter; {}", scene.name,
                                       physics_title(scene)),
                           early, late));
  }
}

// ---- summary ---------------------------------------------------------------------------

std::vector<std::string> observer_summary(const SimulateScene& scene, const SimulateState& state) {
  std::vector<std::string> lines;
  if (scene.snapshots && state.snapshots) {
    std::vector<std::string> times;
    for (const auto& f : state.snapshots->frames()) times.push_back(fmt::format("{:.6g}", f.time));
    lines.push_back(fmt::format("snapshots: {} frame{} (run 1) at t = {}", times.size(), times.size() == 1 ? "" : "s",
                                join(times)));
  }
  if (scene.collision_angles && state.angles) {
    const auto& obs = *state.angles;
    std::vector<std::string> parts;
    for (const auto& [a, b] : species_pairs(scene.species_count())) {
      const std::size_t p = obs.pair_index(a, b);
      const std::int64_t held = obs.total_held(p);
      if (obs.total(p) == 0) {
        parts.push_back(fmt::format("{} none (n = 0)", pair_label(scene, a, b)));
        continue;
      }
      parts.push_back(fmt::format("{} {:.2f}° (n = {}{})", pair_label(scene, a, b), obs.mean_angle(p) * kDegree,
                                  obs.total(p), held ? fmt::format(", {} with a riding bead", held) : ""));
    }
    lines.push_back(fmt::format("collision angles (t >= {}): mean θ {}", format_number(scene.collision_angles->start),
                                join(parts)));
  }
  if (scene.plate_phases && state.phases) {
    std::int64_t total = 0;
    for (std::size_t s = 0; s < scene.species_count(); ++s)
      for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top})
        for (const auto c : state.phases->counts(s, plate)) total += c;
    lines.push_back(fmt::format("plate phases (t >= {}): {} impacts histogrammed",
                                format_number(scene.plate_phases->start), total));
  }
  if (scene.segregation && !state.segregation.empty()) {
    const SegregationAggregate agg = aggregate_segregation(scene, state);
    const int runs = int(state.segregation.size());
    if (!agg.points.empty()) {
      const auto& last = agg.points.back();
      lines.push_back(fmt::format("segregation at t = {}: S = {:.4g}{}, S_relabelled = {:.4g}, L = {:.4g}{} "
                                  "({} samples)",
                                  fmt::format("{:.6g}", last.time), last.s,
                                  std::isfinite(last.s_error) ? fmt::format(" ± {:.2g}", last.s_error) : "",
                                  last.s_relabelled, last.length,
                                  std::isfinite(last.length_error) ? fmt::format(" ± {:.2g}", last.length_error) : "",
                                  agg.points.size()));
    }
    if (agg.mean_fit.points >= 3) {
      std::string spread;
      if (runs > 1 && agg.fitted_runs >= 2)
        spread = fmt::format("; over {} runs {:.3f} ± {:.3f} (standard error)", agg.fitted_runs, agg.exponent_mean,
                             agg.exponent_error);
      lines.push_back(fmt::format("power law L ∝ t^a over t >= {}: a = {:.3f} ± {:.3f} (fit of the mean L(t), {} "
                                  "points){}",
                                  format_number(scene.segregation->fit_from), agg.mean_fit.exponent,
                                  agg.mean_fit.exponent_error, agg.mean_fit.points, spread));
    } else {
      lines.push_back(fmt::format("power law: not fitted (fewer than 3 samples with t >= {})",
                                  format_number(scene.segregation->fit_from)));
    }
    if (runs == 1) {
      lines.push_back("verdict: " + agg.verdicts.front().report());
    } else {
      lines.push_back(fmt::format("verdict: {} (the majority: {} of {} runs segregated); S/S_relabelled = {:.4g} ± "
                                  "{:.2g}; p from {:.4g} to {:.4g} over the runs (confidence of segregation 1 - p)",
                                  agg.segregated ? "SEGREGATED" : "mixed", agg.segregated_runs, runs, agg.ratio_mean,
                                  agg.ratio_error, agg.min_p, agg.max_p));
    }
  }
  return lines;
}

}  // namespace syncseg::tools
