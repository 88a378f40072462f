// `syncseg bench sweep`: what a phase-diagram sweep costs, timed on whole runs of this
// program (it runs itself, /proc/self/exe, in a temporary folder it removes):
//  - one run of the paper's bilayer (data/scenes/fig7_paper.toml: 3136 beads) at f = 50 and
//    at f = 200 to a short t, on one thread; runs per hour per core at the scene's t_end are
//    extrapolated by time (events per simulated time taken as constant past the start:
//    an assumption, stated in the output);
//  - a small sweep (60 beads, 8 runs) on 1 and 2 threads, and (with mpirun) on 3 MPI ranks
//    (rank 0 coordinates, 2 work) against 1 process: medians of `repeats` whole processes;
//  - the coordinator's cost per run, from rank 0's own account (the "MPI:" line: time
//    busy per result and bytes per result), and from it the efficiency at 1000 ranks:
//    work / (work + coordinator time per run x ranks), the coordinator serialising one
//    result per worker per run, a run taking the paper-size time measured here.
// Timings are wall-clock (std::chrono::steady_clock) of processes on a shared machine:
// medians and ratios, not a timed test.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"

namespace syncseg::tools {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchSweepFlags {
  std::string paper_scene = "data/scenes/fig7_paper.toml";
  double paper_t = 0.5;         ///< simulated time of each paper-size run
  std::int64_t repeats = 3;     ///< whole processes per case (the median is reported)
  std::int64_t ranks = 3;       ///< MPI ranks of the scaling case
  double projected_ranks = 1000;
  bool no_mpi = false;
};

const char* kSmallScene =
    "name = \"bench_sweep\"\n[system]\nbeads = 60\nbox = 8\n[verdict]\nrelabellings = 19\ntile = 2\n[output]\ndir = \"out\"\n";
constexpr const char* kSmallGrid = "--frequencies 30,60 --amplitudes 0.1,0.2 --runs 2 --t-end 1 -q --no-figures";
// mpirun as root needs Open MPI's consent; --oversubscribe: more ranks than cores.
constexpr const char* kMpirunEnv = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1";

struct Ran {
  double seconds = 0.0;
  double cpu_seconds = 0.0;  ///< user + system of the process (a loaded machine stretches `seconds`)
  std::string out, err;
};

class Bench {
 public:
  Bench() : dir_(fs::temp_directory_path() / fmt::format("syncseg_bench_sweep_{}", ::getpid())) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    self_ = fs::read_symlink("/proc/self/exe").string();
  }
  ~Bench() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }
  // `prefix syncseg args` in the folder, timed as a whole; a failure is this bench's.
  Ran run(const std::string& args, const std::string& prefix = "") const {
    const std::string command = fmt::format("cd '{}' && {} '{}' {} > run.out 2> run.err", dir_.string(), prefix, self_,
                                            args);
    const auto t0 = Clock::now();
    const double cpu0 = children_cpu();
    const int status = std::system(command.c_str());
    Ran r;
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    r.cpu_seconds = children_cpu() - cpu0;
    r.out = read(dir_ / "run.out");
    r.err = read(dir_ / "run.err");
    if (status != 0) throw RunError(fmt::format("bench sweep: `syncseg {}` failed: {}", args, r.err));
    return r;
  }

 private:
  static double children_cpu() {
    rusage u{};
    ::getrusage(RUSAGE_CHILDREN, &u);
    const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
  std::string self_;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A number the output gives after `pattern` (a regex with one group).
double number_after(const std::string& text, const std::string& pattern, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern)))
    throw RunError(fmt::format("bench sweep: no {} in the program's output:\n{}", what, text));
  return std::stod(m[1].str());
}

void run_bench_sweep(const BenchSweepFlags& flags) {
  if (flags.repeats < 1 || flags.repeats > 100)
    throw InputError(fmt::format("--repeats: {} is out of range: allowed 1 to 100", flags.repeats));
  if (flags.ranks < 2 || flags.ranks > 64)
    throw InputError(fmt::format("--ranks: {} is out of range: allowed 2 to 64", flags.ranks));
  if (!(flags.paper_t > 0.0 && flags.paper_t <= 100.0))
    throw InputError(fmt::format("--paper-t: {} is out of range: allowed (0, 100]", format_number(flags.paper_t)));
  const fs::path paper = fs::absolute(flags.paper_scene);
  if (!fs::exists(paper)) throw InputError(fmt::format("--paper-scene: {}: no such file", flags.paper_scene));
  Bench bench;
  std::ofstream(bench.dir() / "small.toml") << kSmallScene;
  // The paper's scene without its verdict history (sampled every 5 time units, longer than
  // the short runs here; an observer's sampling, not the dynamics).
  {
    std::ifstream in(paper);
    std::ofstream out(bench.dir() / "paper.toml");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("history_interval", 0) != 0) out << line << "\n";
  }

  // 1. The paper's size, one run on one thread per frequency; the scene's own t_end.
  constexpr double kPaperTEnd = 100.0;  // data/scenes/fig7_paper.toml's run.t_end
  fmt::print("sweep cost at the paper's size ({} without its verdict history, one run on 1 thread to t = {}, "
             "extrapolated to t = {} by time):\n",
             flags.paper_scene, format_number(flags.paper_t), format_number(kPaperTEnd));
  double paper_run_seconds = 0.0;
  for (const double f : {50.0, 200.0}) {
    const Ran r = bench.run(fmt::format("phase-diagram paper.toml --frequencies {} --amplitudes 0.1 --runs 1 --t-end {} "
                                        "--jobs 1 -q --no-figures --out paper",
                                        format_number(f), format_number(flags.paper_t)));
    const double run_seconds = number_after(r.out, R"(\(([0-9.eE+-]+) s of run time each)", "run time");
    // Per core: the process's CPU time (the prediction's included: an upper bound), not
    // the wall time a loaded machine stretches.
    const double at_t_end = r.cpu_seconds * kPaperTEnd / flags.paper_t;
    paper_run_seconds = std::max(paper_run_seconds, at_t_end);
    fmt::print("  f = {:>3}, Γ = 0.1: run {:.3g} s wall, process {:.3g} s CPU to t = {} -> {:.3g} CPU s to t = {}: "
               "{:.3g} runs per hour per core\n",
               format_number(f), run_seconds, r.cpu_seconds, format_number(flags.paper_t), at_t_end,
               format_number(kPaperTEnd), 3600.0 / at_t_end);
  }

  // 2. Threads: the small sweep on 1 and 2.
  const auto medians = [&](const std::string& args, const std::string& prefix) {
    std::vector<double> t;
    Ran last;
    for (std::int64_t k = 0; k < flags.repeats; ++k) {
      last = bench.run(args, prefix);
      t.push_back(last.seconds);
    }
    return std::make_pair(median(t), last);
  };
  const std::string small = fmt::format("phase-diagram small.toml {}", kSmallGrid);
  const double one = medians(small + " --jobs 1", "").first;
  const double two = medians(small + " --jobs 2", "").first;
  fmt::print("small sweep (60 beads, 8 runs to t = 1; whole processes, median of {}):\n", flags.repeats);
  fmt::print("  1 thread {:.3g} s, 2 threads {:.3g} s: speed-up {:.2f} (ideal 2 on 2 free cores)\n", one, two,
             one / two);

  // 3. MPI ranks against one process; the coordinator's own account.
  if (flags.no_mpi || std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    fmt::print("  MPI: skipped ({})\n", flags.no_mpi ? "--no-mpi" : "no mpirun on PATH");
    return;
  }
  const std::string prefix = fmt::format("{} mpirun --oversubscribe -n {}", kMpirunEnv, flags.ranks);
  const auto [mpi, ran] = medians(small, prefix);
  const double per_run_ms = number_after(ran.err, R"(rank 0 busy [0-9.eE+-]+ s \(([0-9.eE+-]+) ms per run\))",
                                         "coordinator time (a build without MPI?)");
  const double bytes = number_after(ran.err, R"(bytes received \(([0-9.eE+-]+) per run\))", "bytes per run");
  fmt::print("  {} MPI ranks ({} working) {:.3g} s: speed-up {:.2f} over 1 process\n", flags.ranks, flags.ranks - 1,
             mpi, one / mpi);
  fmt::print("coordinator (rank 0) per run: {:.3g} ms busy (receive, checkpoint bookkeeping, reply), {:.0f} bytes "
             "received\n",
             per_run_ms, bytes);
  const double work = paper_run_seconds, coordinator = per_run_ms * 1e-3;
  const double efficiency = work / (work + coordinator * flags.projected_ranks);
  fmt::print("projection to {} ranks (paper-size runs of {:.3g} s, the slowest above; rank 0 serves one result per "
             "run, serially): efficiency = work / (work + coordinator x ranks) = {:.3g}\n",
             format_number(flags.projected_ranks), work, efficiency);
}

}  // namespace

void register_bench_sweep(CLI::App& bench, const Invocation&) {
  auto flags = std::make_shared<BenchSweepFlags>();
  CLI::App* sub = bench.add_subcommand(
      "sweep", "The cost of a phase-diagram sweep: runs per hour per core at the paper's size, the speed-up on 2 "
               "threads and on MPI ranks, the coordinator's time and bytes per run, and the projected efficiency at "
               "1000 ranks.");
  sub->add_option("--paper-scene", flags->paper_scene, "the paper-size scene")->capture_default_str();
  sub->add_option("--paper-t", flags->paper_t, "simulated time of each paper-size run")->capture_default_str();
  sub->add_option("--repeats", flags->repeats, "whole processes per scaling case (the median)")->capture_default_str();
  sub->add_option("--ranks", flags->ranks, "MPI ranks of the scaling case (rank 0 coordinates)")->capture_default_str();
  sub->add_flag("--no-mpi", flags->no_mpi, "skip the MPI case");
  sub->callback([flags] { run_bench_sweep(*flags); });
}

}  // namespace syncseg::tools
