// `syncseg bench ps`: what the exact window route costs and achieves, against brute force.
//  (a) one exact window (ps::find_windows: both ends root-found to ~1e-16) at the paper's
//      parameters for A (ε = 0.5) and B (ε = 0.8): median time of several repeats, and the
//      error it reports (WindowEnd::error);
//  (b) the Fig. 7 map (ps::window_map over N frequencies x 2 species): median time and the
//      largest boundary error;
//  (c) the brute-force route: Γ on a grid of spacing δ, several beads from spread-out
//      initial conditions each, run through core's engine (ps::phase_histogram); PS where
//      every recorded bottom phase lies within a tolerance and no bead rides. Its error is
//      the grid spacing; the measured difference from the exact ends is reported beside it,
//      for several δ (work-precision).
// Timings use std::chrono::steady_clock.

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
#include "syncseg/ps_analysis/phase_histogram.hpp"
#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/scene/output_location.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kNaN;

struct BenchPsFlags {
  bool quick = false, quiet = false;
  std::int64_t repeats = 5, map_points = 20, beads = 8, transient = 300, record = 20;
  std::vector<double> spacings = {1e-2, 3e-3, 1e-3};
  std::vector<double> scan = {0.02, 0.30};
  double tolerance = 1e-3;
  std::string csv;
  CLI::Option *repeats_opt{}, *map_points_opt{}, *spacings_opt{}, *beads_opt{}, *transient_opt{}, *record_opt{},
      *scan_opt{}, *tolerance_opt{};
};

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "-";
  if (s < 1e-3) return fmt::format("{:.3g} µs", s * 1e6);
  if (s < 1.0) return fmt::format("{:.3g} ms", s * 1e3);
  return fmt::format("{:.3g} s", s);
}

std::string sci(double x) { return std::isnan(x) ? "-" : fmt::format("{:+.2e}", x); }

struct ExactRow {
  std::string species;
  double restitution = 0.0;
  ps::WindowReport report;
  double seconds = 0.0;  // median
  double error = 0.0;    // largest WindowEnd::error at the reported ends
  std::optional<ps::AttractorWindow> attractor;  // the level-3 reference (not timed)
};

struct MapRow {
  std::size_t points = 0, species = 0;
  double seconds = 0.0, max_error = 0.0;
};

struct BruteRow {
  std::string species;
  double spacing = 0.0;
  std::size_t gammas = 0;
  double seconds = 0.0;
  std::optional<double> low, high;  // the first and last PS grid value
  double low_vs_unique = kNaN, low_vs_attractor = kNaN, high_vs_unique = kNaN;
};

double interval_error(const ps::WindowReport& r) {
  double e = 0.0;
  if (r.stable) e = std::max({e, r.stable->low.error, r.stable->high.error});
  for (const auto& u : r.unique) e = std::max({e, u.low.error, u.high.error});
  return e;
}

BruteRow brute_force(const ps::OrbitParams& params, const std::string& species, double spacing, const BenchPsFlags& f,
                     const ExactRow& exact) {
  BruteRow row;
  row.species = species;
  row.spacing = spacing;
  ps::PhaseHistogramOptions h;
  h.gamma_low = f.scan[0];
  h.gamma_high = f.scan[1];
  h.gamma_steps = int(std::llround((f.scan[1] - f.scan[0]) / spacing)) + 1;
  h.gamma_high = h.gamma_low + spacing * double(h.gamma_steps - 1);  // exactly this spacing
  h.beads = int(f.beads);
  h.transient_periods = int(f.transient);
  h.record_periods = int(f.record);
  h.phase_bins = 16;  // unused: PS is judged from the spread
  row.gammas = std::size_t(h.gamma_steps);
  const auto t0 = Clock::now();
  const ps::PhaseHistogram hist = ps::phase_histogram(params, h);
  row.seconds = seconds_since(t0);
  for (std::size_t k = 0; k < hist.gammas.size(); ++k) {
    const bool ps = std::isfinite(hist.bottom_spread[k]) && hist.bottom_spread[k] < f.tolerance && hist.riding_forever[k] == 0;
    if (!ps) continue;
    if (!row.low) row.low = hist.gammas[k];
    row.high = hist.gammas[k];
  }
  if (row.low && !exact.report.unique.empty()) {
    row.low_vs_unique = *row.low - exact.report.unique.front().low.gamma;
    row.high_vs_unique = *row.high - exact.report.unique.back().high.gamma;
  }
  if (row.low && exact.attractor && !exact.attractor->intervals.empty())
    row.low_vs_attractor = *row.low - exact.attractor->intervals.front().low;
  return row;
}

void check_flags(BenchPsFlags& f) {
  if (f.quick) {
    if (f.repeats_opt->count() == 0) f.repeats = 1;
    if (f.map_points_opt->count() == 0) f.map_points = 5;
    if (f.spacings_opt->count() == 0) f.spacings = {1e-2, 3e-3};
  }
  auto check = [](CLI::Option* opt, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi))
      throw InputError(fmt::format("--{}: {} is out of range: allowed [{}, {}]", opt->get_lnames().back(),
                                   format_number(value), format_number(lo), format_number(hi)));
  };
  check(f.repeats_opt, double(f.repeats), 1, 1000);
  check(f.map_points_opt, double(f.map_points), 1, 10000);
  check(f.beads_opt, double(f.beads), 1, 10000);
  check(f.transient_opt, double(f.transient), 0, 1e7);
  check(f.record_opt, double(f.record), 1, 1e6);
  check(f.tolerance_opt, f.tolerance, 1e-15, 1.0);
  if (f.spacings.empty()) throw InputError("--spacings: at least one grid spacing");
  for (const double s : f.spacings) check(f.spacings_opt, s, 1e-5, 0.1);
  if (f.scan.size() != 2) throw InputError(fmt::format("--scan: expected two numbers LOW,HIGH, got {}", f.scan.size()));
  check(f.scan_opt, f.scan[0], 1e-6, 10.0);
  check(f.scan_opt, f.scan[1], f.scan[0] + 1e-6, 10.0);
}

// (a) one exact window per species, the median of the repeats.
std::vector<ExactRow> measure_exact(const ps::OrbitParams& paper, const std::vector<ps::SpeciesSpec>& species,
                                    const BenchPsFlags& flags, Progress& progress, double& done) {
  std::vector<ExactRow> exact;
  for (const auto& s : species) {
    ExactRow row;
    row.species = s.name;
    row.restitution = s.restitution;
    const ps::OrbitParams p = with_restitution(paper, s.restitution);
    std::vector<double> times;
    for (std::int64_t r = 0; r < flags.repeats; ++r) {
      const auto t0 = Clock::now();
      row.report = ps::find_windows(p);
      times.push_back(seconds_since(t0));
    }
    row.seconds = median(times);
    row.error = interval_error(row.report);
    progress.update(++done);
    // The attractor level, once and untimed: the reference for the brute force's low end
    // (8 x 8 initial conditions per basin check, as in data/scenes/paper.toml; not in --quick).
    if (!flags.quick && !row.report.unique.empty()) {
      ps::BasinOptions basin;
      basin.velocity_samples = 8;
      basin.phase_samples = 8;
      row.attractor = ps::unique_attractor_window(p, row.report, basin);
    }
    progress.update(++done);
    exact.push_back(std::move(row));
  }
  return exact;
}

// (b) the Fig. 7 map, the median of the repeats.
MapRow measure_map(const ps::OrbitParams& paper, const std::vector<ps::SpeciesSpec>& species, const BenchPsFlags& flags,
                   Progress& progress, double& done) {
  MapRow map;
  map.points = std::size_t(flags.map_points);
  map.species = species.size();
  std::vector<double> f_values;
  for (std::int64_t i = 0; i < flags.map_points; ++i)
    f_values.push_back(flags.map_points == 1 ? 50.0
                                             : 20.0 * std::pow(50.0, double(i) / double(flags.map_points - 1)));
  {
    std::vector<double> times;
    for (std::int64_t r = 0; r < flags.repeats; ++r) {
      const auto t0 = Clock::now();
      const ps::WindowMap m = ps::window_map(paper, species, ps::MapAxis::Frequency, f_values);
      times.push_back(seconds_since(t0));
      map.max_error = m.max_error;
      progress.update(++done);
    }
    map.seconds = median(times);
  }
  return map;
}

void print_report(const BenchPsFlags& flags, const std::vector<ExactRow>& exact, const MapRow& map,
                  const std::vector<BruteRow>& brute) {
  fmt::print("exact windows (ps::find_windows, every end root-found on its boundary condition) at H = 0.5, f = 50, "
             "g = 980; median of {} repeat{}\n",
             flags.repeats, flags.repeats == 1 ? "" : "s");
  fmt::print("{:<14} {:<38} {:>10} {:>12} {:>10}\n", "species", "unique period-1 window", "time", "error", "orbit evals");
  for (const auto& r : exact) {
    std::string w = "none";
    if (!r.report.unique.empty())
      w = fmt::format("{:.12g} – {:.12g}", r.report.unique.front().low.gamma, r.report.unique.back().high.gamma);
    fmt::print("{:<14} {:<38} {:>10} {:>12.2e} {:>10}\n", fmt::format("{} (ε = {})", r.species, r.restitution), w,
               duration_text(r.seconds), r.error, r.report.orbit_evaluations);
  }
  fmt::print("(error: the largest WindowEnd::error at the stable and unique ends, a bound on |error| in Γ)\n\n");
  fmt::print("Fig. 7 map (ps::window_map): {} frequencies from 20 to 1000 (log) x {} species, median of {}: {} "
             "({} per window), largest boundary error {:.2e}\n\n",
             map.points, map.species, flags.repeats, duration_text(map.seconds),
             duration_text(map.seconds / double(map.points * map.species)), map.max_error);
  fmt::print("brute force (core's engine on a Γ grid over [{}, {}]: {} beads per Γ, {} + {} periods; PS where every "
             "recorded bottom phase lies within {} rad and no bead rides); one run each\n",
             format_number(flags.scan[0]), format_number(flags.scan[1]), flags.beads, flags.transient, flags.record,
             format_number(flags.tolerance));
  fmt::print("{:<8} {:>8} {:>6} {:>10} {:>11} {:>11}   {:>15} {:>15} {:>15}  {:>12}\n", "species", "spacing", "Γs", "time",
             "PS from", "to", "low - unique", "low - attractor", "high - unique", "map estimate");
  for (const auto& b : brute) {
    fmt::print("{:<8} {:>8.0e} {:>6} {:>10} {:>11} {:>11}   {:>15} {:>15} {:>15}  {:>12}\n", b.species, b.spacing,
               b.gammas, duration_text(b.seconds), b.low ? fmt::format("{:.6g}", *b.low) : "-",
               b.high ? fmt::format("{:.6g}", *b.high) : "-", sci(b.low_vs_unique), sci(b.low_vs_attractor),
               sci(b.high_vs_unique), duration_text(b.seconds * double(map.points * map.species)));
  }
  fmt::print("(error of the brute force: the grid spacing, and its transient; 'low - unique', 'high - unique': the "
             "found ends minus the exact unique period-1 ends; 'low - attractor': minus the unique-attractor low end "
             "(itself ± 1e-3), which is what a simulation sees below Γ ≈ 0.067 for A; map estimate: {} x the time of "
             "one brute-force window)\n",
             map.points * map.species);
  for (const auto& r : exact) {
    const BruteRow* finest = nullptr;
    for (const auto& b : brute)
      if (b.species == r.species && (!finest || b.spacing < finest->spacing)) finest = &b;
    if (finest)
      fmt::print("{}: exact {} for error {:.1e}; brute force at δ = {:.0e}: {} ({:.0f} x longer) for error >= {:.0e}\n",
                 r.species, duration_text(r.seconds), r.error, finest->spacing, duration_text(finest->seconds),
                 finest->seconds / r.seconds, finest->spacing);
  }

}

void write_csv(const BenchPsFlags& flags, const Invocation& invocation, const std::vector<ExactRow>& exact,
               const MapRow& map, const std::vector<BruteRow>& brute) {
  const std::filesystem::path path = flags.csv;
  const std::filesystem::path dir = path.parent_path();
  OutputBatch batch(dir.empty() ? std::filesystem::path(".") : dir);
  Metadata metadata = run_metadata(invocation, "");
  metadata.push_back({"bench.parameters", "H = 0.5, f = 50, g = 980; A eps = 0.5, B eps = 0.8", ""});
  metadata.push_back({"bench.repeats", std::to_string(flags.repeats), ""});
  metadata.push_back({"bench.map_points", std::to_string(flags.map_points), "frequencies, 20 to 1000 log"});
  metadata.push_back({"bench.brute.beads", std::to_string(flags.beads), "per Gamma"});
  metadata.push_back({"bench.brute.periods", fmt::format("{} + {}", flags.transient, flags.record), "periods"});
  metadata.push_back({"bench.brute.scan", fmt::format("{}, {}", format_number(flags.scan[0]), format_number(flags.scan[1])),
                      "bead diameters"});
  metadata.push_back({"bench.brute.tolerance", format_number(flags.tolerance), "rad"});
  metadata.push_back({"columns", "benchmark: exact | map | brute; species; spacing: the brute-force grid spacing; "
                                 "work: Gamma values (brute), windows (map), orbit evaluations (exact); seconds: median "
                                 "(exact, map) or one run (brute); low, high: the window found; error: the reported "
                                 "bound (exact, map) or the spacing (brute); low_minus_unique, high_minus_unique, "
                                 "low_minus_attractor: differences from the exact ends",
                      ""});
  {
    CsvWriter csv(batch.stage(path.filename().string()), metadata,
                  {"benchmark", "species", "spacing", "work", "seconds", "low", "high", "error", "low_minus_unique",
                   "high_minus_unique", "low_minus_attractor"});
    for (const auto& r : exact) {
      const bool u = !r.report.unique.empty();
      csv.row("exact", r.species, kNaN, r.report.orbit_evaluations, r.seconds,
              u ? r.report.unique.front().low.gamma : kNaN, u ? r.report.unique.back().high.gamma : kNaN, r.error,
              0.0, 0.0, kNaN);
    }
    csv.row("map", "A,B", kNaN, map.points * map.species, map.seconds, kNaN, kNaN, map.max_error, kNaN, kNaN, kNaN);
    for (const auto& b : brute)
      csv.row("brute", b.species, b.spacing, b.gammas, b.seconds, b.low.value_or(kNaN), b.high.value_or(kNaN),
              b.spacing, b.low_vs_unique, b.high_vs_unique, b.low_vs_attractor);
    csv.close();
  }
  for (const auto& p : batch.commit()) fmt::print("wrote {}\n", p.string());
}

void run_bench_ps(BenchPsFlags flags, const Invocation& invocation) {
  if (!flags.csv.empty()) check_output_file("--csv", flags.csv);  // before minutes of measuring
  check_flags(flags);
  const auto lock = lock_folder_of(flags.csv, "--csv");  // one run per folder, before any output
  const ps::OrbitParams paper;  // H = 0.5, f = 50, g = 980
  const std::vector<ps::SpeciesSpec> species = {{"A", 0.5}, {"B", 0.8}};

  const double steps = double(species.size()) * (2.0 + double(flags.spacings.size())) + double(flags.repeats);
  Progress progress("bench ps", steps, "measurements", ProgressOptions{.quiet = flags.quiet});
  double done = 0.0;
  const std::vector<ExactRow> exact = measure_exact(paper, species, flags, progress, done);
  const MapRow map = measure_map(paper, species, flags, progress, done);
  // (c) brute force at each spacing.
  std::vector<BruteRow> brute;
  for (std::size_t s = 0; s < species.size(); ++s)
    for (const double spacing : flags.spacings) {
      brute.push_back(brute_force(with_restitution(paper, species[s].restitution), species[s].name, spacing, flags, exact[s]));
      progress.update(++done);
    }
  progress.finish();
  print_report(flags, exact, map, brute);
  if (!flags.csv.empty()) write_csv(flags, invocation, exact, map, brute);
}

}  // namespace

void register_bench_ps(CLI::App& bench, const Invocation& invocation) {
  auto flags = std::make_shared<BenchPsFlags>();
  CLI::App* sub = bench.add_subcommand(
      "ps", "One exact PS window and the Fig. 7 map (time and reported error) against brute force: Gamma scanned "
            "with core's engine at several grid spacings (work-precision).");
  sub->add_flag("--quick", flags->quick,
                "a short run (1 repeat, 5 map frequencies, spacings 1e-2 and 3e-3, no attractor-level reference)");
  flags->repeats_opt = sub->add_option("--repeats", flags->repeats, "timed repeats of the exact route (median)")->capture_default_str();
  flags->map_points_opt = sub->add_option("--map-points", flags->map_points, "frequencies of the map (20 to 1000, log)")
                              ->capture_default_str();
  flags->spacings_opt = sub->add_option("--spacings", flags->spacings, "brute-force grid spacings in Gamma (comma-separated)")
                            ->delimiter(',')
                            ->capture_default_str();
  flags->scan_opt = sub->add_option("--scan", flags->scan, "brute-force Gamma range LOW,HIGH")->delimiter(',')->capture_default_str();
  flags->beads_opt = sub->add_option("--beads", flags->beads, "brute force: initial conditions per Gamma")->capture_default_str();
  flags->transient_opt = sub->add_option("--transient", flags->transient, "brute force: periods before recording")
                             ->capture_default_str();
  flags->record_opt = sub->add_option("--record", flags->record, "brute force: periods recorded")->capture_default_str();
  flags->tolerance_opt = sub->add_option("--tolerance", flags->tolerance, "brute force: PS when the bottom phases lie within this arc (rad)")
                             ->capture_default_str();
  sub->add_option("--csv", flags->csv, "also write the rows to this CSV file");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->callback([flags, &invocation] { run_bench_ps(*flags, invocation); });
}

}  // namespace syncseg::tools
