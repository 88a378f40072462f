// Regression (issue 16, item 1, the same class of fault): `simulate` with
// run.checkpoints = false removed the checkpoint it found in its folder at its end, one it
// had not written (another run's, kept to resume). Now it removes only a checkpoint of its
// own (written, or resumed from). (Fails on the old code: the kept checkpoint is gone.)

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using syncseg_test::Workspace;

TEST_CASE("regression: simulate with run.checkpoints = false leaves another run's checkpoint alone", "[tools][cli]") {
  const Workspace ws("foreign_checkpoint");
  const std::string scene = "[system]\nbeads = 20\nbox = 6\n[run]\nt_end = 0.05\n";
  ws.write("kept.toml", "name = \"kept\"\n" + scene + "keep_checkpoint = true\n");
  ws.write("quick.toml", "name = \"quick\"\n" + scene + "checkpoints = false\n");
  const auto kept = ws.run("simulate kept.toml --out o -q");
  INFO(kept.err);
  REQUIRE(kept.status == 0);
  REQUIRE(fs::exists(ws.dir() / "o" / "checkpoint.bin"));

  const auto quick = ws.run("simulate quick.toml --out o -q");
  INFO(quick.err);
  REQUIRE(quick.status == 0);
  CHECK(fs::exists(ws.dir() / "o" / "checkpoint.bin"));
  // And --resume from it still works (it is the first run's).
  const auto resumed = ws.run("simulate kept.toml --out o -q --resume");
  INFO(resumed.err);
  CHECK(resumed.status == 0);
}
