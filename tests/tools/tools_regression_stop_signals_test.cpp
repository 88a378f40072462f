// Regression (issue 16, item 4): SIGTERM, SIGINT and SIGHUP ended `simulate` and
// `phase-diagram` at once, with no word and no checkpoint (a batch scheduler's SIGTERM
// before its time limit lost the run). Now the first such signal stops the run at its next
// event-budget pause or chunk end: a checkpoint of the state reached, one line on stderr,
// no outputs, exit 75; `--resume` then ends bit for bit as the uninterrupted run. A second
// signal ends the process at once. (Fails on the old code: the process dies by the signal,
// with no checkpoint before the first periodic one.)

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_workspace.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::read_all;
using syncseg_test::Spawned;
using syncseg_test::Workspace;
using syncseg_test::data_rows;
using syncseg_test::without_run_lines;

namespace {

// A slow CI machine may take this long to reach the point a test waits for.
constexpr auto kPatience = std::chrono::seconds(120);

// About a second of run, with a checkpoint every 0.3 time units (t_end / 20). Every
// observer (--observe, with --no-figures) has its state in the checkpoints.
const char* kRunScene = "name = \"run\"\n[system]\nbeads = 900\nbox = 36\nseed = 5\n"
                        "[run]\nt_end = 6\n[output]\ndir = \"results\"\n";
const std::vector<std::string> kRunArgs = {"simulate", "run.toml", "--no-figures", "--observe",
                                           "snapshots,collision_angles,plate_phases,segregation"};
// The same with no periodic checkpoint before the end (the interval is t_end).
const char* kNoCheckpointScene = "name = \"run\"\n[system]\nbeads = 900\nbox = 36\nseed = 5\n"
                                 "[run]\nt_end = 6\ncheckpoint_interval = 6\n[output]\ndir = \"results\"\n";

// 64 beads, six runs of about a fifth of a second each on one thread.
const char* kSweepScene = "name = \"sweep\"\n[system]\nbeads = 64\nbox = 8\n[verdict]\nrelabellings = 19\ntile = 2\n"
                          "[output]\ndir = \"results\"\n";

// `simulate` of `scene` started in `ws`, and under way: `ready` (a file in its folder)
// has appeared.
std::unique_ptr<Spawned> simulate_until(const Workspace& ws, const char* scene, const char* ready) {
  ws.write("run.toml", scene);
  auto run = std::make_unique<Spawned>(ws.dir(), "run", kRunArgs);
  REQUIRE(run->wait_until([&] { return fs::exists(ws.dir() / "results" / ready); }, kPatience));
  return run;
}

// `--resume` in `ws` ends with the outputs of the uninterrupted run in `reference`: the same
// text, so the same doubles, bit for bit.
void resume_as(const Workspace& ws, const Workspace& reference) {
  const auto resumed = ws.run(syncseg::tools::join(kRunArgs, " ") + " -q --resume");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  for (const char* name : {"final.xyz", "snapshots.xyz", "events.csv", "collision_angles.csv", "plate_phases.csv",
                           "segregation.csv", "segregation_runs.csv", "mobility.csv"}) {
    INFO(name);
    const std::string a = without_run_lines(read_all(reference.dir() / "results" / name));
    CHECK(a.size() > 100);
    CHECK(a == without_run_lines(read_all(ws.dir() / "results" / name)));
  }
}

bool no_outputs(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "checkpoint.bin") return false;
  return true;
}

}  // namespace

TEST_CASE("regression: SIGTERM stops simulate with a checkpoint and exit 75, and --resume ends bit for bit",
          "[tools][cli]") {
  const Workspace reference("signal_reference");
  reference.write("run.toml", kRunScene);
  const auto ref = reference.run(syncseg::tools::join(kRunArgs, " ") + " -q");
  INFO(ref.err);
  REQUIRE(ref.status == 0);

  const Workspace ws("signal_simulate");
  // Signalled between two checkpoints (the first is written, the second not yet): the state
  // is saved as it is, mid-chunk, and the resumed run must go on exactly from there.
  const auto under_way = simulate_until(ws, kRunScene, "checkpoint.bin");
  Spawned& run = *under_way;
  run.signal(SIGTERM);
  INFO(run.err());
  REQUIRE(run.exit_status() == 75);
  CHECK_THAT(run.err(), Contains("syncseg simulate: interrupted by SIGTERM in run 1 of 1 at t = "));
  CHECK_THAT(run.err(), Contains(": checkpoint written to results/checkpoint.bin; resume with --resume\n"));
  REQUIRE(fs::exists(ws.dir() / "results" / "checkpoint.bin"));
  CHECK(no_outputs(ws.dir() / "results"));  // nor a lock or a temporary left

  resume_as(ws, reference);
}

TEST_CASE("regression: SIGINT and SIGHUP stop simulate like SIGTERM, also before its first checkpoint", "[tools][cli]") {
  const Workspace reference("signal_no_checkpoint_reference");
  reference.write("run.toml", kNoCheckpointScene);
  const auto ref = reference.run(syncseg::tools::join(kRunArgs, " ") + " -q");
  INFO(ref.err);
  REQUIRE(ref.status == 0);
  for (const auto& [signal, name] : {std::pair{SIGINT, "SIGINT"}, std::pair{SIGHUP, "SIGHUP"}}) {
    const Workspace ws(std::string("signal_") + name);
    // As soon as it holds its folder (its signal handlers are in place by then).
    const auto under_way = simulate_until(ws, kNoCheckpointScene, ".syncseg-lock");
    Spawned& run = *under_way;
    run.signal(signal);
    INFO(run.err());
    CHECK(run.exit_status() == 75);
    CHECK_THAT(run.err(), Contains(std::string("interrupted by ") + name));
    REQUIRE(fs::exists(ws.dir() / "results" / "checkpoint.bin"));
    resume_as(ws, reference);
  }
}

TEST_CASE("regression: a second signal ends simulate at once", "[tools][cli]") {
  const Workspace ws("signal_twice");
  const auto under_way = simulate_until(ws, kRunScene, ".syncseg-lock");
  Spawned& run = *under_way;
  // Two different signals (one signal sent twice may merge into one while pending).
  run.signal(SIGTERM);
  run.signal(SIGINT);
  const int status = run.wait();
  INFO(run.err());
  REQUIRE(WIFSIGNALED(status));
  CHECK((WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT));
}

TEST_CASE("regression: SIGTERM stops phase-diagram with a checkpoint and exit 75, and --resume ends as the whole sweep",
          "[tools][cli]") {
  const std::string grid = "--frequencies 50,70 --amplitudes 0.1,0.2,0.25 --t-end 1 --jobs 1 --no-figures";
  const Workspace ws("signal_sweep");
  ws.write("sweep.toml", kSweepScene);
  const auto reference = ws.run("phase-diagram sweep.toml -q --out reference " + grid);
  INFO(reference.err);
  REQUIRE(reference.status == 0);

  std::vector<std::string> args = {"phase-diagram", "sweep.toml", "-q"};
  for (const auto& a : syncseg::tools::split(grid, ' ')) args.push_back(a);
  Spawned sweep(ws.dir(), "sweep", args);
  // The checkpoint is first written as the first run finishes: then five are still to do.
  REQUIRE(sweep.wait_until([&] { return fs::exists(ws.dir() / "results" / "checkpoint.bin"); }, kPatience));
  sweep.signal(SIGTERM);
  INFO(sweep.err());
  REQUIRE(sweep.exit_status() == 75);
  CHECK_THAT(sweep.err(), Contains("syncseg phase-diagram: interrupted by SIGTERM: checkpoint written to "
                                   "results/checkpoint.bin; "));
  CHECK_THAT(sweep.err(), Contains("resume with --resume"));
  CHECK(no_outputs(ws.dir() / "results"));

  const auto resumed = ws.run("phase-diagram sweep.toml -q --resume " + grid);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  for (const char* name : {"phase_diagram.csv", "phase_diagram_runs.csv"}) {
    INFO(name);
    CHECK(data_rows(read_all(ws.dir() / "reference" / name)) == data_rows(read_all(ws.dir() / "results" / name)));
  }
}
