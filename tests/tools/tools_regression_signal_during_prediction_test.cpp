// Regression (issue 16, item 4): `phase-diagram` computes its predicted regions (a window
// search per species at every shading frequency) before any run; with a large shading grid
// (observe.figure.frequencies = 10000, its allowed maximum) that takes minutes, and a
// SIGTERM there was only recorded: the program went on predicting and stopped when the
// runs began. Now the prediction stops at its next window search: one line, exit 75.
// (Fails on the old code: no line saying so within kPatience.)

#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::Spawned;
using syncseg_test::Workspace;

namespace {

// Far more than one window search (tens of ms) even on a loaded CI machine, far less than
// the whole prediction (10000 frequencies x 2 species: minutes).
constexpr auto kPatience = std::chrono::seconds(60);

const char* kScene = "name = \"sweep\"\n[system]\nbeads = 64\nbox = 8\n[grid]\nfrequencies = [50]\n"
                     "amplitudes = [0.1]\n[observe.figure]\nfrequencies = 10000\n[output]\ndir = \"results\"\n";

}  // namespace

TEST_CASE("regression: SIGTERM while phase-diagram predicts its regions stops it there with exit 75", "[tools][cli]") {
  syncseg_test::skip_without_gnuplot("a phase-diagram figure");
  const Workspace ws("signal_prediction");
  ws.write("sweep.toml", kScene);
  Spawned run(ws.dir(), "sweep", {"phase-diagram", "sweep.toml", "-q"});
  // Its handlers are in place once it holds its folder; the prediction comes next.
  REQUIRE(run.wait_until([&] { return fs::exists(ws.dir() / "results" / ".syncseg-lock"); }, kPatience));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  run.signal(SIGTERM);
  const bool said = run.wait_until(
      [&] { return run.err().find("interrupted by SIGTERM while predicting the regions") != std::string::npos; },
      kPatience);
  INFO(run.err());
  REQUIRE(said);
  CHECK(run.exit_status() == 75);
  CHECK_THAT(run.err(), Contains("before any run: nothing was run or written"));
  CHECK_FALSE(fs::exists(ws.dir() / "results" / "phase_diagram.csv"));
}
