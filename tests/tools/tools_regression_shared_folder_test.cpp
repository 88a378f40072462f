// Regression (issue 16, item 1): runs that shared an output folder deleted each other's
// files: a short `simulate` that finished removed the checkpoint temporary of a long one
// still going there, which then failed ("cannot move checkpoint into place at
// o/checkpoint.bin: Success") with nothing to resume. Now one run per folder at a time: the
// short runs are refused at once (exit 2, naming the folder and the long run's pid and
// command line) and write nothing; the long run ends normally. (Fails on the old code: the
// short runs exit 0.)

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::Spawned;
using syncseg_test::Workspace;

namespace {

// A couple of seconds of run with a checkpoint every 0.05 time units (about a hundred): the
// short runs fall while it writes them.
const char* kLongScene = "name = \"long\"\n[system]\nbeads = 900\nbox = 36\nseed = 3\n"
                         "[run]\nt_end = 6\ncheckpoint_interval = 0.05\n";

}  // namespace

TEST_CASE("regression: runs into a folder another run is writing to are refused, and that run ends normally",
          "[tools][cli]") {
  const Workspace ws("shared_folder");
  ws.write("long.toml", kLongScene);
  Spawned long_run(ws.dir(), "long", {"simulate", "long.toml", "--observe", "segregation", "--no-figures", "--out", "o", "-q"});
  REQUIRE(long_run.started());
  // Live, and writing checkpoints.
  REQUIRE(long_run.wait_until([&] { return fs::exists(ws.dir() / "o" / "checkpoint.bin"); }, std::chrono::seconds(60)));

  const std::string pid = std::to_string(long_run.pid());
  for (int k = 0; k < 3; ++k) {
    const auto short_run = ws.run("simulate long.toml --t-end 0.001 --beads 20 --out o -q");
    INFO(short_run.err);
    CHECK(short_run.status == 2);
    CHECK_THAT(short_run.err, Contains("output.dir = o: the folder is in use by another syncseg run, pid " + pid));
    CHECK_THAT(short_run.err, Contains("simulate long.toml --observe segregation --no-figures --out o -q"));  // its command line
    CHECK_THAT(short_run.err, Contains("give this run another output.dir (--out)"));
    CHECK(short_run.out.empty());
  }
  // Another subcommand into the same folder likewise.
  ws.write("sweep.toml", "[system]\nbeads = 20\nbox = 6\n");
  const auto sweep = ws.run("phase-diagram sweep.toml --frequencies 50 --amplitudes 0.1 --t-end 0.01 --out o -q");
  CHECK(sweep.status == 2);
  CHECK_THAT(sweep.err, Contains("in use by another syncseg run, pid " + pid));

  INFO(long_run.err());
  REQUIRE(long_run.exit_status() == 0);
  CHECK_THAT(long_run.err(), !Contains("cannot move checkpoint"));
  for (const char* name : {"events.csv", "final.xyz", "segregation.csv"}) CHECK(fs::exists(ws.dir() / "o" / name));
  CHECK_FALSE(fs::exists(ws.dir() / "o" / "checkpoint.bin"));  // its own, removed at its end
  for (const auto& e : fs::directory_iterator(ws.dir() / "o")) CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
}
