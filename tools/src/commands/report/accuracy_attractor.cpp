// report accuracy, section attractor: the unique-attractor level (ps::unique_attractor_window)
// against a census of initial conditions from two distributions, on a fine Γ grid across
// species A's first holes at f = 50; and the census at Γ = 0.064 and 0.065 (issue 17's case).

#include <chrono>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_attractor.hpp"
#include "syncseg/tools/io/csv.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

ps::OrbitParams species_a() {
  ps::OrbitParams p;  // ε = 0.5, H = 0.5, f = 50, g = 980
  p.restitution = 0.5;
  return p;
}

// `syncseg bounce`'s initial speeds: uniform in [-30, 30] (its default initial.speed).
constexpr double kGapSpeed = 30.0;
// The fragility test: a start off the primary is run on from three other stopping points
// (a stop mid-flight re-rounds the state, a change of ~1e-16 of the lengths), each nudged by
// this much in height, then classified again after kNudgedPeriods.
constexpr double kNudge = 1e-12;
constexpr int kNudges = 3;
constexpr int kNudgedPeriods = 1000;

}  // namespace

const char* to_string(StartDistribution d) noexcept {
  return d == StartDistribution::Impacts ? "impacts in (V, phi)" : "heights and speeds in the gap";
}

CensusPoint census_point(double gamma, StartDistribution distribution, int count, std::uint64_t seed,
                         bool test_fragility) {
  const ps::OrbitParams params = species_a();
  CensusPoint out;
  out.gamma = gamma;
  out.distribution = distribution;
  const ps::OrbitSet set = ps::all_orbits(params, gamma);
  const ps::OrbitInfo* primary = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable()) primary = &o;
  out.unique_period_one = primary && set.stable_count() == 1;
  if (!primary) return out;
  const core::BounceEngine engine(params.at(gamma));
  const auto& plates = engine.plates();
  const ps::BasinOptions basin;  // ps's classification: match tolerance, transient bounds
  const int transient = ps::basin_transient_periods(primary->multipliers.max_modulus, basin);
  const double v_scale = std::max(gamma * params.omega(), std::sqrt(params.gravity * params.room));
  std::mt19937_64 rng(seed);
  for (int k = 0; k < count; ++k) {
    core::BeadState state;
    if (distribution == StartDistribution::Impacts) {
      const core::Instant t = core::Instant::from_phase(core::kTwoPi * core::uniform01(rng));
      const double u = plates.velocity(t.phase());
      const double incoming = u - std::max(2.0 * v_scale * core::uniform01(rng), 1e-9 * v_scale);
      const double leaving = (1.0 + params.restitution) * u - params.restitution * incoming;
      state = engine.flying(plates.contact_height(core::Plate::Bottom, t.phase()), leaving, t);
    } else {
      const double z = params.room * (core::uniform01(rng) + 0x1.0p-54);  // strictly inside (0, H)
      const double v = kGapSpeed * (2.0 * core::uniform01(rng) - 1.0);
      state = engine.flying(z, v);
    }
    ++out.starts;
    const ps::Attractor verdict = ps::classify_motion(engine, state, primary->orbit, transient, basin);
    if (verdict == ps::Attractor::Primary) continue;
    ++out.off_primary;
    if (!test_fragility) continue;
    for (int n = 0; n < kNudges; ++n) {
      core::BeadState nudged = state;
      engine.run(nudged, 0.1 + 0.29 * n);  // stop at another phase: re-rounds a flight
      if (nudged.motion == core::Motion::Flying) nudged.z += kNudge * (n + 1) * (nudged.z > 0.5 * params.room ? -1 : 1);
      if (ps::classify_motion(engine, nudged, primary->orbit, kNudgedPeriods, basin) == ps::Attractor::Primary) {
        ++out.fragile;
        break;
      }
    }
  }
  return out;
}

SectionSummary run_attractor(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "attractor";
  const ps::OrbitParams params = species_a();
  // The census grid: A's first holes (default) or its whole unique period-1 window (--full).
  const ps::WindowReport windows = ps::find_windows(params);
  const double window_low = windows.unique.front().low.gamma, window_high = windows.unique.front().high.gamma;
  const double lo = options.full ? window_low : 0.0620, hi = options.full ? window_high : 0.0700;
  const double step = options.full ? 1e-4 : 5e-4;
  const int starts = options.full ? 1000 : 100;

  Metadata metadata = section_metadata(options, summary.section);
  metadata.push_back({"census", "species A (eps = 0.5), H = 0.5, f = 50, g = 980", ""});
  metadata.push_back({"census.starts", std::to_string(starts), "per distribution and Gamma"});
  metadata.push_back({"census.classification", "ps::classify_motion after ps's transient, one uninterrupted run", ""});
  metadata.push_back({"census.fragile", fmt::format("off the primary, but on it after one of {} nudges (stop at another "
                                                    "phase, height +-{} x k, {} periods)",
                                                    kNudges, format_number(kNudge), kNudgedPeriods),
                      ""});
  CsvWriter csv(batch.stage("attractor_census.csv"), metadata,
                {"gamma", "distribution", "starts", "off_primary", "fragile", "unique_period_one"});

  const auto t_census = Clock::now();
  std::vector<double> grid;
  std::vector<bool> census_hole;  // a start of either distribution ends off the primary
  for (int k = 0;; ++k) {
    const double gamma = lo + step * k;
    if (gamma > hi + 0.5 * step) break;
    if (gamma <= window_low || gamma >= window_high) continue;
    bool hole = false;
    for (const auto d : {StartDistribution::Impacts, StartDistribution::Gap}) {
      const CensusPoint p = census_point(gamma, d, starts, options.seed + std::uint64_t(k), false);
      csv.row(gamma, to_string(d), p.starts, p.off_primary, "", p.unique_period_one ? 1 : 0);
      hole = hole || p.off_primary > 0 || !p.unique_period_one;
    }
    grid.push_back(gamma);
    census_hole.push_back(hole);
  }
  const double census_seconds = seconds_since(t_census);

  // Issue 17's case: 1000 starts of each distribution at 0.064 and 0.065, with the fragility test.
  for (const double gamma : {0.064, 0.065, 0.066}) {
    std::string line = fmt::format("Gamma = {}:", gamma);
    for (const auto d : {StartDistribution::Impacts, StartDistribution::Gap}) {
      const CensusPoint p = census_point(gamma, d, 1000, options.seed, true);
      csv.row(gamma, to_string(d), p.starts, p.off_primary, p.fragile, p.unique_period_one ? 1 : 0);
      line += fmt::format(" {}: {}/{} off the primary ({} of them fragile);", to_string(d), p.off_primary, p.starts,
                          p.fragile);
    }
    summary.lines.push_back(line);
  }
  csv.close();

  // The window's level 3 restricted to the census range, over its probe step.
  ps::WindowReport clipped = windows;
  clipped.unique.resize(1);
  clipped.unique[0].low.gamma = std::max(lo, window_low);
  clipped.unique[0].high.gamma = std::min(hi, window_high);
  ps::BasinOptions basin;  // the paper scene's 8 x 8
  basin.velocity_samples = 8;
  basin.phase_samples = 8;
  std::vector<WorkPrecisionRow> rows;
  std::vector<double> probe_steps = {2.5e-3, 1e-3, 5e-4, 2.5e-4};
  for (const double probe : probe_steps) {
    const auto t0 = Clock::now();
    const ps::AttractorWindow w = ps::unique_attractor_window(params, clipped, basin, probe, probe / 5.0);
    const double seconds = seconds_since(t0);
    int found = 0, missed = 0, invented = 0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      bool unique = false;
      for (const auto& iv : w.intervals) unique = unique || (grid[k] > iv.low && grid[k] < iv.high);
      if (census_hole[k] && !unique) ++found;
      if (census_hole[k] && unique) ++missed;
      if (!census_hole[k] && !unique) ++invented;
    }
    const double wrong = double(missed + invented) / double(std::max<std::size_t>(1, grid.size()));
    rows.push_back(error_row("unique_attractor_window (8 x 8 basin), misclassified fraction of the census grid", probe,
                             1, seconds, wrong, wrong,
                             fmt::format("census: {} starts x 2 distributions every {} in Gamma", starts, step)));
    summary.lines.push_back(fmt::format("probe step {:.1e} (resolution {:.1e}): {:.2f} s; of {} census points: holes "
                                        "found {}, missed {}, invented {}",
                                        probe, probe / 5.0, seconds, grid.size(), found, missed, invented));
  }
  summary.lines.push_back(fmt::format("census over [{:.4f}, {:.4f}] every {} ({} starts x 2 distributions): {:.1f} s",
                                      lo, hi, step, starts, census_seconds));
  const std::string error_label = "fraction of census points misclassified";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per unique_attractor_window call (one run)");
  // --full: the whole window (~0.18 wide) every 1e-4 with 10x the starts, against 0.008 every
  // 5e-4; the census is nearly all of the work, so the ratio applies to its share of the time.
  const double census_ratio = (0.18 / 1e-4) / (0.008 / 5e-4) * 10.0;
  finish_summary(summary, options, section_start,
                 census_ratio * census_seconds / std::max(1e-9, seconds_since(section_start)));
  return summary;
}

}  // namespace syncseg::tools
