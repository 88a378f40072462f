// [observe.segregation]: the x-y order parameter psi on square tiles, per run
// (edmd::SegregationObserver): S(t) against random relabellings, the characteristic length
// L(t) and its power-law fit, the mobility against psi and the segregated/mixed verdict,
// aggregated over the runs like the paper's Fig. 6. Also phase-diagram's [verdict], the
// same observer sampled once at each run's end.

#include "syncseg/tools/observers/segregation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {
namespace {

using core::kNaN;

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
  edmd::PowerLawFit mean_fit;                        ///< of the mean L(t)
  double exponent_mean = 0.0, exponent_error = 0.0;  ///< over runs (error NaN for one run)
  int fitted_runs = 0;
  int segregated_runs = 0;
  bool segregated = false;  ///< the majority verdict
  double ratio_mean = 0.0, ratio_error = 0.0, min_p = 1.0, max_p = 0.0, min_confidence = 0.0;
  std::vector<double> mobility_centres;
  std::vector<double> mobility[2], mobility_error[2];  ///< [0] early, [1] late
  std::vector<std::int64_t> mobility_samples[2];
};
SegregationAggregate aggregate(const std::vector<std::unique_ptr<edmd::SegregationObserver>>& runs, double from) {
  SegregationAggregate agg;
  if (runs.empty()) return agg;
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

struct SegregationTables {
  TableSpec segregation, verdict;
};

SegregationTables make_tables() {
  const edmd::SegregationOptions seg;
  std::vector<KeySpec> verdict_keys = {
      number_key("tile", seg.tile, Range::at_least(1), "bead diameters", "tile side (<= box / 2)", true),
      number_key("interval", seg.interval, Range::greater_than(0), "time units", "time between samples", true),
      number_key("start", seg.start, Range::at_least(0), "time units", "first sample", true),
      integer_key("relabellings", seg.relabellings, Range::between(19, 100000), "",
                  "random relabellings M for the verdict (p >= 1/(M+1))"),
      number_key("threshold", seg.threshold, Range::greater_than(0), "",
                 "S / mean(S_relabelled) above which (and above every relabelling) the state is segregated", true),
  };
  std::vector<KeySpec> mobility_keys = {
      integer_key("mobility_bins", seg.mobility_bins, Range::between(2, 1000), "", "bins of psi in [-1, 1]"),
      number_key("early_from", seg.early_from, Range::at_least(0), "time units", "early window of the mobility", true),
      number_key("early_to", seg.early_to, Range::at_least(0), "time units", "... to (> early_from)", true),
      number_key("late_from", seg.late_from, Range::at_least(0), "time units", "late window: from here to the end",
                 true),
  };
  const KeySpec relabel_seed = integer_key("seed", std::int64_t(seg.seed), Range::between(0, 9.007199254740992e15), "",
                                           "seed of the relabellings");
  std::vector<KeySpec> keys = verdict_keys;
  for (auto& k : mobility_keys) keys.push_back(std::move(k));
  keys.push_back(relabel_seed);
  keys.push_back(
      number_key("fit_from", 1.0, Range::at_least(0), "time units", "L(t) is fitted by a power law over t >= this"));
  TableSpec segregation = observer_table(
      "segregation",
      "the x-y order parameter psi on square tiles: S(t) against random relabellings, the characteristic length "
      "L(t) and its power-law fit, the mobility against psi, and the segregated/mixed verdict (the paper's Fig. 6)",
      std::move(keys), 1100, 750, "L(t) with error bars (and the mobility as a second PNG)");
  // The sweep's verdict is taken once, at each run's end: no sample times to choose.
  std::vector<KeySpec> end_verdict_keys;
  for (const auto& k : verdict_keys)
    if (k.name != "interval" && k.name != "start") end_verdict_keys.push_back(k);
  end_verdict_keys.push_back(relabel_seed);
  end_verdict_keys.push_back(number_key(
      "history_interval", 0.0, Range::at_least(0), "time units",
      "0: the verdict is taken at t_end only; > 0: also every this long before (run.t_end must be a whole number of "
      "them), for the verdict's history and run.early_stop_hold"));
  TableSpec verdict = table_spec(
      "verdict",
      "the segregated/mixed verdict of each run, taken at its end: S, the occupancy-weighted mean square of psi = "
      "(n_first - n_others)/(n_first + n_others) on square tiles (the first species against the others), against "
      "random relabellings of the species (edmd::SegregationObserver)",
      end_verdict_keys);

  return {std::move(segregation), std::move(verdict)};
}

struct Request {
  edmd::SegregationOptions options;
  double fit_from = 1.0;  ///< L(t) is fitted over samples with t >= fit_from
  FigureRequestOptions figure;
};

// [observe.segregation] of a simulate scene, or (sweep) a phase-diagram's [verdict]: sampled
// once, at t_end, for the verdict only.
Request read_request(const SceneDocument& doc, const SimulateScene& scene, bool sweep) {
  const edmd::SystemParams& p = scene.system;
  const std::vector<std::string>& names = p.restitution.species;
  const std::size_t n = names.size();
  const std::string seg_table = sweep ? "verdict" : "observe.segregation";
  Request r;
  edmd::SegregationOptions& o = r.options;
  const auto key = [&](const char* leaf) { return seg_table + "." + leaf; };
  o.tile = doc.number(key("tile"));
  // The sweep samples at t_end (the verdict's time), and every verdict.history_interval
  // before it when asked; simulate on its grid of times.
  const double history = sweep ? doc.number(key("history_interval")) : 0.0;
  o.interval = sweep ? (history > 0.0 ? history : scene.t_end) : doc.number(key("interval"));
  o.start = sweep ? o.interval : doc.number(key("start"));
  if (history > 0.0) {
    // The last sample must fall on t_end itself (scheduled() snaps within a rounding).
    constexpr double kWholeNumber = 1e-9;  // relative: far above k * interval's rounding, far below one sample
    const double samples = scene.t_end / history;
    if (samples > 1e6 || std::abs(samples - std::round(samples)) > kWholeNumber * samples || samples < 1.0)
      doc.fail_out_of_range(key("history_interval"), format_number(history),
                            fmt::format("0, or run.t_end = {} over a whole number of samples from 1 to 1e6",
                                        format_number(scene.t_end)));
  }
  o.end = scene.t_end;
  o.relabellings = int(doc.integer(key("relabellings")));
  o.threshold = doc.number(key("threshold"));
  o.seed = std::uint64_t(doc.integer(key("seed")));
  if (sweep) {
    // No mobility windows: only the verdict is asked for. (late_from beyond any run.)
    o.early_from = 0.0;
    o.early_to = std::numeric_limits<double>::min();
    o.late_from = std::numeric_limits<double>::max();
    r.figure.enabled = false;
  } else {
    o.mobility_bins = int(doc.integer(key("mobility_bins")));
    o.early_from = doc.number(key("early_from"));
    o.early_to = doc.number(key("early_to"));
    o.late_from = doc.number(key("late_from"));
    r.fit_from = doc.number(key("fit_from"));
    r.figure = read_figure_request(doc, seg_table);
  }
  std::map<std::string, std::string> seg_keys;
  for (const char* leaf : {"tile", "interval", "start", "relabellings", "threshold", "early_from", "early_to",
                           "late_from", "mobility_bins"})
    seg_keys[std::string("observe.segregation.") + leaf] = key(leaf);
  doc.validate_with([&] { o.validate(p.box); }, seg_keys);
  if (n < 2) doc.fail(sweep ? "species" : seg_table, fmt::format("[{}] needs at least two species", seg_table));
  // A species without beads makes every verdict "mixed" (and, in a sweep, every
  // prediction that counts it meaningless).
  std::size_t with_any = 0;
  for (std::size_t s = 0; s < n; ++s) with_any += p.counts[s] > 0 ? 1 : 0;
  for (std::size_t s = 0; s < n; ++s)
    if (p.counts[s] == 0 && (sweep || with_any < 2)) {
      const std::string where =
          doc.has("species." + names[s] + ".beads") ? "species." + names[s] + ".beads" : "system.beads";
      doc.fail(where, fmt::format("species {} has no beads ({} = {}): [{}] needs beads of {}", names[s], where,
                                  where == "system.beads" ? std::to_string(p.total()) : "0", seg_table,
                                  sweep ? "every species" : "at least two species"));
    }
  if (o.start > scene.t_end)
    doc.fail(key("start"), fmt::format("key '{}' = {} is out of range: allowed <= run.t_end = {}", key("start"),
                                       format_number(o.start), format_number(scene.t_end)));
  // Each sample visits every bead and relabels them M times: more than a million per run is a
  // typo, as for run.invariant_checks (an interval of 1e-300 added nothing to t, for ever).
  constexpr double kMaxSamplesPerRun = 1e6;
  if ((o.end - o.start) / o.interval > kMaxSamplesPerRun)
    doc.fail_out_of_range(key("interval"), format_number(o.interval),
                          fmt::format(">= (run.t_end - {}) / 1e6 = {:.3g} (at most a million samples per run)",
                                      key("start"), (o.end - o.start) / kMaxSamplesPerRun));
  return r;
}

class Segregation final : public SceneObserver {
 public:
  explicit Segregation(Request r) : SceneObserver(r.figure), options_(r.options), fit_from_(r.fit_from) {}

  void start(const SimulateScene& scene, std::uint32_t run) override {
    runs_.clear();
    (void)of_run(scene, run);
  }

  void attach(const SimulateScene& scene, edmd::Simulation& sim, std::uint32_t run) override {
    sim.add_observer(of_run(scene, run));
  }

  const edmd::Observer* edmd_observer(std::uint32_t run) const override {
    return run < runs_.size() ? runs_[run].get() : nullptr;
  }

  void save(BinaryWriter& w) const override {
    w.put(std::uint64_t(runs_.size()));
    for (const auto& s : runs_) w.put_string(observer_blob(s.get()));
  }

  void load(const SimulateScene& scene, BinaryReader& r, std::uint32_t run) override {
    const auto seg = r.get<std::uint64_t>();
    // One per run begun: the current run's too, unless the checkpoint falls between runs.
    if (seg < run || seg > std::uint64_t(run) + 1) throw std::runtime_error("corrupt segregation data");
    for (std::uint64_t k = 0; k < seg; ++k) {
      const std::string blob = r.get_string();
      load_observer_blob(of_run(scene, std::uint32_t(k)), blob, "segregation");
    }
  }

  void write_outputs(const OutputContext& out) const override {
    if (runs_.empty()) return;
    const SegregationAggregate agg = aggregate(runs_, fit_from_);
    write_means(out, agg);
    write_runs(out);
    write_fit(out, agg);
    write_mobility(out, agg);
    draw_length(out, agg);
    draw_mobility(out, agg);
  }

  std::vector<std::string> summary(const SimulateScene&) const override {
    std::vector<std::string> lines;
    if (runs_.empty()) return lines;
    const SegregationAggregate agg = aggregate(runs_, fit_from_);
    const int runs = int(runs_.size());
    if (!agg.points.empty()) {
      const auto& last = agg.points.back();
      lines.push_back(fmt::format(
          "segregation at t = {}: S = {:.4g}{}, S_relabelled = {:.4g}, L = {:.4g}{} "
          "({} samples)",
          fmt::format("{:.6g}", last.time), last.s,
          std::isfinite(last.s_error) ? fmt::format(" ± {:.2g}", last.s_error) : "", last.s_relabelled, last.length,
          std::isfinite(last.length_error) ? fmt::format(" ± {:.2g}", last.length_error) : "", agg.points.size()));
    }
    if (agg.mean_fit.points >= 3) {
      std::string spread;
      if (runs > 1 && agg.fitted_runs >= 2)
        spread = fmt::format("; over {} runs {:.3f} ± {:.3f} (standard error)", agg.fitted_runs, agg.exponent_mean,
                             agg.exponent_error);
      lines.push_back(fmt::format(
          "power law L ∝ t^a over t >= {}: a = {:.3f} ± {:.3f} (fit of the mean L(t), {} "
          "points){}",
          format_number(fit_from_), agg.mean_fit.exponent, agg.mean_fit.exponent_error, agg.mean_fit.points, spread));
    } else {
      lines.push_back(
          fmt::format("power law: not fitted (fewer than 3 samples with t >= {})", format_number(fit_from_)));
    }
    if (runs == 1) {
      lines.push_back("verdict: " + agg.verdicts.front().report());
    } else {
      lines.push_back(
          fmt::format("verdict: {} (the majority: {} of {} runs segregated); S/S_relabelled = {:.4g} ± "
                      "{:.2g}; p from {:.4g} to {:.4g} over the runs (confidence of segregation 1 - p)",
                      agg.segregated ? "SEGREGATED" : "mixed", agg.segregated_runs, runs, agg.ratio_mean,
                      agg.ratio_error, agg.min_p, agg.max_p));
    }
    return lines;
  }

 private:
  // The observer of run `r`, made on first use (run k's seed is system.seed + k).
  edmd::SegregationObserver* of_run(const SimulateScene& scene, std::uint32_t r) {
    while (runs_.size() <= r) {
      edmd::SystemParams p = scene.system;
      p.seed += runs_.size();
      runs_.push_back(std::make_unique<edmd::SegregationObserver>(p, options_));
    }
    return runs_[r].get();
  }

  // segregation.csv: S, S_relabelled and L over the runs, per sample time.
  void write_means(const OutputContext& out, const SegregationAggregate& agg) const {
    const SimulateScene& scene = out.scene;
    const int runs = int(runs_.size());
    CsvWriter csv(out.batch.stage("segregation.csv"),
                  out.with_columns(fmt::format(
                      "t: sample time; over the {} run(s): S: occupancy-weighted mean square of the tile order "
                      "parameter psi = (n_{} - n_rest)/n, mean and standard error (nan for one run); S_relabelled: "
                      "the same with the species labels randomly permuted (a mixture); L: characteristic length "
                      "2 pi / k1 (bead diameters); L_runs: runs with a finite L",
                      runs, scene.species_name(0))),
                  {"t", "S", "S_error", "S_relabelled", "S_relabelled_error", "L", "L_error", "L_runs"});
    for (const auto& p : agg.points)
      csv.row(p.time, p.s, p.s_error, p.s_relabelled, p.s_relabelled_error, p.length, p.length_error, p.runs);
    csv.close();
  }

  // segregation_runs.csv: every run's samples.
  void write_runs(const OutputContext& out) const {
    const SimulateScene& scene = out.scene;
    const int runs = int(runs_.size());
    CsvWriter csv(out.batch.stage("segregation_runs.csv"),
                  out.with_columns("run (1-based), seed, t; S, S_relabelled (mean over relabellings), "
                                   "S_relabelled_max, L of that run"),
                  {"run", "seed", "t", "S", "S_relabelled", "S_relabelled_max", "L"});
    for (int r = 0; r < runs; ++r)
      for (const auto& s : runs_[std::size_t(r)]->samples())
        csv.row(r + 1, scene.system.seed + std::uint64_t(r), s.time, s.statistic, s.relabelled_mean, s.relabelled_max,
                s.length);
    csv.close();
  }

  // segregation_fit.csv: the power-law fits and the verdicts, per run and over the runs.
  void write_fit(const OutputContext& out, const SegregationAggregate& agg) const {
    const SimulateScene& scene = out.scene;
    const int runs = int(runs_.size());
    CsvWriter csv(out.batch.stage("segregation_fit.csv"),
                  out.with_columns(fmt::format(
                      "run: 1-based, 'mean_curve' or 'over_runs'; L = prefactor t^exponent fitted in log-log over "
                      "t >= {}, exponent_error: its standard error, points: samples fitted; the verdict from the "
                      "last sample: segregated (1/0), ratio S/mean(S_relabelled), p_value (1 + relabellings with "
                      "S_rel >= S)/(M + 1), confidence 1 - p. Row 'mean_curve': the fit of the mean L(t), the "
                      "majority verdict, the mean ratio, the largest p and the smallest confidence; row 'over_runs': "
                      "the mean exponent and its standard error over the runs, points = runs fitted, segregated = "
                      "runs judged segregated, ratio = standard error of the ratio",
                      format_number(fit_from_))),
                  {"run", "seed", "exponent", "exponent_error", "prefactor", "points", "segregated", "ratio", "p_value",
                   "confidence"});
    for (int r = 0; r < runs; ++r) {
      const auto& f = agg.run_fits[std::size_t(r)];
      const auto& v = agg.verdicts[std::size_t(r)];
      const bool ok = f.points >= 3;
      csv.row(std::to_string(r + 1), std::to_string(scene.system.seed + std::uint64_t(r)), ok ? f.exponent : kNaN,
              ok ? f.exponent_error : kNaN, ok ? f.prefactor : kNaN, f.points, v.segregated ? 1 : 0, v.ratio, v.p_value,
              v.confidence);
    }
    const auto& m = agg.mean_fit;
    const bool ok = m.points >= 3;
    csv.row("mean_curve", "", ok ? m.exponent : kNaN, ok ? m.exponent_error : kNaN, ok ? m.prefactor : kNaN, m.points,
            agg.segregated ? 1 : 0, agg.ratio_mean, agg.max_p, agg.min_confidence);
    csv.row("over_runs", "", agg.exponent_mean, agg.exponent_error, kNaN, agg.fitted_runs, agg.segregated_runs,
            agg.ratio_error, agg.max_p, agg.min_confidence);
    csv.close();
  }

  // mobility.csv: the mobility against psi, early and late.
  void write_mobility(const OutputContext& out, const SegregationAggregate& agg) const {
    const auto& o = options_;
    CsvWriter csv(out.batch.stage("mobility.csv"),
                  out.with_columns(fmt::format(
                      "window: early (samples with {} <= t < {}) or late (t >= {}); psi: bin centre of the local "
                      "order parameter of a bead's tile; mobility: mean horizontal kinetic energy (vx^2 + vy^2)/2 "
                      "of the beads in that bin, pooled over runs; mobility_error: standard error over runs (nan "
                      "for one run); samples: bead samples",
                      format_number(o.early_from), format_number(o.early_to), format_number(o.late_from))),
                  {"window", "psi", "mobility", "mobility_error", "samples"});
    for (int w = 0; w < 2; ++w)
      for (std::size_t b = 0; b < agg.mobility_centres.size(); ++b)
        csv.row(w == 0 ? "early" : "late", agg.mobility_centres[b], agg.mobility[w][b], agg.mobility_error[w][b],
                agg.mobility_samples[w][b]);
    csv.close();
  }

  // segregation.png: L(t) with error bars and the power law.
  void draw_length(const OutputContext& out, const SegregationAggregate& agg) const {
    const SimulateScene& scene = out.scene;
    const int runs = int(runs_.size());
    std::vector<ErrorPoint> points;
    for (const auto& p : agg.points) points.push_back({p.time, p.length, p.length_error});
    std::optional<PowerLawLine> line;
    if (agg.mean_fit.points >= 3) {
      double last = 0.0;
      for (const auto& p : agg.points) last = std::max(last, p.time);
      line = PowerLawLine{agg.mean_fit.prefactor, agg.mean_fit.exponent, std::max(fit_from_, 1e-12), last,
                          fmt::format("L ∝ t^{:.3f} ± {:.3f}", agg.mean_fit.exponent,
                                      runs > 1 && std::isfinite(agg.exponent_error) ? agg.exponent_error
                                                                                    : agg.mean_fit.exponent_error)};
    }
    const std::string verdict =
        fmt::format("{} ({} of {} runs)", agg.segregated ? "segregated" : "mixed", agg.segregated_runs, runs);
    // (Log axes: only t > 0 and L > 0 can be drawn.)
    const bool lengths = std::any_of(points.begin(), points.end(),
                                     [](const ErrorPoint& q) { return q.x > 0.0 && q.y > 0.0 && std::isfinite(q.y); });
    if (!out.nothing_to_plot(
            figure(), "segregation", lengths,
            "no sample with a characteristic length yet: the run is shorter than the observable needs"))
      out.render(figure(), "segregation",
                 length_script(
                     figure().figure, "segregation.png",
                     fmt::format("{}: characteristic length over {} run(s): {}; {}", scene.name, runs, verdict,
                                 physics_title(scene)),
                     points, runs > 1 ? fmt::format("L(t), mean ± standard error over {} runs", runs) : "L(t), one run",
                     line));
  }

  // mobility.png: the mobility against psi.
  void draw_mobility(const OutputContext& out, const SegregationAggregate& agg) const {
    const SimulateScene& scene = out.scene;
    std::vector<ErrorPoint> early, late;
    for (std::size_t b = 0; b < agg.mobility_centres.size(); ++b) {
      early.push_back({agg.mobility_centres[b], agg.mobility[0][b], agg.mobility_error[0][b]});
      late.push_back({agg.mobility_centres[b], agg.mobility[1][b], agg.mobility_error[1][b]});
    }
    const auto finite = [](const ErrorPoint& q) { return std::isfinite(q.y); };
    if (!out.nothing_to_plot(
            figure(), "mobility",
            std::any_of(early.begin(), early.end(), finite) || std::any_of(late.begin(), late.end(), finite),
            "no mobility sample in the early or late window"))
      out.render(figure(), "mobility",
                 mobility_script(figure().figure, "mobility.png",
                                 fmt::format("{}: mobility against the local order parameter; {}", scene.name,
                                             physics_title(scene)),
                                 early, late));
  }

  edmd::SegregationOptions options_;
  double fit_from_;
  std::vector<std::unique_ptr<edmd::SegregationObserver>> runs_;  ///< one per run begun
};

class SegregationBinding final : public ObserverBinding {
 public:
  std::string name() const override { return "segregation"; }
  TableSpec table() const override { return make_tables().segregation; }
  std::unique_ptr<SceneObserver> read(const SceneDocument& doc, SimulateScene& scene) const override {
    if (!doc.has("observe.segregation")) return nullptr;
    return std::make_unique<Segregation>(read_request(doc, scene, false));
  }
  void save_absent(BinaryWriter& w) const override { w.put(std::uint64_t(0)); }
  void skip_absent(BinaryReader& r) const override {
    const auto seg = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < seg; ++k) (void)r.get_string();
  }
};

}  // namespace

const ObserverBinding& segregation_binding() {
  static const SegregationBinding binding;
  return binding;
}

TableSpec verdict_table() { return make_tables().verdict; }

edmd::SegregationOptions read_verdict(const SceneDocument& doc, const SimulateScene& scene) {
  return read_request(doc, scene, true).options;
}

}  // namespace syncseg::tools
