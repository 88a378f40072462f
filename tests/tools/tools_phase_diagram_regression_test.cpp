// The regression of simulation against the analytic prediction, through the CLI: a reduced
// bilayer (400 beads at the paper's area fraction) at f = 50, two seeds a point, at a point
// well inside both species' windows, one well outside both, and one in the gray band (only
// A in PS, B past its window's top). A change that breaks the simulator's physics (the
// layer no longer segregates where both are in PS, or segregates where neither is) or the
// windows (the points' predicted regions move) fails it.

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_workspace.hpp"
#include "csv_table.hpp"

namespace fs = std::filesystem;
using syncseg_test::Workspace;

namespace {

// Column `name` of each point, keyed by gamma (one frequency).
std::map<std::string, std::string> column(const std::vector<syncseg_test::CsvRow>& points, const std::string& name) {
  std::map<std::string, std::string> out;
  for (const auto& row : points) out[row.at("gamma")] = row.at(name);
  return out;
}

// 400 beads in 21.5 x 21.5: area fraction 0.68, the paper's; to t = 20, where the quarter
// box (784 beads) tells the two cases of Fig. 6 apart.
const char* kScene = R"(name = "regression"
[system]
beads = 400
box = 21.5
[run]
t_end = 20
[verdict]
[output]
dir = "results"
)";

}  // namespace

TEST_CASE("phase-diagram regression: at f = 50 two seeds segregate inside both windows, mix outside both, and mix in "
          "the gray band",
          "[tools][cli][long]") {
  Workspace ws("phase_regression");
  ws.write("regression.toml", kScene);
  const auto r = ws.run(
      "phase-diagram regression.toml -q --no-figures --jobs 2 --frequencies 50 --amplitudes 0.1,0.2,0.3 --runs 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto points = syncseg_test::csv_table(ws.dir() / "results/phase_diagram.csv");
  REQUIRE(points.size() == 3);
  // The prediction (no seeds in it), unique period-1 level: Γ = 0.1 inside both windows,
  // 0.3 outside both, 0.2 the gray band (B's top 0.191 < 0.2 < A's 0.233), segregated by the
  // paper's rule.
  const auto region = column(points, "region_unique");
  CHECK(region.at("0.1") == "all");
  CHECK(region.at("0.2") == "only_A");
  CHECK(region.at("0.3") == "none");
  CHECK(column(points, "paper_unique").at("0.2") == "segregated");
  // The simulation: every seed's verdict.
  const auto segregated_runs = column(points, "segregated_runs");
  CHECK(segregated_runs.at("0.1") == "2");
  CHECK(segregated_runs.at("0.3") == "0");
  // The gray band: the paper's claim fails at this size and t_end (as at 784 beads: no seed
  // of three segregates); a change that made it segregate is one of the simulator's physics.
  CHECK(segregated_runs.at("0.2") == "0");
}
