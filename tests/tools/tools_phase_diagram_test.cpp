// `syncseg phase-diagram` end to end: bad scenes refused with the key and nothing written;
// the predicted region of each point against the paper's windows (known answers from
// `syncseg window data/scenes/paper.toml`); the same results on one thread and on two;
// a resumed sweep reusing the finished runs of a smaller grid gives what a fresh sweep
// gives, and so does one killed with SIGKILL mid-sweep and resumed; the gray band by the
// paper's rule; an early-stopped run ends where the replay of the full run's history says;
// and (long) the two cases of Fig. 6 told apart as the prediction says.

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_workspace.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/phase_diagram/prediction.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::read_all;
using syncseg_test::lines_of;
using syncseg_test::Workspace;
using syncseg_test::data_rows;

namespace {

// Regression pins: the paper's windows at f = 50 (unique period-1 level), pinned from the
// program's output (`syncseg window data/scenes/paper.toml`) on 2026-12-14. The independent
// check is tools_ps_cli_test's "the pinned window digits are the precise reference's to the
// printed digits" (its kPinnedUniqueA7, kPinnedUniqueB7: the ends solved in 50 digits).
// So Γ = 0.1 has both in PS, 0.2 only A, 0.25 neither.
constexpr double kPinnedUniqueA[2] = {0.0524714, 0.2328680};
constexpr double kPinnedUniqueB[2] = {0.0178126, 0.1912602};
static_assert(kPinnedUniqueA[0] < 0.1 && 0.1 < kPinnedUniqueB[1] && kPinnedUniqueB[1] < 0.2 &&
              0.2 < kPinnedUniqueA[1] && kPinnedUniqueA[1] < 0.25);
constexpr const char* kPoints = "--frequencies 50 --amplitudes 0.25,0.1,0.2";

// Small and short: the verdicts of such runs mean little, the plumbing is what is tested.
const char* kTinyScene = R"(name = "tiny"
[system]
beads = 64
box = 8
[run]
t_end = 0.3
[verdict]
relabellings = 19
tile = 2
[output]
dir = "results"
)";

// Column `name` of each data row, keyed by the row's first two fields (f, gamma).
std::map<std::string, std::string> column(const std::string& csv, const std::string& name) {
  const auto rows = data_rows(csv);
  std::map<std::string, std::string> out;
  if (rows.empty()) return out;
  const auto header = syncseg::tools::split(rows[0], ',');
  const auto at = std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto f = syncseg::tools::split(rows[k], ',');
    if (at < f.size()) out[f[0] + "," + f[1]] = f[at];
  }
  return out;
}

}  // namespace

TEST_CASE("phase-diagram: bad scenes and flags are refused with the key, and nothing is written", "[tools][cli]") {
  Workspace ws("phase_bad");
  struct Case {
    std::string scene, flags, message;
  };
  std::vector<Case> cases = {
      {"[drive]\namplitude = 0.1\n", "", "unknown key 'drive'"},
      {"[grid]\namplitudes = [0.1, -1]\n", "", "key 'grid.amplitudes' element 2 = -1 is out of range"},
      {"[grid]\nfrequencies = []\n", "", "key 'grid.frequencies' is empty"},
      {"[observe.snapshots]\n", "", "unknown key 'observe.snapshots'"},
      {"[verdict]\ntile = 40\n", "", "verdict.tile"},
      {"[run]\nchekpoints = false\n", "", "did you mean 'run.checkpoints'"},
      {"[species.A]\n", "", "at least two species"},
      {"", "--jobs -1", "--jobs"},
      {"", "--frequencies 50,0", "element 2 = 0"},
      // The analytic solver's own limit, at every grid frequency (not only the first).
      {"", "--frequencies 50,1e9", "key 'grid.frequencies' element 2 = 1000000000 is out of range"},
      // Windows are searched in [gamma_low, gamma_high]: outside, the prediction would be clipped.
      {"[window]\ngamma_high = 0.15\n[grid]\namplitudes = [0.1, 0.2]\n", "",
       "key 'grid.amplitudes' element 2 = 0.2 is out of range: allowed 0 or within"},
      // A species without beads makes every verdict "mixed".
      {"[species.A]\nbeads = 64\n[species.B]\nbeads = 0\n", "", "species B has no beads"},
      {"", "--beads 1", "species B has no beads (system.beads = 1)"},
      // The grid's bilayer axes: each element checked as system.H and system.beads are.
      {"[grid]\ngaps = [0.5, 1.5]\n", "", "key 'grid.gaps' element 2 = 1.5 is out of range: allowed (0, 1)"},
      {"[grid]\ngaps = []\n", "", "key 'grid.gaps' is empty"},
      {"[grid]\narea_fractions = [1.2]\n", "", "key 'grid.area_fractions' element 1 = 1.2 is out of range"},
      // 0.95 x 4 x 60^2 / pi = 4354 beads: more than the floor(L)^2 = 3600 cells of L = 60 hold.
      {"[grid]\narea_fractions = [0.5, 0.95]\n", "",
       "key 'grid.area_fractions' element 2 = 0.95 is out of range: allowed at most floor(L)^2 = 3600 beads"},
      {"[grid]\narea_fractions = [0.5, 1e-4]\n", "", "key 'grid.area_fractions' element 2 = 0.0001 is out of range"},
      {"[grid]\nfrequencies = [50]\namplitudes = [0.1]\n[run]\nruns = 1000\n[observe.figure]\ngamma_max = 0.05\n", "",
       "observe.figure.gamma_max"},
  };
  // 101 x 11 x 1000 runs: refused before anything runs.
  std::string many = "--runs 1000 --amplitudes 0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1 --frequencies 1";
  for (int f = 2; f <= 101; ++f) {
    many += ',';  // appended apart: GCC 12 warns falsely (-Wstringop-overflow) on "," + to_string
    many += std::to_string(f);
  }
  cases.push_back({"", many, "= 1.11e+06 runs: allowed at most 1e+06 in one sweep"});
  for (const auto& c : cases) {
    INFO(c.scene << " " << c.flags);
    ws.write("bad.toml", std::string("[output]\ndir = \"never\"\n") + c.scene);
    const auto r = ws.run("phase-diagram bad.toml -q " + c.flags);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(c.message));
    CHECK(lines_of(r.err).size() == 1);
    CHECK_FALSE(fs::exists(ws.dir() / "never"));
  }
}

TEST_CASE("phase-diagram: outputs, the predicted regions of the paper's windows, and one thread = two",
          "[tools][cli]") {
  Workspace ws("phase_outputs");
  ws.write("tiny.toml", kTinyScene);
  const auto one = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --jobs 1 ") + kPoints);
  INFO(one.err);
  REQUIRE(one.status == 0);
  const std::string points = read_all(ws.dir() / "results/phase_diagram.csv");
  const std::string runs = read_all(ws.dir() / "results/phase_diagram_runs.csv");
  CHECK_THAT(points, Contains("# system.beads = 64"));
  CHECK_THAT(points, Contains("# prediction.level = unique period-1"));
  CHECK(data_rows(points).size() == 4);  // the column row and three points
  CHECK(data_rows(runs).size() == 4);
  const auto region = column(points, "predicted_region");
  CHECK(region.at("50,0.1") == "all");
  CHECK(region.at("50,0.2") == "only_A");
  CHECK(region.at("50,0.25") == "none");
  const auto expected = column(points, "expected");
  CHECK(expected.at("50,0.1") == "segregated");
  CHECK(expected.at("50,0.2") == "open");
  CHECK(expected.at("50,0.25") == "mixed");
  const auto accel = column(points, "gamma_omega2_over_g");
  CHECK(std::stod(accel.at("50,0.1")) == Approx(0.1 * std::pow(2 * M_PI * 50, 2) / 980).epsilon(1e-12));
  for (const auto& [key, checks] : column(runs, "invariant_checks")) CHECK(std::stoi(checks) >= 10);
  for (const auto& [key, t] : column(runs, "verdict_time")) CHECK(t == "0.3");  // the verdict is the end's
  CHECK_THAT(one.out, Contains("A and B in PS"));
  CHECK_THAT(one.out, Contains("only A in PS"));
  // Γ = 0.2 is the gray band (B past its window's top, A in PS): segregated by the paper's
  // rule, open by the strict one; the distance to the nearest end is B's top or A's.
  const auto paper = column(points, "paper_unique"), strict = column(points, "strict_unique");
  CHECK(paper.at("50,0.2") == "segregated");
  CHECK(strict.at("50,0.2") == "open");
  CHECK(paper.at("50,0.25") == "mixed");
  CHECK(paper.at("50,0.1") == "segregated");
  const double distance = std::stod(column(points, "boundary_distance_unique").at("50,0.2"));
  constexpr double kPinnedDigits = 1e-7;  // the pins' printed digits
  CHECK(distance == Approx(std::min(0.2 - kPinnedUniqueB[1], kPinnedUniqueA[1] - 0.2)).margin(kPinnedDigits));
  CHECK_THAT(one.out, Contains("agreement:"));

  const auto two = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --jobs 2 --out results2 ") + kPoints);
  REQUIRE(two.status == 0);
  CHECK(data_rows(read_all(ws.dir() / "results2/phase_diagram.csv")) == data_rows(points));
  CHECK(data_rows(read_all(ws.dir() / "results2/phase_diagram_runs.csv")) == data_rows(runs));
  // The checkpoint stays by default (for a later --resume with more points); false removes it.
  CHECK(fs::exists(ws.dir() / "results/checkpoint.bin"));
  CHECK_THAT(one.out, Contains("checkpoint kept: results/checkpoint.bin (3 finished runs"));
}

TEST_CASE("phase-diagram: run.keep_checkpoint = false removes the sweep's checkpoint, and only its own",
          "[tools][cli]") {
  Workspace ws("phase_keep");
  std::string scene = kTinyScene;
  scene.replace(scene.find("t_end = 0.3"), 11, "t_end = 0.3\nkeep_checkpoint = false");
  ws.write("tiny.toml", scene);
  const auto r = ws.run("phase-diagram tiny.toml -q --no-figures --frequencies 50 --amplitudes 0.1");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(ws.dir() / "results/checkpoint.bin"));
  // With run.checkpoints = false a checkpoint found there is not this sweep's: it stays.
  ws.write("other.bin", "not ours");
  scene.replace(scene.find("keep_checkpoint = false"), 23, "checkpoints = false\ncheckpoint = \"other.bin\"");
  ws.write("tiny.toml", scene);
  const auto r2 = ws.run("phase-diagram tiny.toml -q --no-figures --frequencies 50 --amplitudes 0.1");
  INFO(r2.err);
  REQUIRE(r2.status == 0);
  CHECK(read_all(ws.dir() / "other.bin") == "not ours");
}

// Regression: k * (t_end / 50) can round an ulp below t_end, and the verdict's sample at
// t_end was then taken a chunk early and refused ("no segregation sample at t_end"); about
// one t_end in eight failed so (0.11, 0.21, 0.41, 29, ...).
TEST_CASE("phase-diagram: the verdict is taken at t_end for t_end values whose grid rounds below it", "[tools][cli]") {
  Workspace ws("phase_t_end");
  ws.write("tiny.toml", kTinyScene);
  for (const char* t_end : {"0.11", "0.21", "0.41", "0.45"}) {
    const auto r = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --frequencies 50 --amplitudes 0.1 --t-end ") +
                          t_end);
    INFO(t_end << ": " << r.err);
    REQUIRE(r.status == 0);
    for (const auto& [key, t] : column(read_all(ws.dir() / "results/phase_diagram_runs.csv"), "verdict_time"))
      CHECK(t == t_end);
  }
}

TEST_CASE("phase-diagram: --resume reuses the finished runs of a smaller grid and ends as a fresh sweep",
          "[tools][cli]") {
  Workspace ws("phase_resume");
  ws.write("tiny.toml", kTinyScene);
  const auto first = ws.run("phase-diagram tiny.toml -q --no-figures --keep-checkpoint --frequencies 50 --amplitudes 0.1,0.2");
  INFO(first.err);
  REQUIRE(first.status == 0);
  REQUIRE(fs::exists(ws.dir() / "results/checkpoint.bin"));
  const auto resumed = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --resume ") + kPoints);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.err, Contains("resumed: 2 of 3 runs"));
  CHECK_THAT(resumed.out, Contains("runs: 1 simulated"));
  const auto fresh = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --out fresh ") + kPoints);
  REQUIRE(fresh.status == 0);
  CHECK(data_rows(read_all(ws.dir() / "results/phase_diagram_runs.csv")) ==
        data_rows(read_all(ws.dir() / "fresh/phase_diagram_runs.csv")));
  CHECK(data_rows(read_all(ws.dir() / "results/phase_diagram.csv")) ==
        data_rows(read_all(ws.dir() / "fresh/phase_diagram.csv")));

  // A sweep of a subset reuses its run, and its summary counts only that run (the
  // checkpoint holds three).
  const auto subset = ws.run("phase-diagram tiny.toml -q --no-figures --resume --frequencies 50 --amplitudes 0.1");
  INFO(subset.err);
  REQUIRE(subset.status == 0);
  CHECK_THAT(subset.out, Contains("runs: none simulated, all 1 from the checkpoint"));
  const auto checks = column(read_all(ws.dir() / "results/phase_diagram_runs.csv"), "invariant_checks");
  REQUIRE(checks.size() == 1);
  CHECK_THAT(subset.out, Contains("invariant checks: " + checks.begin()->second + " passed"));

  // Runs of another physics are not reused: the checkpoint is refused, naming the key.
  REQUIRE(ws.run("phase-diagram tiny.toml -q --no-figures --keep-checkpoint --frequencies 50 --amplitudes 0.1").status == 0);
  const auto other = ws.run("phase-diagram tiny.toml -q --no-figures --resume --t-end 0.2 --frequencies 50 --amplitudes 0.1");
  CHECK(other.status == 2);
  CHECK_THAT(other.err, Contains("run.t_end = 0.3 there, 0.2 now"));  // fingerprint_difference, as simulate says it

  // Regression: each subcommand refuses the other's checkpoint by name (simulate used to
  // read a sweep's checkpoint as its own and call it "truncated").
  ws.write("sim.toml", "[system]\nbeads = 64\nbox = 8\n[run]\nt_end = 0.05\n[output]\ndir = \"results\"\n");
  const auto simulate_on_sweep = ws.run("simulate sim.toml --resume -q --no-figures");
  CHECK(simulate_on_sweep.status == 2);
  CHECK_THAT(simulate_on_sweep.err, Contains("written by `syncseg phase-diagram`, not `syncseg simulate`"));
  REQUIRE(ws.run("simulate sim.toml --keep-checkpoint -q --no-figures --out single").status == 0);
  const auto sweep_on_simulate =
      ws.run("phase-diagram tiny.toml -q --no-figures --resume --out single --frequencies 50 --amplitudes 0.1");
  CHECK(sweep_on_simulate.status == 2);
  CHECK_THAT(sweep_on_simulate.err, Contains("written by `syncseg simulate`, not `syncseg phase-diagram`"));
  CHECK_THAT(sweep_on_simulate.err, Contains("give this run another run.checkpoint or --out"));
  // Nor does either replace the other's checkpoint when starting afresh there.
  const auto sweep_over_simulate =
      ws.run("phase-diagram tiny.toml -q --no-figures --out single --frequencies 50 --amplitudes 0.1");
  CHECK(sweep_over_simulate.status == 2);
  CHECK(sweep_over_simulate.err == "single/checkpoint.bin: holds a `syncseg simulate` checkpoint; refusing to replace "
                                   "it: give this run another run.checkpoint or --out, or remove the file\n");
  CHECK_FALSE(fs::exists(ws.dir() / "single/phase_diagram.csv"));
  const auto simulate_again = ws.run("simulate sim.toml --keep-checkpoint -q --no-figures --out single");
  CHECK(simulate_again.status == 0);
  CHECK_THAT(simulate_again.err, Contains("note: single/checkpoint.bin exists; starting afresh"));
}

TEST_CASE("phase-diagram: a sweep killed with SIGKILL and resumed ends as the uninterrupted sweep", "[tools][cli]") {
  // Six runs of about 0.1-0.3 s each, on one thread: the kill falls between checkpoints.
  const std::string args = "--frequencies 50,70 --amplitudes 0.1,0.2,0.25 --t-end 1 --jobs 1";
  Workspace ws("phase_killed");
  ws.write("tiny.toml", kTinyScene);
  const auto reference = ws.run("phase-diagram tiny.toml -q --no-figures --out reference " + args);
  INFO(reference.err);
  REQUIRE(reference.status == 0);

  const fs::path checkpoint = ws.dir() / "results" / "checkpoint.bin";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (chdir(ws.dir().c_str()) != 0) _exit(127);
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
    execl(SYNCSEG_PROGRAM, SYNCSEG_PROGRAM, "phase-diagram", "tiny.toml", "-q", "--no-figures", "--frequencies",
          "50,70", "--amplitudes", "0.1,0.2,0.25", "--t-end", "1", "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFSIGNALED(status));  // killed, not finished
  REQUIRE(fs::exists(checkpoint));
  CHECK_FALSE(fs::exists(ws.dir() / "results" / "phase_diagram.csv"));  // no output of a killed sweep

  const auto resumed = ws.run("phase-diagram tiny.toml -q --no-figures --resume " + args);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.err, Contains("resumed: "));
  CHECK(data_rows(read_all(ws.dir() / "results/phase_diagram_runs.csv")) ==
        data_rows(read_all(ws.dir() / "reference/phase_diagram_runs.csv")));
  CHECK(data_rows(read_all(ws.dir() / "results/phase_diagram.csv")) ==
        data_rows(read_all(ws.dir() / "reference/phase_diagram.csv")));
  for (const auto& e : fs::directory_iterator(ws.dir() / "results")) CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
}

TEST_CASE("phase-diagram: the two cases of Fig. 6 are told apart as the prediction says (f = 50, Γ = 0.1 and 0.25), and the gray band at Γ = 0.2 mixes",
          "[tools][cli][long]") {
  Workspace ws("phase_fig6");
  // 784 beads in 30 x 30 (the paper's area fraction) to t = 20, as tests/edmd/statistical_test.
  ws.write("fig6.toml", R"(name = "fig6"
[system]
beads = 784
box = 30
[run]
t_end = 20
[verdict]
[output]
dir = "results"
)");
  // Three seeds a point (one can flip with a compiler's rounding): every run's verdict, and
  // the mean ratio clear of the threshold 2 by 3 standard errors (as statistical_test).
  const auto r =
      ws.run("phase-diagram fig6.toml -q --no-figures --jobs 2 --frequencies 50 --amplitudes 0.1,0.2,0.25 --runs 3");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const std::string points = read_all(ws.dir() / "results/phase_diagram.csv");
  const auto verdict = column(points, "verdict");
  CHECK(verdict.at("50,0.1") == "segregated");
  CHECK(verdict.at("50,0.25") == "mixed");
  const auto segregated_runs = column(points, "segregated_runs");
  CHECK(segregated_runs.at("50,0.1") == "3");
  CHECK(segregated_runs.at("50,0.25") == "0");
  constexpr double kThreshold = 2.0, kSigmas = 3.0;
  const auto ratio = column(points, "ratio_mean"), ratio_error = column(points, "ratio_error");
  CHECK(std::stod(ratio.at("50,0.1")) - kThreshold > kSigmas * std::stod(ratio_error.at("50,0.1")));
  CHECK(kThreshold - std::stod(ratio.at("50,0.25")) > kSigmas * std::stod(ratio_error.at("50,0.25")));
  const auto agrees = column(points, "agrees");
  CHECK(agrees.at("50,0.1") == "yes");
  CHECK(agrees.at("50,0.25") == "yes");
  CHECK_THAT(r.out, Contains("agreement: 2 of 2 points"));
  // The gray band (only A in PS, B past its top): the paper's rule says segregated, but at
  // this size and t_end no seed segregates (measured 2026-12-18: S/S_relabelled 1.04, 1.37 and 1.10 for
  // seeds 1-3, against 2): the paper's claim fails here, and a change that made the layer
  // segregate would be a change of the simulator's physics worth a look.
  CHECK(column(points, "paper_unique").at("50,0.2") == "segregated");
  CHECK(segregated_runs.at("50,0.2") == "0");
  CHECK(verdict.at("50,0.2") != "segregated");
}

TEST_CASE("phase-diagram: an early-stopped run ends where the replay of the full run's history says, with its verdict",
          "[tools][cli]") {
  Workspace ws("phase_early_stop");
  // Ten verdict samples a run; the early stop after the verdict held two intervals.
  std::string scene = kTinyScene;
  const auto insert_after = [&](const std::string& line, const std::string& added) {
    REQUIRE(scene.find(line) != std::string::npos);
    scene.insert(scene.find(line) + line.size(), added);
  };
  insert_after("[verdict]\n", "history_interval = 0.03\n");
  ws.write("full.toml", scene);
  insert_after("t_end = 0.3\n", "early_stop_hold = 0.06\n");
  ws.write("early.toml", scene);
  const auto full = ws.run(std::string("phase-diagram full.toml -q --no-figures --out full ") + kPoints);
  INFO(full.err);
  REQUIRE(full.status == 0);
  const auto early = ws.run(std::string("phase-diagram early.toml -q --no-figures --out early ") + kPoints);
  INFO(early.err);
  REQUIRE(early.status == 0);
  // The full runs' histories, by point (one run each).
  std::map<std::string, std::pair<std::vector<double>, std::vector<std::uint8_t>>> history;
  const auto rows = data_rows(read_all(ws.dir() / "full/phase_diagram_history.csv"));
  REQUIRE(rows.size() > 1);
  const auto header = syncseg::tools::split(rows[0], ',');
  const auto index = [&](const char* name) {
    return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t time_at = index("time"), segregated_at = index("segregated");
  REQUIRE(segregated_at < header.size());
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto f = syncseg::tools::split(rows[k], ',');
    auto& h = history[f[0] + "," + f[1]];
    h.first.push_back(std::stod(f[time_at]));
    h.second.push_back(std::uint8_t(std::stoi(f[segregated_at])));
  }
  const std::string runs = read_all(ws.dir() / "early/phase_diagram_runs.csv");
  const auto stopped = column(runs, "stopped_early"), t_end = column(runs, "t_end"), seg = column(runs, "segregated");
  int stopped_runs = 0;
  for (const auto& [key, flag] : stopped) {
    INFO(key);
    const auto& [time, verdicts] = history.at(key);
    const auto at = syncseg::tools::early_stop_sample(time, verdicts, 0.06, 0.3);
    REQUIRE(at.has_value() == (flag == "1"));
    if (!at) continue;
    ++stopped_runs;
    constexpr double kPrinted = 1e-12;  // the CSV's shortest round-trip digits of a sample time
    CHECK(std::stod(t_end.at(key)) == Approx(time[*at]).margin(kPrinted));
    CHECK(seg.at(key) == std::to_string(verdicts[*at]));
  }
  CHECK(stopped_runs > 0);  // the hold is 2 of 10 samples: a run that never stops would test nothing
  CHECK_THAT(full.out, Contains("early stop replayed on the histories of 3 full-length runs"));
}
