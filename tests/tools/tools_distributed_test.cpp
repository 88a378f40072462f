// `syncseg phase-diagram` beyond one process, end to end: under `mpirun -n 3` (rank 0
// coordinating, two workers) and as two shards joined by `phase-diagram merge`, the rows are
// those of one thread; merge refuses a shard of other runs, a run in two shards and a grid
// with runs in none; an MPI worker killed with SIGKILL ends the job, and --resume on threads
// ends as the uninterrupted sweep. The MPI cases are skipped (exit 77) without mpirun or in a
// build without MPI. And the jobs layer's order and shares (longest first, k/n).

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <numeric>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli_workspace.hpp"
#include "distributed_build.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/jobs/distributed.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::data_rows;
using syncseg_test::read_all;
using syncseg_test::Workspace;

namespace {

// Small and short: the plumbing is what is tested, not the verdicts.
const char* kTinyScene =
    "name = \"tiny\"\n[system]\nbeads = 60\nbox = 8\n[verdict]\nrelabellings = 19\ntile = 2\n[output]\ndir = \"results\"\n";
constexpr const char* kGrid = "--frequencies 30,60 --amplitudes 0.1,0.2 --t-end 0.5 -q --no-figures";

// mpirun as root (CI's containers) needs Open MPI's consent; --oversubscribe: 3 ranks on 2
// cores. Under the sanitizers, no leak check of the ranks: Open MPI's own allocations outlive
// MPI_Finalize (the later detect_leaks wins over the suite's).
constexpr const char* kMpirun =
    "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun "
    "--oversubscribe -n 3";

void skip_without_mpi(const char* what) {
  if (SYNCSEG_BUILT_WITH_MPI && std::system("command -v mpirun > /dev/null 2>&1") == 0) return;
  std::fprintf(stderr, "SKIPPED: %s needs mpirun and a build with SYNCSEG_MPI\n", what);
  std::exit(syncseg_test::kSkippedStatus);
}

// The two CSVs' rows (not their header lines, which name the command and the date).
void check_same_rows(const fs::path& a, const fs::path& b) {
  for (const char* name : {"phase_diagram.csv", "phase_diagram_runs.csv"}) {
    INFO(name);
    const auto rows = data_rows(read_all(a / name));
    CHECK(rows.size() > 1);
    CHECK(rows == data_rows(read_all(b / name)));
  }
}

// The pid of the child of `parent` whose environment says it is MPI rank `rank` (0 if none).
pid_t rank_pid(pid_t parent, int rank) {
  std::ifstream children("/proc/" + std::to_string(parent) + "/task/" + std::to_string(parent) + "/children");
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (pid_t child; children >> child;) {
    std::ifstream env("/proc/" + std::to_string(child) + "/environ");
    for (std::string entry; std::getline(env, entry, '\0');)
      if (entry == wanted) return child;
  }
  return 0;
}

}  // namespace

TEST_CASE("jobs: longest first orders by cost, ties by index, and k of n shares split every task once", "[tools]") {
  const std::vector<double> costs = {1, 5, 3, 5, 0.5, 2, 4};
  const auto order = syncseg::tools::longest_first(costs);
  CHECK(order == std::vector<std::size_t>{1, 3, 6, 2, 5, 0, 4});
  constexpr int kShards = 3;
  std::multiset<std::size_t> seen;
  for (int k = 1; k <= kShards; ++k) {
    const auto shard = syncseg::tools::ShardOptions::parse(std::to_string(k) + "/" + std::to_string(kShards));
    const auto mine = shard.select(costs);
    CHECK(std::is_sorted(mine.begin(), mine.end()));
    // Dealt in cost order: the first shard gets the longest task, and every shard n / k or one more.
    if (k == 1) CHECK(std::find(mine.begin(), mine.end(), order.front()) != mine.end());
    CHECK(mine.size() >= costs.size() / kShards);
    CHECK(mine.size() <= costs.size() / kShards + 1);
    seen.insert(mine.begin(), mine.end());
  }
  std::vector<std::size_t> all(costs.size());
  std::iota(all.begin(), all.end(), std::size_t(0));
  CHECK(std::vector<std::size_t>(seen.begin(), seen.end()) == all);
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/0", "-1/2", "1/2/3"})
    CHECK_THROWS_AS(syncseg::tools::ShardOptions::parse(bad), syncseg::tools::InputError);
}

TEST_CASE("phase-diagram: two shards merged write the rows of one thread", "[tools][cli]") {
  Workspace ws("dist_shards");
  ws.write("tiny.toml", kTinyScene);
  const std::string grid = kGrid;
  const auto reference = ws.run("phase-diagram tiny.toml --jobs 1 --out reference " + grid);
  INFO(reference.err);
  REQUIRE(reference.status == 0);
  for (const char* k : {"1/2", "2/2"}) {
    const auto shard = ws.run(std::string("phase-diagram tiny.toml --jobs 1 --out shards --shard ") + k + " " + grid);
    INFO(shard.out << shard.err);
    REQUIRE(shard.status == 0);
  }
  CHECK(fs::exists(ws.dir() / "shards/shard-1-of-2/shard.bin"));
  CHECK_FALSE(fs::exists(ws.dir() / "shards/phase_diagram.csv"));  // a shard writes only its runs

  const auto merged = ws.run("phase-diagram merge tiny.toml shards --out merged " + grid);
  INFO(merged.out << merged.err);
  REQUIRE(merged.status == 0);
  check_same_rows(ws.dir() / "reference", ws.dir() / "merged");

  // One shard only: the runs in none are named, nothing is written.
  const auto half = ws.run("phase-diagram merge tiny.toml shards/shard-1-of-2 --out half " + grid);
  CHECK(half.status == 2);
  CHECK_THAT(half.err, Contains("in none of the 1 shard files") && Contains("(f = "));
  CHECK_FALSE(fs::exists(ws.dir() / "half/phase_diagram.csv"));
  // A shard twice: refused, naming the run and both files.
  const auto twice =
      ws.run("phase-diagram merge tiny.toml shards shards/shard-2-of-2/shard.bin --out twice " + grid);
  CHECK(twice.status == 2);
  CHECK_THAT(twice.err, Contains("is in both") && Contains("shard-2-of-2/shard.bin"));
  CHECK_FALSE(fs::exists(ws.dir() / "twice/phase_diagram.csv"));
}

TEST_CASE("phase-diagram merge refuses a shard of another scene, naming the file and the key", "[tools][cli]") {
  Workspace ws("dist_foreign");
  ws.write("tiny.toml", kTinyScene);
  const std::string grid = kGrid;
  REQUIRE(ws.run("phase-diagram tiny.toml --out mine --shard 1/2 " + grid).status == 0);
  // The other share with another seed: runs of another scene.
  REQUIRE(ws.run("phase-diagram tiny.toml --out theirs --shard 2/2 --seed 99 " + grid).status == 0);
  const auto r = ws.run("phase-diagram merge tiny.toml mine theirs --out merged " + grid);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("theirs/shard-2-of-2/shard.bin") && Contains("system.seed"));
  CHECK_FALSE(fs::exists(ws.dir() / "merged/phase_diagram.csv"));
}

TEST_CASE("phase-diagram under mpirun with 3 ranks writes the rows of one thread", "[tools][cli]") {
  skip_without_mpi("phase-diagram under mpirun");
  Workspace ws("dist_mpi");
  ws.write("tiny.toml", kTinyScene);
  const std::string grid = kGrid;
  const auto reference = ws.run("phase-diagram tiny.toml --jobs 1 --out reference " + grid);
  REQUIRE(reference.status == 0);
  const auto mpi = ws.run("phase-diagram tiny.toml --out mpi " + grid, kMpirun);
  INFO(mpi.out << mpi.err);
  REQUIRE(mpi.status == 0);
  CHECK_THAT(mpi.out, Contains("on 2 threads"));  // the two worker ranks (rank 0 coordinates)
  check_same_rows(ws.dir() / "reference", ws.dir() / "mpi");
}

TEST_CASE("phase-diagram: an MPI worker killed with SIGKILL, then --resume on threads, ends as one thread",
          "[tools][cli]") {
  skip_without_mpi("a killed MPI rank");
  Workspace ws("dist_killed");
  ws.write("tiny.toml", kTinyScene);
  // 12 runs: the kill falls after the first results, well before the last.
  const std::string grid = "--frequencies 30,60 --amplitudes 0.1,0.2 --runs 3 --t-end 1 -q --no-figures";
  const auto reference = ws.run("phase-diagram tiny.toml --jobs 1 --out reference " + grid);
  REQUIRE(reference.status == 0);

  const fs::path checkpoint = ws.dir() / "results" / "checkpoint.bin";
  const std::string command = "cd '" + ws.dir().string() + "' && exec env " + std::string(kMpirun) + " '" +
                              SYNCSEG_PROGRAM + "' phase-diagram tiny.toml " + grid + " > mpi.out 2> mpi.err";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  constexpr auto kPatience = std::chrono::seconds(60);  // a loaded CI machine is slow
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() - t0 < kPatience)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(fs::exists(checkpoint));
  const pid_t worker = rank_pid(pid, 1);
  REQUIRE(worker > 0);
  REQUIRE(kill(worker, SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  INFO(read_all(ws.dir() / "mpi.err"));
  CHECK(!(WIFEXITED(status) && WEXITSTATUS(status) == 0));  // the job ended, not finished
  CHECK_FALSE(fs::exists(ws.dir() / "results/phase_diagram.csv"));

  const auto resumed = ws.run("phase-diagram tiny.toml --resume --jobs 2 " + grid);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.err, Contains("resumed: "));
  check_same_rows(ws.dir() / "reference", ws.dir() / "results");
}
