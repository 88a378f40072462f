// `report accuracy`'s edmd sections: the energy balance of the elastic limit, and one bead
// against core's one-bead engine, each against run time over tc, with the bead count (energy)
// or the drive (one bead) as the diagram's lines and seeds as the repeats.
//
// SystemParams has one accuracy setting, tc: the plate-impact times come from core's
// ContactSolver at its default bracket (4e-16 T), which a SystemParams does not change.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_edmd.hpp"

namespace syncseg::tools {

edmd::SystemParams elastic_bilayer(std::int64_t beads, double box, double amplitude, double tc, std::uint64_t seed) {
  edmd::SystemParams p = edmd::paper_bilayer();
  p.drive.amplitude = amplitude;
  p.box = box;
  p.restitution.species = {"A"};
  p.restitution.plate = {1.0};
  p.restitution.pair = {{1.0}};
  p.counts = {beads};
  p.tc = tc;
  p.seed = seed;
  return p;
}

namespace {

// The plates' work: each impact changes only the vertical velocity (smooth plates).
struct PlateWork : edmd::Observer {
  bool wants_plates() const override { return true; }
  void on_plate(const edmd::PlateImpact& e) override {
    work += 0.5 * (e.v_after * e.v_after - e.v_before * e.v_before);
    ++impacts;
  }
  double work = 0.0;
  std::int64_t impacts = 0;
};

double total_energy(const edmd::Simulation& sim) {
  const double g = sim.params().gravity;
  double e = 0.0;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    e += 0.5 * (b.vx * b.vx + b.vy * b.vy + b.vz * b.vz) + g * b.z;
  }
  return e;
}

struct Impacts : edmd::Observer {
  bool wants_plates() const override { return true; }
  void on_plate(const edmd::PlateImpact& p) override { out.push_back(p); }
  std::vector<edmd::PlateImpact> out;
};

}  // namespace

EnergyBalance energy_balance(const edmd::SystemParams& params, double t_end) {
  edmd::Simulation sim(params);
  PlateWork work;
  sim.add_observer(&work);
  EnergyBalance b;
  b.initial = total_energy(sim);
  if (sim.run_until(t_end) != edmd::RunStatus::Completed)
    throw RunError(fmt::format("the elastic run failed: {}", sim.report()));
  b.final = total_energy(sim);
  b.plate_work = work.work;
  b.relative_error = std::abs(b.final - b.initial - b.plate_work) / std::max(b.initial, b.final);
  b.events = sim.counters().events();
  b.plate_impacts = work.impacts;
  b.ride_starts = sim.counters().ride_starts;
  return b;
}

edmd::SystemParams one_bead_params(double amplitude, double eps, double tc, std::uint64_t seed) {
  edmd::SystemParams p = edmd::paper_bilayer();
  p.drive.amplitude = amplitude;
  p.box = 10.0;
  p.restitution.species = {"A"};
  p.restitution.plate = {eps};
  p.restitution.pair = {{eps}};
  p.counts = {1};
  p.tc = tc;
  p.seed = seed;
  return p;
}

OneBeadComparison one_bead_phase_error(const edmd::SystemParams& params, double periods) {
  if (params.total() != 1) throw std::invalid_argument("one_bead_phase_error: one bead only");
  edmd::Simulation sim(params);
  const auto start = sim.bead(0);
  Impacts log;
  sim.add_observer(&log);
  if (sim.run_until(periods * params.period()) != edmd::RunStatus::Completed)
    throw RunError(fmt::format("the one-bead run failed: {}", sim.report()));

  const core::BounceEngine engine(edmd::bead_plate_params(params));
  core::BeadState state = engine.flying(start.z, start.vz, core::Instant{});
  core::RunSummary summary;
  const auto events = engine.events(state, periods, &summary);
  if (summary.status != core::RunStatus::Completed && summary.status != core::RunStatus::RidingForever)
    throw RunError("core's one-bead engine did not complete the reference run");
  // Core's impacts per plate, by time in periods (already in time order).
  std::vector<double> times[2], phases[2];
  OneBeadComparison c;
  for (const auto& e : events)
    if (e.kind == core::EventKind::Impact) {
      const int k = e.plate == core::Plate::Bottom ? 0 : 1;
      times[k].push_back(e.time.periods());
      phases[k].push_back(e.phase());
      ++c.reference_impacts;
    }
  std::vector<double> errors;
  for (const auto& e : log.out) {
    const int k = e.plate == core::Plate::Bottom ? 0 : 1;
    const double t = e.time / params.period();
    const auto& ts = times[k];
    double error = core::kPi;
    const auto it = std::lower_bound(ts.begin(), ts.end(), t);
    for (auto j : {it, it == ts.begin() ? ts.end() : std::prev(it)}) {
      if (j == ts.end()) continue;
      const double d = std::abs(std::remainder(e.phase - phases[k][std::size_t(j - ts.begin())], 2.0 * core::kPi));
      // The nearest in time decides; a neighbour further away only when nearer in phase
      // and within half a period (the same impact on either side of a rounding).
      if (std::abs(*j - t) < 0.5) error = std::min(error, d);
    }
    errors.push_back(error);
  }
  c.impacts = std::int64_t(log.out.size());
  c.events = sim.counters().events();
  c.max_phase_error = errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end());
  c.median_phase_error = errors.empty() ? 0.0 : median_of(errors);
  return c;
}

namespace {

constexpr std::uint64_t kSeeds = 3;  // the repeats of each point: medians over seeds 1..3

std::string tc_label(double tc) { return tc == 0.0 ? "tc=0" : fmt::format("tc={}", format_number(tc)); }

// A point from its seeds' runs: seconds and events/s as medians, the error as the median
// of `medians` and the largest of `maxima`.
WorkPrecisionRow seeds_row(std::string method, std::string setting, const std::vector<double>& seconds,
                           const std::vector<double>& medians, const std::vector<double>& maxima,
                           std::string reference, double value, const std::vector<double>& rates) {
  WorkPrecisionRow r;
  r.method = std::move(method);
  r.setting = std::move(setting);
  r.repeats = std::int64_t(seconds.size());
  r.seconds = median_of(seconds);
  r.error_median = median_of(medians);
  r.error_max = *std::max_element(maxima.begin(), maxima.end());
  r.reference = std::move(reference);
  r.value = value;
  r.events_per_second = median_of(rates);
  return r;
}

}  // namespace

SectionSummary run_edmd_energy(const AccuracyOptions& options, OutputBatch& batch) {
  const auto t0 = std::chrono::steady_clock::now();
  const double t_end = options.full ? 2.0 : 0.2;  // 10 or 100 periods
  const std::vector<double> tcs = {0.0, 1e-6, 1e-5, 1e-4, 1e-3};
  struct Case {
    std::int64_t beads;
    double box, amplitude;
  };
  // Small and large N at the paper's area density (3136 beads in 60²): 98 in 10.6², 784 in 30².
  std::vector<Case> cases = {{98, 60.0 * std::sqrt(98.0 / 3136.0), 0.0},
                             {98, 60.0 * std::sqrt(98.0 / 3136.0), 0.1},
                             {784, 30.0, 0.0},
                             {784, 30.0, 0.1}};
  if (options.full) {
    cases.push_back({3136, 60.0, 0.0});
    cases.push_back({3136, 60.0, 0.1});
  }
  Progress progress("report accuracy edmd_energy", double(cases.size() * tcs.size()), "points",
                    ProgressOptions{.quiet = options.quiet});
  std::vector<WorkPrecisionRow> rows;
  std::int64_t rides = 0;
  double worst = 0.0, worst_default_tc = 0.0;
  for (const Case& c : cases) {
    for (const double tc : tcs) {
      std::vector<double> seconds, errors, rates;
      std::int64_t point_rides = 0;
      for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        const edmd::SystemParams p = elastic_bilayer(c.beads, c.box, c.amplitude, tc, seed);
        EnergyBalance b;
        const double s = seconds_per_call([&] { b = energy_balance(p, t_end); });
        seconds.push_back(s);
        errors.push_back(b.relative_error);
        rates.push_back(double(b.events) / s);
        point_rides += b.ride_starts;
      }
      rides += point_rides;
      const WorkPrecisionRow r = seeds_row(
          fmt::format("N={} {}", c.beads, c.amplitude == 0.0 ? "plates standing" : "plates moving (G=0.1)"),
          tc_label(tc), seconds, errors, errors, "exact balance E(t)-E(0)=W (plates' work from the impacts)",
          double(point_rides), rates);
      worst = std::max(worst, r.error_max);
      if (tc == 1e-5) worst_default_tc = std::max(worst_default_tc, r.error_max);
      rows.push_back(r);
      progress.update(double(rows.size()));
    }
  }
  progress.finish();
  Metadata m = section_metadata(options, "edmd_energy");
  m.push_back({"physics", "elastic limit: one species, eps = 1 for plates and pairs, f = 50, H = 0.5, paper's area density", ""});
  m.push_back({"t_end", format_number(t_end), "time units"});
  m.push_back({"error", "|E(t_end) - E(0) - W| / max(E(0), E(t_end)), E = sum |v|^2/2 + g z, W = sum over plate impacts of (v_after^2 - v_before^2)/2", ""});
  m.push_back({"reference", "the exact balance (energy is conserved in flight and in elastic pair collisions)", ""});
  m.push_back({"repeats", "seeds 1..3: seconds, events_per_second median; error median and max", ""});
  m.push_back({"value", "ride starts over the 3 seeds: TC making an elastic bead ride (its plate's work while riding is not in W)", ""});
  m.push_back({"note", "SystemParams has no root tolerance: plate impacts use core's ContactSolver at its default bracket 4e-16 T; tc is the setting swept", ""});
  write_work_precision(batch, options, "edmd_energy", m, rows, {"relative energy-balance error"});

  SectionSummary s;
  s.section = "edmd_energy";
  s.lines.push_back(fmt::format("elastic limit, t_end = {}: worst relative energy-balance error {:.2g} over tc in "
                                "[0, 1e-3] ({:.2g} at the default tc = 1e-5); {} ride starts",
                                format_number(t_end), worst, worst_default_tc, rides));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // --full: 10x the simulated time, and the 3136-bead cases (4x the 784-bead ones, which
  // take ~80% of the default's time).
  s.full_seconds_estimate = options.full ? s.seconds : 10.0 * s.seconds * (1.0 + 4.0 * 0.8);
  return s;
}

SectionSummary run_edmd_one_bead(const AccuracyOptions& options, OutputBatch& batch) {
  const auto t0 = std::chrono::steady_clock::now();
  const double periods = options.full ? 5000.0 : 500.0;
  const std::vector<double> tcs = {0.0, 1e-6, 1e-5, 1e-4, 1e-3};
  struct Case {
    double amplitude, eps;
    const char* what;
  };
  // Γ = 0.1: the bead locks onto a period-1 orbit; Γ = 0.05, ε = 0.3: it chatters and rides
  // once per period, where tc decides when edmd stops the chattering sequence.
  const std::vector<Case> cases = {{0.1, 0.5, "G=0.1 eps=0.5 (period-1)"},
                                   {0.1, 0.8, "G=0.1 eps=0.8 (period-1)"},
                                   {0.05, 0.3, "G=0.05 eps=0.3 (chatters, rides)"}};
  Progress progress("report accuracy edmd_one_bead", double(cases.size() * tcs.size()), "points",
                    ProgressOptions{.quiet = options.quiet});
  std::vector<WorkPrecisionRow> rows;
  std::vector<std::string> impact_counts;  // per row: edmd's and core's impacts, summed over the seeds
  for (const Case& c : cases)
    for (const double tc : tcs) {
      std::vector<double> seconds, medians, maxima, rates;
      std::int64_t impacts = 0, reference_impacts = 0;
      for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        const edmd::SystemParams p = one_bead_params(c.amplitude, c.eps, tc, seed);
        // The timing is edmd's run alone; the comparison (with core's run) once.
        const double s = seconds_per_call([&] {
          edmd::Simulation sim(p);
          if (sim.run_until(periods * p.period()) != edmd::RunStatus::Completed) throw RunError(sim.report());
        });
        const OneBeadComparison cmp = one_bead_phase_error(p, periods);
        seconds.push_back(s);
        medians.push_back(cmp.median_phase_error);
        maxima.push_back(cmp.max_phase_error);
        rates.push_back(double(cmp.events) / s);
        impacts += cmp.impacts, reference_impacts += cmp.reference_impacts;
      }
      impact_counts.push_back(fmt::format("{}/{}", impacts, reference_impacts));
      rows.push_back(seeds_row(c.what, tc_label(tc), seconds, medians, maxima,
                               "core BounceEngine from the same initial state (nearest impact on the same plate)",
                               double(impacts) / double(reference_impacts), rates));
      progress.update(double(rows.size()));
    }
  progress.finish();
  Metadata m = section_metadata(options, "edmd_one_bead");
  m.push_back({"physics", "N = 1 in an L = 10 bilayer, f = 50, H = 0.5", ""});
  m.push_back({"periods", format_number(periods), "T"});
  m.push_back({"error", "|phase difference| (rad, wrapped) of each edmd plate impact to core's nearest impact on the "
                        "same plate; error_median: median over the seeds of the per-run median; error_max: the largest",
               ""});
  m.push_back({"reference", "core::BounceEngine (its own clock, chattering summed in closed form; shares the "
                            "ContactSolver, so contact-time bracketing is not independent)", ""});
  m.push_back({"repeats", "seeds 1..3 (initial states)", ""});
  m.push_back({"value", "edmd's impacts / core's over the 3 seeds (below 1: TC rides where core resolves the micro-bounces)", ""});
  write_work_precision(batch, options, "edmd_one_bead", m, rows, {"impact phase error (rad)"});

  SectionSummary s;
  s.section = "edmd_one_bead";
  for (const Case& c : cases) {
    std::string line = fmt::format("{}, {} periods: max phase error (impacts edmd/core)", c.what,
                                   format_number(periods));
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].method == c.what)
        line += fmt::format(" {} {:.2g} ({});", rows[k].setting, rows[k].error_max, impact_counts[k]);
    s.lines.push_back(line);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.full_seconds_estimate = options.full ? s.seconds : 10.0 * s.seconds;
  return s;
}

}  // namespace syncseg::tools
