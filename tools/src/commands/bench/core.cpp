// `syncseg bench core`: how fast core is, and how accurate at that speed.
//  (a) first-contact solves per second on seeded random configurations (the paper's
//      parameters and a few extreme ones), as work-precision rows over
//      ContactOptions::time_tolerance, with the time error against a long-double
//      reference computed once before any timing;
//  (b) one-bead collisions per second from BounceEngine::run at the paper's parameters
//      (ε = 0.5 and 0.8) and in a chattering case, with the largest contact-time
//      bracket and the largest |gap| between flight and plate at the reported impacts.
// Timings use std::chrono::steady_clock; each figure is the median of several repeats.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/contact.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/bench/contact_reference.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/run/folder_lock.hpp"
#include "syncseg/tools/scene/output_location.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kNaN;

struct BenchFlags {
  bool quick = false, quiet = false;
  std::int64_t configurations = 1000;
  std::int64_t periods = 20000;
  std::int64_t repeats = 5;
  std::int64_t seed = 1;
  double min_seconds = 0.05;  // each timed repeat lasts at least this long
  std::string csv;
  CLI::Option *configurations_opt{}, *periods_opt{}, *repeats_opt{}, *min_seconds_opt{};
};

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

core::BeadPlateParams params_of(double amplitude, double frequency, double room, double gravity, double eps = 0.5) {
  core::BeadPlateParams p;
  p.drive.amplitude = amplitude;
  p.drive.frequency = frequency;
  p.room = room;
  p.gravity = gravity;
  p.restitution = eps;
  return p;
}

std::string describe(const core::BeadPlateParams& p) {
  return fmt::format("Gamma={} f={} H={} g={}", format_number(p.drive.amplitude), format_number(p.drive.frequency),
                     format_number(p.room), format_number(p.gravity));
}

// One row of the output table and CSV (NaN where a column does not apply).
struct BenchRow {
  std::string benchmark, name, parameters;
  double time_tolerance = kNaN;
  std::int64_t work = 0;  // configurations or periods
  std::int64_t repeats = 0;
  double rate = kNaN;  // solves/s or impacts/s
  double max_error = kNaN, median_error = kNaN;  // periods
  double within_bound = kNaN;  // fraction of solves whose error is within the reported bracket
  std::int64_t misses = 0;     // solves that found no contact or the wrong plate
  double max_bracket = kNaN;   // periods
  double max_gap = kNaN;       // bead diameters
  std::int64_t impacts = 0, accumulations = 0;
  double events_rate = kNaN;
  std::string status;
};

// ---- (a) the first-contact solver ----------------------------------------------------

struct ContactCase {
  std::string name;
  core::BeadPlateParams params;
  double speed;  // initial v uniform in [-speed, speed]
};

std::vector<ContactCase> contact_cases() {
  return {
      {"paper", params_of(0.1, 50, 0.5, 980), 40},
      {"weak drive (Gw^2 = 0.1 g)", params_of(0.01, 50, 0.5, 980), 20},
      {"strong drive, no free band", params_of(0.4, 60, 0.5, 980), 150},
      {"fast drive (f = 1000)", params_of(0.01, 1000, 0.5, 980), 40},
      {"tall gap (H = 10)", params_of(0.1, 50, 10, 980), 40},
  };
}

struct Configuration {
  core::FlightStart start;
  ReferenceContact reference;
};

std::vector<Configuration> make_configurations(const ContactCase& c, std::int64_t count, std::mt19937_64& rng) {
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  const core::PlateMotion plates = core::PlateMotion::of(c.params);
  std::vector<Configuration> out;
  while (std::int64_t(out.size()) < count) {
    Configuration cfg;
    cfg.start.phase = 2.0 * std::numbers::pi * uniform();
    const double lo = plates.contact_height(core::Plate::Bottom, cfg.start.phase);
    const double hi = plates.contact_height(core::Plate::Top, cfg.start.phase);
    cfg.start.z = lo + (hi - lo) * (uniform() + 0x1.0p-54);
    cfg.start.v = c.speed * (2.0 * uniform() - 1.0);
    cfg.reference = reference_first_contact(c.params, cfg.start);
    if (cfg.reference.found) out.push_back(cfg);  // (never expected otherwise: a bead always lands)
  }
  return out;
}

std::vector<BenchRow> bench_contact(const BenchFlags& flags, Progress& progress, double& progress_done) {
  const std::vector<double> tolerances = {1e-6, 1e-9, 1e-12, 4e-16};
  std::mt19937_64 rng(std::uint64_t(flags.seed));
  std::vector<BenchRow> rows;
  for (const ContactCase& c : contact_cases()) {
    // The reference comes first and is never timed.
    const auto configs = make_configurations(c, flags.configurations, rng);
    const double period = c.params.drive.period();
    for (const double tol : tolerances) {
      core::ContactOptions options;
      options.time_tolerance = tol;
      const core::ContactSolver solver(c.params, options);

      BenchRow row;
      row.benchmark = "contact";
      row.name = c.name;
      row.parameters = describe(c.params);
      row.time_tolerance = tol;
      row.work = std::int64_t(configs.size());
      row.repeats = flags.repeats;
      std::vector<double> errors;
      std::int64_t within = 0;
      for (const auto& cfg : configs) {
        const core::Contact got = solver.first_contact(cfg.start);
        if (!got.found() || got.plate != cfg.reference.plate) {
          ++row.misses;
          continue;
        }
        const double error = double(std::abs(static_cast<long double>(got.time) - cfg.reference.time)) / period;
        errors.push_back(error);
        // The bracket bounds the error on the gap as evaluated in double; beyond it lie the
        // rounding of the time itself and that of the gap divided by the approach speed
        // (a slow, near-grazing contact is ill-conditioned in any double arithmetic).
        const double eps = std::numeric_limits<double>::epsilon();
        const double t = got.time;
        const double magnitude = c.params.room + c.params.drive.amplitude + std::abs(cfg.start.z) +
                                 std::abs(cfg.start.v) * t + 0.5 * c.params.gravity * t * t;
        const double floor = 8.0 * eps * (std::max(t, period) + magnitude / std::max(got.approach_speed, 1e-300));
        if (error <= (got.time_error + floor) / period) ++within;
      }
      row.max_error = errors.empty() ? kNaN : *std::max_element(errors.begin(), errors.end());
      row.median_error = median(errors);
      row.within_bound = configs.empty() ? kNaN : double(within) / double(configs.size());

      // Timing: enough passes over the set that one repeat lasts min_seconds.
      double sink = 0.0;
      auto pass = [&] {
        for (const auto& cfg : configs) sink += solver.first_contact(cfg.start).time;
      };
      const auto t0 = Clock::now();
      pass();
      const double one_pass = std::max(seconds(Clock::now() - t0), 1e-9);
      const auto passes = std::max<std::int64_t>(1, std::int64_t(std::ceil(flags.min_seconds / one_pass)));
      std::vector<double> rates;
      for (std::int64_t r = 0; r < flags.repeats; ++r) {
        const auto start = Clock::now();
        for (std::int64_t p = 0; p < passes; ++p) pass();
        rates.push_back(double(passes) * double(configs.size()) / seconds(Clock::now() - start));
      }
      if (sink == 42.0) std::cerr << "";  // keeps the solves from being optimized away
      row.rate = median(rates);
      rows.push_back(row);
      progress.update(++progress_done);
    }
  }
  return rows;
}

// ---- (b) the one-bead engine ---------------------------------------------------------

struct EngineCase {
  std::string name;
  core::BeadPlateParams params;
};

std::vector<EngineCase> engine_cases() {
  return {
      {"paper A (eps = 0.5)", params_of(0.1, 50, 0.5, 980, 0.5)},
      {"paper B (eps = 0.8)", params_of(0.1, 50, 0.5, 980, 0.8)},
      {"chattering (Gamma = 0.05, eps = 0.3)", params_of(0.05, 50, 0.5, 980, 0.3)},
  };
}

// The gap between the incoming flight and the plate at each reported impact, in long
// double: how far from the plate the engine puts a collision.
class GapAtImpacts : public core::BounceObserver {
 public:
  explicit GapAtImpacts(const core::BeadPlateParams& p) : params_(p), plates_(core::PlateMotion::of(p)) {}
  void on_segment(const core::BeadState& from, const core::Instant&) override { from_ = from; }
  void on_event(const core::BounceEvent& e) override {
    if (e.kind != core::EventKind::Impact || from_.motion != core::Motion::Flying) return;
    const long double dt = static_cast<long double>(core::periods_between(from_.time, e.time)) * params_.drive.period();
    const long double z = from_.z + from_.v * dt - 0.5L * params_.gravity * dt * dt;
    const long double plate = (e.plate == core::Plate::Top ? static_cast<long double>(plates_.room) : 0.0L) +
                              plates_.amplitude * std::sin(static_cast<long double>(e.phase()));
    max_gap_ = std::max(max_gap_, double(std::abs(z - plate)));
  }
  double max_gap() const noexcept { return max_gap_; }

 private:
  core::BeadPlateParams params_;
  core::PlateMotion plates_;
  core::BeadState from_;
  double max_gap_ = 0.0;
};

std::vector<BenchRow> bench_engine(const BenchFlags& flags, Progress& progress, double& progress_done) {
  std::vector<BenchRow> rows;
  for (const EngineCase& c : engine_cases()) {
    const core::BounceEngine engine(c.params);
    const core::BeadState start = engine.flying(0.25, 0.0);
    const double periods = double(flags.periods);

    BenchRow row;
    row.benchmark = "engine";
    row.name = c.name;
    row.parameters = describe(c.params) + " eps=" + format_number(c.params.restitution);
    row.work = flags.periods;
    row.repeats = flags.repeats;
    {
      core::BeadState state = start;
      GapAtImpacts gaps(c.params);
      const core::RunSummary s = engine.run(state, periods, &gaps);
      row.max_gap = gaps.max_gap();
      row.max_bracket = s.max_time_error;
      row.impacts = s.impacts;
      row.accumulations = s.accumulations;
      row.status = core::to_string(s.status);
    }
    std::vector<double> rates, event_rates;
    for (std::int64_t r = 0; r < flags.repeats; ++r) {
      core::BeadState state = start;
      const auto t0 = Clock::now();
      const core::RunSummary s = engine.run(state, periods);
      const double elapsed = seconds(Clock::now() - t0);
      rates.push_back(double(s.impacts) / elapsed);
      event_rates.push_back(double(s.impacts + s.accumulations + s.liftoffs) / elapsed);
    }
    row.rate = median(rates);
    row.events_rate = median(event_rates);
    rows.push_back(row);
    progress.update(++progress_done);
  }
  return rows;
}

// ---- output --------------------------------------------------------------------------

std::string sci(double x) { return std::isnan(x) ? "-" : fmt::format("{:.2e}", x); }

void print_tables(const BenchFlags& flags, const std::vector<BenchRow>& contact, const std::vector<BenchRow>& engine) {
  fmt::print("first-contact solver: {} seeded configurations per case, median of {} repeats; error = |t - t_ref| "
             "against a long-double scan+bisection reference, in periods\n",
             flags.configurations, flags.repeats);
  fmt::print("{:<28} {:>9} {:>12} {:>11} {:>11} {:>8} {:>6}\n", "case", "tolerance", "solves/s", "max error",
             "median err", "in bound", "misses");
  for (const auto& r : contact)
    fmt::print("{:<28} {:>9.0e} {:>12.3e} {:>11} {:>11} {:>7.1f}% {:>6}\n", r.name, r.time_tolerance, r.rate,
               sci(r.max_error), sci(r.median_error), 100.0 * r.within_bound, r.misses);
  fmt::print("(in bound: error <= reported bracket + rounding floor 8 eps (t + |gap terms| / approach speed); "
             "misses: no contact or the wrong plate)\n");
  fmt::print("\none-bead engine (BounceEngine::run, default options): {} periods from z = 0.25, v = 0, median of {} "
             "repeats\n",
             flags.periods, flags.repeats);
  fmt::print("{:<37} {:>12} {:>12} {:>9} {:>9} {:>11} {:>11}  {}\n", "case", "impacts/s", "events/s", "impacts",
             "accums", "max bracket", "max |gap|", "status");
  for (const auto& r : engine)
    fmt::print("{:<37} {:>12.3e} {:>12.3e} {:>9} {:>9} {:>11} {:>11}  {}\n", r.name, r.rate, r.events_rate, r.impacts,
               r.accumulations, sci(r.max_bracket), sci(r.max_gap), r.status);
  fmt::print("(max bracket: largest contact-time error bound of the run (Contact::time_error), periods; max |gap|: largest distance between the "
             "incoming flight and the plate at a reported impact, bead diameters)\n");
}

void write_csv(const std::filesystem::path& path, const BenchFlags& flags, const Invocation& invocation,
               const std::vector<BenchRow>& rows) {
  std::filesystem::path dir = path.parent_path();
  OutputBatch batch(dir.empty() ? std::filesystem::path(".") : dir);
  Metadata metadata = run_metadata(invocation, "");
  metadata.push_back({"bench.configurations", std::to_string(flags.configurations), "per contact case"});
  metadata.push_back({"bench.periods", std::to_string(flags.periods), "periods per engine run"});
  metadata.push_back({"bench.repeats", std::to_string(flags.repeats), ""});
  metadata.push_back({"bench.seed", std::to_string(flags.seed), ""});
  metadata.push_back({"bench.min_seconds", format_number(flags.min_seconds), "s per timed repeat"});
  metadata.push_back({"columns", "rate: solves/s (contact) or impacts/s (engine), median over repeats; errors and "
                                 "brackets in periods; max_gap in bead diameters; within_bound: fraction of solves "
                                 "whose error is within the reported bracket", ""});
  {
    CsvWriter csv(batch.stage(path.filename().string()), metadata,
                  {"benchmark", "case", "parameters", "time_tolerance", "work", "repeats", "rate", "events_rate",
                   "max_error", "median_error", "within_bound", "misses", "max_bracket", "max_gap", "impacts",
                   "accumulations", "status"});
    for (const auto& r : rows)
      csv.row(r.benchmark, r.name, r.parameters, r.time_tolerance, r.work, r.repeats, r.rate, r.events_rate,
              r.max_error, r.median_error, r.within_bound, r.misses, r.max_bracket, r.max_gap, r.impacts,
              r.accumulations, r.status);
    csv.close();
  }
  for (const auto& p : batch.commit()) fmt::print("wrote {}\n", p.string());
}

void run_bench_core(BenchFlags flags, const Invocation& invocation) {
  if (!flags.csv.empty()) check_output_file("--csv", flags.csv);  // before minutes of measuring
  if (flags.quick) {
    // Short defaults; explicit flags still win.
    if (flags.configurations_opt->count() == 0) flags.configurations = 100;
    if (flags.periods_opt->count() == 0) flags.periods = 2000;
    if (flags.repeats_opt->count() == 0) flags.repeats = 3;
    if (flags.min_seconds_opt->count() == 0) flags.min_seconds = 0.01;
  }
  auto check = [](CLI::Option* opt, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi))
      throw InputError(fmt::format("--{}: {} is out of range: allowed [{}, {}]", opt->get_lnames().back(),
                                   format_number(value), format_number(lo), format_number(hi)));
  };
  check(flags.configurations_opt, double(flags.configurations), 1, 1e7);
  check(flags.periods_opt, double(flags.periods), 1, 1e9);
  check(flags.repeats_opt, double(flags.repeats), 1, 1000);
  check(flags.min_seconds_opt, flags.min_seconds, 0, 100);
  const auto lock = lock_folder_of(flags.csv, "--csv");  // one run per folder, before any output

  const double steps = double(contact_cases().size() * 4 + engine_cases().size());
  Progress progress("bench core", steps, "measurements", ProgressOptions{.quiet = flags.quiet});
  double done = 0.0;
  const auto contact = bench_contact(flags, progress, done);
  const auto engine = bench_engine(flags, progress, done);
  progress.finish();

  print_tables(flags, contact, engine);
  if (!flags.csv.empty()) {
    std::vector<BenchRow> all = contact;
    all.insert(all.end(), engine.begin(), engine.end());
    write_csv(flags.csv, flags, invocation, all);
  }
}

}  // namespace

void register_bench_core(CLI::App& bench, const Invocation& invocation) {
  auto flags = std::make_shared<BenchFlags>();
  CLI::App* sub = bench.add_subcommand(
      "core", "First-contact solves/s (work-precision over time_tolerance, errors against a long-double "
              "reference) and one-bead collisions/s with the error achieved.");
  sub->add_flag("--quick", flags->quick, "a short run (100 configurations, 2000 periods, 3 repeats)");
  flags->configurations_opt =
      sub->add_option("--configurations", flags->configurations, "random configurations per contact case")
          ->capture_default_str();
  flags->periods_opt = sub->add_option("--periods", flags->periods, "periods per engine run")->capture_default_str();
  flags->repeats_opt = sub->add_option("--repeats", flags->repeats, "timed repeats (the median is reported)")
                           ->capture_default_str();
  flags->min_seconds_opt = sub->add_option("--min-seconds", flags->min_seconds,
                                           "shortest timed repeat of the contact benchmark, s")
                               ->capture_default_str();
  sub->add_option("--seed", flags->seed, "seed of the random configurations")->capture_default_str();
  sub->add_option("--csv", flags->csv, "also write the rows to this CSV file");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->callback([flags, &invocation] { run_bench_core(*flags, invocation); });
}

}  // namespace syncseg::tools
