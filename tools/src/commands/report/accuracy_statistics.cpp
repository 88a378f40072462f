// `report accuracy`'s statistics section: how the statistical error of the segregation
// verdict's ratio S / mean(S_relabelled) and of the L(t) power-law exponent falls with run
// time, over t_end and the number of seeds. The seeds run as jobs on threads (ThreadJobs);
// each seed's run is observed at every t_end, so one run per seed gives all the ends.
// The error is the standard error over seeds (sd/√n): no reference, the seeds' spread.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_edmd.hpp"
#include "syncseg/tools/jobs/jobs.hpp"

namespace syncseg::tools {

SeedRun run_seed(const edmd::SystemParams& params, const edmd::SegregationOptions& segregation,
                 const std::vector<double>& ends, double fit_from) {
  const auto t0 = std::chrono::steady_clock::now();
  edmd::Simulation sim(params);
  edmd::SegregationObserver observer(params, segregation);
  sim.add_observer(&observer);
  SeedRun run;
  for (const double end : ends) {
    if (sim.run_until(end) != edmd::RunStatus::Completed)
      throw RunError(fmt::format("seed {}: the run failed: {}", params.seed, sim.report()));
    run.ends.push_back(end);
    run.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto& samples = observer.samples();
    if (samples.empty()) throw RunError("no segregation sample by t = " + format_number(end));
    const auto& last = samples.back();
    run.ratio.push_back(last.relabelled_mean > 0.0 ? last.statistic / last.relabelled_mean : core::kNaN);
    std::vector<std::pair<double, double>> points;
    for (const auto& s : samples)
      if (s.time >= fit_from && s.time <= end) points.emplace_back(s.time, s.length);
    const edmd::PowerLawFit fit = edmd::fit_power_law(points);
    run.exponent.push_back(fit.points >= 3 ? fit.exponent : core::kNaN);
  }
  return run;
}

SpreadOverSeeds spread_over_seeds(const std::vector<double>& values) {
  SpreadOverSeeds s;
  s.seeds = std::int64_t(values.size());
  if (values.empty()) return {core::kNaN, core::kNaN, 0};
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / double(values.size());
  if (values.size() < 2) {
    s.standard_error = core::kNaN;
    return s;
  }
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.standard_error = std::sqrt(squares / double(values.size() - 1) / double(values.size()));
  return s;
}

SectionSummary run_statistics(const AccuracyOptions& options, OutputBatch& batch) {
  const auto t0 = std::chrono::steady_clock::now();
  // The fig6 segregated scene's physics (data/scenes/fig6_segregated.toml): default at a
  // quarter of its area (784 beads, L = 30), --full at its size (3136 beads, L = 60).
  edmd::SystemParams base = edmd::paper_bilayer();
  std::int64_t beads = 3136, seeds = 8;
  std::vector<double> ends = {30.0, 60.0, 90.0};
  if (!options.full) beads = 784, base.box = 30.0, seeds = 6, ends = {5.0, 10.0, 20.0};
  base.counts = {beads / 2, beads - beads / 2};
  const double fit_from = 2.0;
  edmd::SegregationOptions seg;
  seg.tile = 3.0;
  seg.interval = 1.0;
  seg.relabellings = 199;
  seg.end = ends.back();
  seg.early_to = 10.0;
  seg.late_from = 20.0;

  std::vector<SeedRun> runs(static_cast<std::size_t>(seeds));
  Progress progress("report accuracy statistics", double(seeds), "seeds", ProgressOptions{.quiet = options.quiet});
  std::size_t done = 0;
  ThreadJobsOptions jobs_options;
  jobs_options.threads = options.jobs;
  ThreadJobs jobs(jobs_options);
  jobs.run(
      std::size_t(seeds),
      [&](std::size_t k, const JobContext& context) {
        if (context.stopping()) return false;
        edmd::SystemParams p = base;
        p.seed = 1 + k;  // as the scene's runs: run k uses seed 1 + k
        SeedRun r = run_seed(p, seg, ends, fit_from);
        const JobLock lock(context.shared);
        runs[k] = std::move(r);
        return true;
      },
      [&](std::size_t) { progress.update(double(++done)); });
  progress.finish();
  if (done != std::size_t(seeds)) throw RunError("the statistics section was interrupted");

  // Per t_end and number of seeds n (the first n seeds): mean ± standard error, against the
  // total run time of those seeds (wall seconds of one core each, summed).
  std::vector<WorkPrecisionRow> rows;
  const char* quantities[] = {"S/S_relabelled", "L(t) exponent"};
  std::vector<std::string> lines;
  for (int q = 0; q < 2; ++q)
    for (std::size_t e = 0; e < ends.size(); ++e)
      for (std::int64_t n = 2; n <= seeds; ++n) {
        std::vector<double> values;
        double seconds = 0.0;
        for (std::int64_t k = 0; k < n; ++k) {
          const SeedRun& r = runs[std::size_t(k)];
          values.push_back(q == 0 ? r.ratio[e] : r.exponent[e]);
          seconds += r.seconds[e];
        }
        const SpreadOverSeeds s = spread_over_seeds(values);
        WorkPrecisionRow row;
        row.method = fmt::format("{}, t_end={}", quantities[q], format_number(ends[e]));
        row.setting = fmt::format("n={}", n);
        row.repeats = n;
        row.seconds = seconds;
        row.error_median = s.standard_error;
        row.error_max = s.standard_error;
        row.reference = "standard error over seeds (sd/sqrt(n)), no reference";
        row.value = s.mean;
        row.events_per_second = core::kNaN;
        row.panel = quantities[q];
        rows.push_back(row);
        if (n == seeds)
          lines.push_back(fmt::format("{} at t_end = {} over {} seeds: {:.3g} +- {:.2g} (standard error; {} of runs)",
                                      quantities[q], format_number(ends[e]), n, s.mean, s.standard_error,
                                      format_duration(seconds)));
      }
  Metadata m = section_metadata(options, "statistics");
  m.push_back({"physics", fmt::format("fig6_segregated: Gamma = 0.1, f = 50, H = 0.5, eps A 0.5 B 0.8 AB 0.7, {} beads, "
                                      "L = {}", beads, format_number(base.box)), ""});
  m.push_back({"segregation", "tile 3, interval 1, 199 relabellings; L(t) fitted from t = 2 to t_end", ""});
  m.push_back({"seeds", fmt::format("1..{}; a row with n seeds uses seeds 1..n", seeds), ""});
  m.push_back({"seconds", "the total wall time of the n runs to t_end (one core each)", ""});
  m.push_back({"value", "the mean over the n seeds", ""});
  m.push_back({"error", "the standard error of the mean over the seeds, sd/sqrt(n) (error_median = error_max)", ""});
  m.push_back({"reference", "none: the spread of independent seeds", ""});
  write_work_precision(batch, options, "statistics", m, rows,
                       {"mean +- standard error over seeds", "total wall seconds of the n seeds' runs", true});

  SectionSummary summary;
  summary.section = "statistics";
  summary.lines = lines;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // --full: 4x the beads, 4.5x the simulated time, 8/6 the seeds.
  summary.full_seconds_estimate = options.full ? summary.seconds : summary.seconds * 4.0 * 4.5 * 8.0 / 6.0;
  return summary;
}

}  // namespace syncseg::tools
