// `syncseg bench edmd`: how fast the event-driven simulator is, against N.
//  For N from 10^3 to 10^6 (log steps; --quick stops at 10^5), two states:
//   - the paper's bilayer (3136 beads in L = 60) scaled at the paper's area density,
//     L = 60 sqrt(N / 3136);
//   - plain elastic hard spheres in a periodic cube at packing fraction 0.2618
//     (edmd::elastic_cube), the reference state of the published EDMD benchmarks;
//  each with the observers off, then with all of them on (snapshots, collision angles,
//  plate phases, segregation). Per case: a warm-up of a fixed simulated time, a
//  calibration of events per simulated time, then `repeats` timed segments of about a
//  fixed number of events each; events/s (by type) and collisions/s (pair + plate:
//  Counters::collisions(), cell crossings not counted) are medians over the segments.
//  Memory: Simulation::bytes() per bead. `--fig5` also times the whole Fig. 5 run.
//  The machine's yardstick for the drop with N: the cost of an independent random 64-byte
//  read in a buffer the size of the cube's state at N = 10^4 and at the largest N.
// Timings use std::chrono::steady_clock.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/scene/output_location.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kNaN;
constexpr double kPackingFraction = 0.2618;

struct BenchEdmdFlags {
  bool quick = false, quiet = false, fig5 = false;
  std::vector<double> sizes;
  std::vector<std::string> geometries = {"bilayer", "cube"};
  std::int64_t repeats = 3;
  double events = 0;  // per timed segment; 0: clamp(20 N, 2e5, 4e6)
  double warmup_bilayer = 0.1, warmup_cube = 2.0;
  std::string csv;
  CLI::Option *sizes_opt{}, *repeats_opt{}, *events_opt{}, *warmup_bilayer_opt{}, *warmup_cube_opt{}, *geometry_opt{};
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

edmd::SystemParams bilayer_of(std::int64_t n) {
  edmd::SystemParams p = edmd::paper_bilayer();
  p.counts = {n / 2, n - n / 2};
  p.box = 60.0 * std::sqrt(double(n) / 3136.0);
  return p;
}

struct BenchRow {
  std::string geometry;
  std::int64_t beads = 0;
  double box = 0.0;
  bool observers = false;
  std::int64_t repeats = 0;
  double events_per_segment = 0.0;  // mean events actually timed per segment
  double simulated_per_segment = 0.0;
  double events_rate = kNaN, collisions_rate = kNaN;  // medians
  double pair_rate = kNaN, plate_rate = kNaN, cell_rate = kNaN, other_rate = kNaN;  // over all segments
  double bytes_per_bead = kNaN;
  double construct_seconds = kNaN, warmup_time = kNaN, warmup_seconds = kNaN;
};

// Every observer, set to sample from `now` on, as a scene asking for all of them would.
struct AllObservers {
  std::unique_ptr<edmd::SnapshotObserver> snapshots;
  std::unique_ptr<edmd::CollisionAngleObserver> angles;
  std::unique_ptr<edmd::PlatePhaseObserver> phases;
  std::unique_ptr<edmd::SegregationObserver> segregation;

  AllObservers(const edmd::SystemParams& p, double now) {
    snapshots = std::make_unique<edmd::SnapshotObserver>(std::vector<double>{now + 1e6});
    angles = std::make_unique<edmd::CollisionAngleObserver>(p.restitution.size(), edmd::CollisionAngleOptions{});
    phases = std::make_unique<edmd::PlatePhaseObserver>(p.restitution.size(), 90, 0.0);
    edmd::SegregationOptions seg;
    seg.start = std::ceil(now);
    seg.tile = std::min(seg.tile, 0.5 * p.box);
    segregation = std::make_unique<edmd::SegregationObserver>(p, seg);
  }
  void attach(edmd::Simulation& sim) {
    sim.add_observer(snapshots.get());
    sim.add_observer(angles.get());
    sim.add_observer(phases.get());
    sim.add_observer(segregation.get());
  }
};

struct Segment {
  double seconds = 0.0, simulated = 0.0;
  edmd::Counters delta;
};

Segment run_segment(edmd::Simulation& sim, double simulated) {
  const edmd::Counters c0 = sim.counters();
  const double t0 = sim.time();
  const auto w0 = Clock::now();
  if (sim.run_until(t0 + simulated) != edmd::RunStatus::Completed)
    throw RunError(fmt::format("the simulation failed: {}", sim.report()));
  Segment s;
  s.seconds = std::max(seconds_since(w0), 1e-9);
  s.simulated = sim.time() - t0;
  const edmd::Counters& c = sim.counters();
  s.delta.pair = c.pair - c0.pair, s.delta.bottom = c.bottom - c0.bottom, s.delta.top = c.top - c0.top;
  s.delta.cell = c.cell - c0.cell, s.delta.liftoff = c.liftoff - c0.liftoff, s.delta.recheck = c.recheck - c0.recheck;
  s.delta.stale = c.stale - c0.stale;
  return s;
}

// Time `repeats` segments of about `events` events; `rate` (events per simulated time)
// is calibrated by an untimed segment first and updated as the segments go. Every rate
// of the row comes from the median segment by collisions/s (for an even count, the mean
// of the two middle ones), so that the by-type rates add up.
void time_segments(edmd::Simulation& sim, double events, std::int64_t repeats, double& rate, BenchRow& row) {
  Segment calib = run_segment(sim, std::max(events / 4.0, 1.0) / rate);
  if (calib.delta.events() > 0) rate = double(calib.delta.events()) / calib.simulated;
  std::vector<Segment> segments;
  for (std::int64_t r = 0; r < repeats; ++r) {
    segments.push_back(run_segment(sim, events / rate));
    const Segment& s = segments.back();
    if (s.delta.events() > 0) rate = double(s.delta.events()) / s.simulated;
  }
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    return double(a.delta.collisions()) / a.seconds < double(b.delta.collisions()) / b.seconds;
  });
  const std::size_t n = segments.size();
  std::vector<const Segment*> middle = {&segments[n / 2]};
  if (n % 2 == 0) middle.insert(middle.begin(), &segments[n / 2 - 1]);
  auto per_second = [&](auto count) {
    double sum = 0.0;
    for (const Segment* s : middle) sum += double(count(s->delta)) / s->seconds;
    return sum / double(middle.size());
  };
  row.repeats = repeats;
  row.events_rate = per_second([](const edmd::Counters& c) { return c.events(); });
  row.collisions_rate = per_second([](const edmd::Counters& c) { return c.collisions(); });
  row.pair_rate = per_second([](const edmd::Counters& c) { return c.pair; });
  row.plate_rate = per_second([](const edmd::Counters& c) { return c.bottom + c.top; });
  row.cell_rate = per_second([](const edmd::Counters& c) { return c.cell; });
  row.other_rate = per_second([](const edmd::Counters& c) { return c.liftoff + c.recheck + c.stale; });
  double total_events = 0.0, simulated = 0.0;
  for (const auto& s : segments) total_events += double(s.delta.events()), simulated += s.simulated;
  row.events_per_segment = total_events / double(n);
  row.simulated_per_segment = simulated / double(n);
}

// Both rows (observers off, on) of one geometry and size, from one warmed-up simulation.
std::vector<BenchRow> bench_case(const std::string& geometry, std::int64_t n, const BenchEdmdFlags& flags) {
  const bool bilayer = geometry == "bilayer";
  const edmd::SystemParams params = bilayer ? bilayer_of(n) : edmd::elastic_cube(n, kPackingFraction);
  BenchRow base;
  base.geometry = geometry;
  base.beads = n;
  base.box = params.box;
  const auto c0 = Clock::now();
  edmd::Simulation sim(params);
  base.construct_seconds = seconds_since(c0);
  base.warmup_time = bilayer ? flags.warmup_bilayer : flags.warmup_cube;
  const Segment warm = run_segment(sim, base.warmup_time);
  base.warmup_seconds = warm.seconds;
  double rate = std::max(1.0, double(warm.delta.events()) / std::max(warm.simulated, 1e-12));
  const double events = flags.events > 0 ? flags.events : std::clamp(20.0 * double(n), 2e5, 4e6);

  std::vector<BenchRow> rows;
  BenchRow off = base;
  time_segments(sim, events, flags.repeats, rate, off);
  off.bytes_per_bead = double(sim.bytes()) / double(n);
  rows.push_back(off);

  AllObservers observers(params, sim.time());
  observers.attach(sim);
  BenchRow on = base;
  on.observers = true;
  time_segments(sim, events, flags.repeats, rate, on);
  on.bytes_per_bead = double(sim.bytes()) / double(n);
  rows.push_back(on);
  return rows;
}

struct Fig5Timing {
  double seconds = 0.0;
  edmd::Counters counters;
  std::string verdict;
};

Fig5Timing time_fig5(Progress& progress, double done_before) {
  const edmd::SystemParams p = edmd::paper_bilayer();
  Fig5Timing out;
  const auto t0 = Clock::now();
  edmd::Simulation sim(p);
  edmd::SnapshotObserver snapshots({0, 15, 30, 50, 80, 90});
  edmd::SegregationObserver segregation(p, edmd::SegregationOptions{});
  sim.add_observer(&snapshots);
  sim.add_observer(&segregation);
  for (int k = 1; k <= 90; ++k) {
    if (sim.run_until(double(k)) != edmd::RunStatus::Completed)
      throw RunError(fmt::format("the Fig. 5 run failed: {}", sim.report()));
    progress.update(done_before + double(k) / 90.0);
  }
  out.seconds = seconds_since(t0);
  out.counters = sim.counters();
  out.verdict = segregation.verdict().report();
  return out;
}

// The cost (ns) of one random 64-byte read at full memory-level parallelism (the reads do
// not depend on each other) in a buffer of at least `bytes`, rounded up to a power of two
// of cache lines: what a simulation whose state has that size pays per cache line it must
// fetch from wherever the state lives (cache or DRAM). Median of 3 timed passes of 2^22
// reads, after one untimed pass.
double random_read_ns(std::size_t bytes) {
  constexpr std::size_t kLine = 64, kWordsPerLine = kLine / sizeof(std::uint64_t);
  constexpr int kPasses = 64;  // of the 2^16 indices, each with another salt
  std::size_t lines = 1;
  while (lines * kLine < bytes) lines <<= 1;
  std::vector<std::uint64_t> buffer(lines * kWordsPerLine, 1);
  std::vector<std::uint32_t> index(1u << 16);
  std::mt19937_64 rng(20261213);
  for (auto& k : index) k = std::uint32_t(rng() & (lines - 1));
  const std::uint64_t mask = lines - 1;
  std::uint64_t sum = 0;
  std::vector<double> ns;
  for (int rep = 0; rep < 4; ++rep) {
    const auto t0 = Clock::now();
    for (int pass = 0; pass < kPasses; ++pass) {
      const std::uint64_t salt = (std::uint64_t(pass) * 0x9e3779b97f4a7c15ull) & mask;
      for (const std::uint32_t k : index) sum += buffer[((k ^ salt) & mask) * kWordsPerLine];
    }
    if (rep > 0) ns.push_back(seconds_since(t0) * 1e9 / (double(kPasses) * double(index.size())));
  }
  if (sum == 0) return kNaN;  // never: keeps the reads from being optimised away
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

std::string si(double x) {
  if (!std::isfinite(x)) return "-";
  if (x >= 1e6) return fmt::format("{:.3g}M", x / 1e6);
  if (x >= 1e3) return fmt::format("{:.3g}k", x / 1e3);
  return fmt::format("{:.3g}", x);
}

const BenchRow* find_row(const std::vector<BenchRow>& rows, const std::string& geometry, std::int64_t n, bool observers) {
  for (const auto& r : rows)
    if (r.geometry == geometry && r.beads == n && r.observers == observers) return &r;
  return nullptr;
}

void print_table(const BenchEdmdFlags& flags, const std::vector<BenchRow>& rows) {
  fmt::print("edmd event-driven simulator, one core: the median of {} timed segments per case (by collisions/s; after "
             "a warm-up of {} time units for the bilayer, {} for the cube, and a calibration segment)\n",
             flags.repeats, format_number(flags.warmup_bilayer), format_number(flags.warmup_cube));
  fmt::print("{:<8} {:>8} {:>7} {:>4} {:>10} {:>11} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7} {:>8}\n", "state", "N", "L",
             "obs", "events/s", "collisions/s", "pair/s", "plate/s", "cell/s", "other/s", "ev/seg", "B/bead",
             "warm-up");
  for (const auto& r : rows)
    fmt::print("{:<8} {:>8} {:>7.1f} {:>4} {:>10} {:>11} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7.1f} {:>8}\n", r.geometry,
               r.beads, r.box, r.observers ? "on" : "off", si(r.events_rate), si(r.collisions_rate), si(r.pair_rate),
               si(r.plate_rate), si(r.cell_rate), si(r.other_rate), si(r.events_per_segment), r.bytes_per_bead,
               format_duration(r.warmup_seconds));
  fmt::print("(collisions = bead-bead + bead-plate, Counters::collisions(): cell crossings not counted; other = "
             "lift-offs, rechecks and stale predictions; obs on = snapshots, collision angles, plate phases and "
             "segregation observers attached)\n");
}

// The two ends of the scaling target's drop, observers off: N = 10^4 and N = 10^6, or the
// largest N measured above 10^4 when 10^6 was not (--quick: 10^5). Null where not measured.
std::pair<const BenchRow*, const BenchRow*> drop_ends(const std::vector<BenchRow>& rows, const std::string& geometry) {
  const BenchRow* hi = find_row(rows, geometry, 1000000, false);
  if (!hi)
    for (const auto& r : rows)
      if (r.geometry == geometry && !r.observers && r.beads > 10000 && (!hi || r.beads > hi->beads)) hi = &r;
  return {find_row(rows, geometry, 10000, false), hi};
}

struct MemoryYardstick {
  double small_bytes = 0, small_ns = kNaN;  // the N = 10^4 cube's state
  double large_bytes = 0, large_ns = kNaN;  // the largest N's
};

// Random-read costs at the cube's state sizes of N = 10^4 and of the largest N measured.
std::optional<MemoryYardstick> measure_memory(const std::vector<BenchRow>& rows) {
  const auto [lo, hi] = drop_ends(rows, "cube");
  if (!lo || !hi) return std::nullopt;
  MemoryYardstick m;
  m.small_bytes = lo->bytes_per_bead * double(lo->beads);
  m.large_bytes = hi->bytes_per_bead * double(hi->beads);
  m.small_ns = random_read_ns(std::size_t(m.small_bytes));
  m.large_ns = random_read_ns(std::size_t(m.large_bytes));
  return m;
}

void print_reference(const std::vector<BenchRow>& rows, const std::optional<MemoryYardstick>& memory) {
  fmt::print("\nreference points (elastic hard spheres, periodic cube, packing fraction 0.2618, collisions/s on one "
             "core):\n");
  fmt::print("  DynamO: 82.6k-98k at N = 32,000; 58k at N = 108,000\n");
  fmt::print("  Smallenburg (EPJE 2022): 388k at N = 32,000; 176k at N = 108,000\n");
  auto cube = [&](std::int64_t n) { return find_row(rows, "cube", n, false); };
  if (const BenchRow* r = cube(32000)) {
    const double target = 1.5 * 388e3;
    fmt::print("  here: {} at N = 32,000 = {:.2f}x Smallenburg, {:.1f}x DynamO (upper); target >= 1.5 x 388k = 582k: {}\n",
               si(r->collisions_rate), r->collisions_rate / 388e3, r->collisions_rate / 98e3,
               r->collisions_rate >= target ? "met" : "NOT met");
  }
  if (const BenchRow* r = cube(108000))
    fmt::print("  here: {} at N = 108,000 = {:.2f}x Smallenburg, {:.1f}x DynamO\n", si(r->collisions_rate),
               r->collisions_rate / 176e3, r->collisions_rate / 58e3);
  for (const std::string geometry : {"cube", "bilayer"}) {
    const auto [lo, hi] = drop_ends(rows, geometry);
    if (!lo || !hi) continue;
    const std::int64_t hi_n = hi->beads;
    const double drop = 1.0 - hi->collisions_rate / lo->collisions_rate;
    fmt::print("  {}: collisions/s drop from N = 10^4 to {}: {:.1f}%{}\n", geometry,
               hi_n == 1000000 ? "10^6" : fmt::format("{}", hi_n), 100.0 * drop,
               hi_n == 1000000 ? fmt::format(" (target <= 25%: {})", drop <= 0.25 ? "met" : "NOT met")
                               : " (10^6 not measured: run without --quick for the target)");
    if (geometry == "cube" && memory) {
      // The drop in units of the machine's random reads: how many more cache lines per
      // collision the large state's time would pay for, against what a 25 % drop allows.
      const double extra_us = 1e6 / hi->collisions_rate - 1e6 / lo->collisions_rate;
      const double allowed_us = 1e6 / (0.75 * lo->collisions_rate) - 1e6 / lo->collisions_rate;
      const double per_line_us = (memory->large_ns - memory->small_ns) * 1e-3;
      fmt::print("  machine: an independent random 64-byte read costs {:.2f} ns in {:.3g} MB (the N = 10^4 cube's "
                 "state) and {:.2f} ns in {:.3g} MB (N = {}'s); N = {} takes {:.2f} us more per collision than 10^4 "
                 "(the time of {:.0f} such extra reads); a 25% drop allows {:.2f} us ({:.0f} reads)\n",
                 memory->small_ns, memory->small_bytes / 1e6, memory->large_ns, memory->large_bytes / 1e6, hi_n, hi_n,
                 extra_us, extra_us / per_line_us, allowed_us, allowed_us / per_line_us);
    }
  }
}

void write_csv(const std::filesystem::path& path, const BenchEdmdFlags& flags, const Invocation& invocation,
               const std::vector<BenchRow>& rows, const std::optional<Fig5Timing>& fig5,
               const std::optional<MemoryYardstick>& memory) {
  std::filesystem::path dir = path.parent_path();
  OutputBatch batch(dir.empty() ? std::filesystem::path(".") : dir);
  Metadata metadata = run_metadata(invocation, "");
  metadata.push_back({"bench.repeats", std::to_string(flags.repeats), "timed segments per case"});
  metadata.push_back({"bench.events", flags.events > 0 ? format_number(flags.events) : "clamp(20 N, 2e5, 4e6)",
                      "events per segment"});
  metadata.push_back({"bench.warmup_bilayer", format_number(flags.warmup_bilayer), "time units"});
  metadata.push_back({"bench.warmup_cube", format_number(flags.warmup_cube), "time units"});
  metadata.push_back({"bench.cube_packing_fraction", format_number(kPackingFraction), ""});
  if (fig5) metadata.push_back({"bench.fig5_seconds", format_number(fig5->seconds), "s (3136 beads, t = 0 to 90)"});
  if (memory) {
    metadata.push_back({"bench.random_read_ns_small", format_number(memory->small_ns),
                        fmt::format("ns per independent random 64-byte read in {} bytes (the N = 10^4 cube's state)",
                                    format_number(memory->small_bytes))});
    metadata.push_back({"bench.random_read_ns_large", format_number(memory->large_ns),
                        fmt::format("ns per independent random 64-byte read in {} bytes (the largest cube's state)",
                                    format_number(memory->large_bytes))});
  }
  metadata.push_back({"columns", "geometry: bilayer (the paper's state at its area density, L = 60 sqrt(N/3136)) or "
                                 "cube (elastic hard spheres, periodic); observers: off | on; rates per wall second "
                                 "of the median segment by collisions/s: events_rate, collisions_rate (pair + plate), "
                                 "pair_rate, plate_rate, cell_rate, other_rate (lift-offs, rechecks, stale); "
                                 "bytes_per_bead: Simulation::bytes() / N", ""});
  {
    CsvWriter csv(batch.stage(path.filename().string()), metadata,
                  {"geometry", "beads", "box", "observers", "repeats", "events_per_segment", "simulated_per_segment",
                   "events_rate", "collisions_rate", "pair_rate", "plate_rate", "cell_rate", "other_rate",
                   "bytes_per_bead", "construct_seconds", "warmup_time", "warmup_seconds"});
    for (const auto& r : rows)
      csv.row(r.geometry, r.beads, r.box, r.observers ? "on" : "off", r.repeats, r.events_per_segment,
              r.simulated_per_segment, r.events_rate, r.collisions_rate, r.pair_rate, r.plate_rate, r.cell_rate,
              r.other_rate, r.bytes_per_bead, r.construct_seconds, r.warmup_time, r.warmup_seconds);
    csv.close();
  }
  for (const auto& p : batch.commit()) fmt::print("wrote {}\n", p.string());
}

void run_bench_edmd(BenchEdmdFlags flags, const Invocation& invocation) {
  if (!flags.csv.empty()) check_output_file("--csv", flags.csv);  // before minutes of measuring
  if (flags.sizes_opt->count() == 0) {
    flags.sizes = flags.quick ? std::vector<double>{1000, 3162, 10000, 32000, 100000}
                              : std::vector<double>{1000, 3162, 10000, 32000, 108000, 316228, 1000000};
  }
  for (const double n : flags.sizes)
    if (!(n >= 10 && n <= 2e7 && n == std::floor(n)))
      throw InputError(fmt::format("--sizes: {} is out of range: allowed whole numbers in [10, 2e7]", format_number(n)));
  for (const auto& g : flags.geometries)
    if (g != "bilayer" && g != "cube")
      throw InputError(fmt::format("--geometry: '{}' is out of range: allowed bilayer, cube", g));
  if (flags.repeats < 1 || flags.repeats > 1000)
    throw InputError(fmt::format("--repeats: {} is out of range: allowed [1, 1000]", flags.repeats));
  if (!(flags.events >= 0 && flags.events <= 1e10))
    throw InputError(fmt::format("--events: {} is out of range: allowed [0, 1e10]", format_number(flags.events)));
  if (!(flags.warmup_bilayer > 0 && flags.warmup_bilayer <= 1e4) || !(flags.warmup_cube > 0 && flags.warmup_cube <= 1e4))
    throw InputError("--warmup-bilayer, --warmup-cube: out of range: allowed (0, 1e4] time units");
  const auto lock = lock_folder_of(flags.csv, "--csv");  // one run per folder, before any output

  // Work in "events", roughly: each case costs ~ N x (warm-up) + 2 x (1 + repeats) x segment.
  std::vector<std::pair<std::string, std::int64_t>> cases;
  for (const auto& g : flags.geometries)
    for (const double n : flags.sizes) cases.emplace_back(g, std::int64_t(n));
  Progress progress("bench edmd", double(cases.size()) + (flags.fig5 ? 1.0 : 0.0), "cases",
                    ProgressOptions{.quiet = flags.quiet});
  std::vector<BenchRow> rows;
  double done = 0.0;
  for (const auto& [g, n] : cases) {
    for (auto& r : bench_case(g, n, flags)) rows.push_back(r);
    progress.update(++done);
  }
  std::optional<Fig5Timing> fig5;
  if (flags.fig5) fig5 = time_fig5(progress, done);
  progress.finish();

  const std::optional<MemoryYardstick> memory = measure_memory(rows);
  print_table(flags, rows);
  print_reference(rows, memory);
  if (fig5) {
    const auto& c = fig5->counters;
    fmt::print("\nFig. 5 run (3136 beads, L = 60, t = 0 to 90, snapshot and segregation observers): {} wall, {} "
               "events ({:.3g}/s), {} collisions ({:.3g}/s); target <= 2 min: {}; {}\n",
               format_duration(fig5->seconds), c.events(), double(c.events()) / fig5->seconds, c.collisions(),
               double(c.collisions()) / fig5->seconds, fig5->seconds <= 120.0 ? "met" : "NOT met", fig5->verdict);
  }
  if (!flags.csv.empty()) write_csv(flags.csv, flags, invocation, rows, fig5, memory);
}

}  // namespace

void register_bench_edmd(CLI::App& bench, const Invocation& invocation) {
  auto flags = std::make_shared<BenchEdmdFlags>();
  CLI::App* sub = bench.add_subcommand(
      "edmd", "Events/s (by type), collisions/s and bytes per bead of the event-driven simulator for N = 10^3 .. "
              "10^6: the paper's bilayer at its area density and elastic hard spheres in a periodic cube (packing "
              "fraction 0.2618), observers off and on; against the published reference points.");
  sub->add_flag("--quick", flags->quick, "sizes up to 10^5 only");
  flags->sizes_opt = sub->add_option("--sizes", flags->sizes, "bead counts N (comma-separated)")->delimiter(',');
  flags->geometry_opt = sub->add_option("--geometry", flags->geometries, "bilayer, cube or both (comma-separated)")
                            ->delimiter(',')
                            ->capture_default_str();
  flags->repeats_opt = sub->add_option("--repeats", flags->repeats, "timed segments per case (the median is reported)")
                           ->capture_default_str();
  flags->events_opt = sub->add_option("--events", flags->events, "events per timed segment (0: clamp(20 N, 2e5, 4e6))")
                          ->capture_default_str();
  flags->warmup_bilayer_opt = sub->add_option("--warmup-bilayer", flags->warmup_bilayer,
                                              "simulated warm-up of the bilayer (time units)")
                                  ->capture_default_str();
  flags->warmup_cube_opt = sub->add_option("--warmup-cube", flags->warmup_cube, "simulated warm-up of the cube (time units)")
                               ->capture_default_str();
  sub->add_flag("--fig5", flags->fig5, "also time the whole Fig. 5 run (3136 beads, t = 0 to 90; target <= 2 min)");
  sub->add_option("--csv", flags->csv, "also write the rows to this CSV file");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->callback([flags, &invocation] { run_bench_edmd(*flags, invocation); });
}

}  // namespace syncseg::tools
