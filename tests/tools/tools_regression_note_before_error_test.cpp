// Regression (issue 16, item 5): a bad input that also triggers a note printed two lines,
// the note and then the error (simulate and phase-diagram printed their scene's notes, e.g.
// system.tc below its safe value, before the checks of --resume and gnuplot). Now the notes
// wait for every check: a bad input gives its one line.

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

// system.tc = 0 draws a note ("below 1e-05: inelastic beads ... may overlap").
const char* kNotedScene = R"(name = "noted"
[system]
tc = 0
beads = 10
[run]
t_end = 0.01
)";

void check_one_line(const Result& r, const std::string& error) {
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Contains(error));
  CHECK_THAT(r.err, !Contains("note:"));
}

}  // namespace

TEST_CASE("simulate: --resume without a checkpoint is one line, without the scene's note") {
  const Workspace ws("note_simulate_resume");
  ws.write("noted.toml", kNotedScene);
  check_one_line(ws.run("simulate noted.toml -q --resume"), "no checkpoint to resume");
}

TEST_CASE("simulate: a figure without gnuplot is one line, without the scene's note") {
  const Workspace ws("note_simulate_gnuplot");
  ws.write("noted.toml", std::string(kNotedScene) + "[observe.segregation]\nfigure = true\n");
  check_one_line(ws.run("simulate noted.toml -q", "PATH=/nonexistent"), "needs gnuplot, which is not on PATH");
}

TEST_CASE("phase-diagram: --resume without a checkpoint is one line, without the scene's note") {
  const Workspace ws("note_phase_diagram_resume");
  ws.write("noted.toml", kNotedScene);
  check_one_line(ws.run("phase-diagram noted.toml -q --resume --frequencies 50 --amplitudes 0.1"),
                 "no checkpoint to resume");
}

TEST_CASE("simulate: the note is still printed when the run goes ahead") {
  const Workspace ws("note_simulate_runs");
  ws.write("noted.toml", kNotedScene);
  const Result r = ws.run("simulate noted.toml -q");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.err, Contains("note: noted.toml:3: system.tc = 0 is below 1e-05"));
}
