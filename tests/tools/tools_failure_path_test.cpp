// The failure path of `syncseg simulate` and `syncseg phase-diagram`, end to end: a run
// that fails (an invariant check mid-run, or gnuplot at the end) exits 1 with one line
// saying why, writes no output and leaves no temporary, and keeps its last checkpoint,
// which --resume takes up: to the same failure, or (gnuplot left out) to the outputs an
// uninterrupted run writes, rough beads included.
//
// The mid-run failure is a natural one (README, known limits): inelastic beads pressed on
// one another with tc = 0 overlap by 1e-8-1e-6, beyond the invariant checks' 1e-9.

#include <catch2/catch.hpp>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::lines_of;
using syncseg_test::read_all;
using syncseg_test::Result;
using syncseg_test::Workspace;
using syncseg_test::without_run_lines;

namespace {

// Species A with ε = 0 against the plates and A, and no TC: pressed contacts overlap.
const char* kPressedBeads = R"([system]
beads = 40
box = 8
tc = 0
[species.A]
restitution = 0
[species.B]
restitution = 0.8
[pairs]
AA = 0
AB = 0
BB = 0.8
[output]
dir = "results"
)";

// Riding the bottom plate (Γω² < g): t = 0.01 is the first invariant check, and the
// checkpoint of t = 0.005 comes before it.
const std::string kPressedSimulate = std::string(kPressedBeads) + R"([drive]
amplitude = 0.005
[run]
t_end = 0.1
checkpoint_interval = 0.005
invariant_checks = 0.01
)";

// A sweep of the same beads: at f = 50, Γ = 0.2 run 1 (seed 1) passes its checks and run 2
// (seed 2) fails one (measured 2026-12-18).
const std::string kPressedSweep = std::string(kPressedBeads) + R"([run]
t_end = 0.1
[verdict]
tile = 2
relabellings = 19
)";
constexpr const char* kPressedGrid = "--frequencies 50 --amplitudes 0.2 --runs 2 --jobs 1";

// Rough beads, two runs, every observer with its figure: the figures fail with the
// gnuplot below, after both runs.
const char* kRoughSimulate = R"(name = "rough"
[output]
dir = "results"
[run]
t_end = 0.5
runs = 2
checkpoint_interval = 0.1
[system]
beads = 100
box = 12
roughness = 1.0
seed = 5
[observe.segregation]
relabellings = 19
interval = 0.05
[observe.plate_phases]
bins = 36
[observe.collision_angles]
bins = 18
[observe.snapshots]
times = [0, 0.25, 0.5]
)";

// A small sweep with its figure (t_end by flag, below).
const char* kTinySweep = R"([verdict]
tile = 2
relabellings = 19
[system]
beads = 64
box = 8
[observe.figure]
[output]
dir = "results"
)";

// A gnuplot on PATH that fails; returns the PATH setting to run with.
std::string failing_gnuplot(const Workspace& ws) {
  fs::create_directories(ws.dir() / "bin");
  const fs::path fake = ws.write("bin/gnuplot", "#!/bin/sh\necho 'fake gnuplot: no' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  return "PATH=\"" + (ws.dir() / "bin").string() + ":$PATH\"";
}

// Every name in a folder, hidden ones included (temporaries, the outputs' manifest).
std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// The lines of stderr that are not notes (the scene's notes come before the run).
std::vector<std::string> error_lines(const Result& r) {
  std::vector<std::string> out;
  for (const auto& line : lines_of(r.err))
    if (line.rfind("note: ", 0) != 0 && line.rfind("resumed: ", 0) != 0) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("failure path: simulate failing an invariant check mid-run exits 1, writes nothing, keeps its checkpoint",
          "[tools][cli]") {
  const Workspace ws("failure_simulate_invariants");
  ws.write("pressed.toml", kPressedSimulate);
  const Result r = ws.run("simulate pressed.toml -q --no-figures");
  INFO(r.err);
  CHECK(r.status == 1);
  const auto errors = error_lines(r);
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], StartsWith("syncseg simulate: run failed: invariant check failed in run 1 at t = 0.01 "
                                   "(tolerance 1e-09): INVARIANTS VIOLATED: "));
  CHECK(r.out.empty());
  // The checkpoint alone: no output, no manifest of outputs, no temporary.
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});

  // It resumes (the state of t = 0.005 loads) and, bit for bit the same run, fails alike.
  const Result again = ws.run("simulate pressed.toml -q --no-figures --resume");
  INFO(again.err);
  CHECK(again.status == 1);
  CHECK(error_lines(again) == errors);
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});
}

TEST_CASE("failure path: simulate whose figures fail exits 1 with no output, --resume ends as the uninterrupted run",
          "[tools][cli]") {
  const Workspace reference("failure_simulate_reference");
  reference.write("rough.toml", kRoughSimulate);
  const Result ref = reference.run("simulate rough.toml -q --no-figures");
  INFO(ref.err);
  REQUIRE(ref.status == 0);

  const Workspace ws("failure_simulate_gnuplot");
  ws.write("rough.toml", kRoughSimulate);
  const Result failed = ws.run("simulate rough.toml -q", failing_gnuplot(ws));
  INFO(failed.err);
  CHECK(failed.status == 1);
  const auto errors = error_lines(failed);
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], StartsWith("syncseg simulate: run failed: gnuplot failed"));
  CHECK_THAT(errors[0], Contains("fake gnuplot: no"));
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});

  // The kept checkpoint (run 2, t = 0.4) goes on to the uninterrupted run's outputs.
  const Result resumed = ws.run("simulate rough.toml -q --no-figures --resume");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.out, Contains("since the resume"));
  CHECK_THAT(resumed.out, Contains("2 runs (seed 5..6)"));
  const auto written = names_in(ws.dir() / "results");
  CHECK(written == names_in(reference.dir() / "results"));
  CHECK(written.count("checkpoint.bin") == 0);
  for (const auto& name : written) {
    if (name[0] == '.') continue;  // the manifest
    INFO(name);
    const std::string a = without_run_lines(read_all(reference.dir() / "results" / name));
    CHECK(a.size() > 100);
    CHECK(a == without_run_lines(read_all(ws.dir() / "results" / name)));
  }
}

TEST_CASE("failure path: phase-diagram failing an invariant check exits 1, writes nothing, keeps the finished runs",
          "[tools][cli]") {
#ifndef NDEBUG
  // Debug builds (the sanitizer run) check overlaps inside edmd every 2^16 events at 1e-7
  // and stop with a logic error: there these pressed beads fail in run 1, before the
  // tools' own check this case is about. Shown as skipped, not passed.
  std::fprintf(stderr, "SKIPPED: the tools' invariant failure path is reached in release builds only\n");
  std::exit(syncseg_test::kSkippedStatus);
#endif
  const Workspace ws("failure_sweep_invariants");
  ws.write("pressed.toml", kPressedSweep);
  const Result r = ws.run(std::string("phase-diagram pressed.toml -q --no-figures ") + kPressedGrid);
  INFO(r.err);
  CHECK(r.status == 1);
  const auto errors = error_lines(r);
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], StartsWith("syncseg phase-diagram: run failed: invariant check failed at f = 50, Γ = 0.2, "
                                   "run 2 (seed 2), t = "));
  CHECK(r.out.empty());
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});

  // The checkpoint holds run 1, which --resume reuses; run 2 fails again.
  const Result again = ws.run(std::string("phase-diagram pressed.toml -q --no-figures --resume ") + kPressedGrid);
  INFO(again.err);
  CHECK(again.status == 1);
  CHECK_THAT(again.err, Contains("resumed: 1 of 2 runs"));
  CHECK(error_lines(again) == errors);
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});
}

TEST_CASE("failure path: phase-diagram whose figure fails exits 1 with no output, --resume writes a fresh sweep's",
          "[tools][cli]") {
  constexpr const char* kGrid = "--frequencies 50 --amplitudes 0.1,0.25 --jobs 1 --t-end 0.3";
  const Workspace fresh("failure_sweep_reference");
  fresh.write("tiny.toml", kTinySweep);
  const Result reference = fresh.run(std::string("phase-diagram tiny.toml -q --no-figures ") + kGrid);
  INFO(reference.err);
  REQUIRE(reference.status == 0);

  const Workspace ws("failure_sweep_gnuplot");
  ws.write("tiny.toml", kTinySweep);

  const Result failed = ws.run(std::string("phase-diagram tiny.toml -q ") + kGrid, failing_gnuplot(ws));
  INFO(failed.err);
  CHECK(failed.status == 1);
  const auto errors = error_lines(failed);
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0], StartsWith("syncseg phase-diagram: run failed: gnuplot failed"));
  CHECK(names_in(ws.dir() / "results") == std::set<std::string>{"checkpoint.bin"});

  const Result resumed = ws.run(std::string("phase-diagram tiny.toml -q --no-figures --resume ") + kGrid);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.err, Contains("resumed: 2 of 2 runs"));
  for (const char* name : {"phase_diagram.csv", "phase_diagram_runs.csv"}) {
    INFO(name);
    const std::string a = without_run_lines(read_all(fresh.dir() / "results" / name));
    CHECK(a.size() > 100);
    CHECK(a == without_run_lines(read_all(ws.dir() / "results" / name)));
  }
}
