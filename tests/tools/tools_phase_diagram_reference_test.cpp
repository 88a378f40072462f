// The committed paper-size sweep (data/reference/fig7_paper/) is what its checkpoint gives
// this build: `phase-diagram --resume --attractor` from the committed checkpoint (nothing is
// simulated; the windows and the unique-attractor level are computed afresh) writes the
// committed CSVs' rows and the committed summary. It fails when the simulator's trajectory
// revision moves on (the checkpoint is then refused: the sweep must be run again), and when a
// change of the windows or of the verdict rules changes the committed comparison.
// [long]: 18 s in Release, so the sanitizer pass leaves it out.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using syncseg_test::data_rows;
using syncseg_test::lines_of;
using syncseg_test::read_all;
using syncseg_test::Workspace;

namespace {

const fs::path kReference = fs::path(SYNCSEG_SOURCE_DIR) / "data/reference/fig7_paper";
const std::string kScene = std::string(SYNCSEG_SOURCE_DIR) + "/data/scenes/fig7_paper.toml";

// The summary's lines but those that name this run's files or time it.
std::vector<std::string> summary_lines(const std::string& text) {
  std::vector<std::string> out;
  for (const auto& line : lines_of(text))
    if (line.rfind("wrote ", 0) != 0 && line.find("checkpoint kept:") == std::string::npos &&
        line.find("prediction:") == std::string::npos)
      out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("the committed paper-size sweep is what its checkpoint gives this build", "[long]") {
  if (!syncseg_test::have_gnuplot()) std::exit(syncseg_test::kSkippedStatus);  // its scene draws the figure
  const Workspace ws("fig7_paper_reference");
  fs::create_directories(ws.dir() / "out");
  fs::copy_file(kReference / "checkpoint.bin", ws.dir() / "out/checkpoint.bin");
  const auto r = ws.run("phase-diagram '" + kScene + "' --out out --resume --attractor -q");
  INFO(r.err);
  INFO("if the checkpoint is refused, the simulator's trajectory revision has moved on: run the sweep again "
       "(README, \"Fig. 7 at the paper's scale\") and commit its outputs");
  REQUIRE(r.status == 0);
  for (const char* name : {"phase_diagram.csv", "phase_diagram_runs.csv", "phase_diagram_history.csv"}) {
    INFO(name);
    const auto ours = data_rows(read_all(ws.dir() / "out" / name));
    const auto committed = data_rows(read_all(kReference / name));
    REQUIRE(ours.size() == committed.size());
    for (std::size_t k = 0; k < ours.size(); ++k) {
      INFO("row " << k);
      CHECK(ours[k] == committed[k]);
    }
  }
  CHECK(summary_lines(r.out) == summary_lines(read_all(kReference / "summary.txt")));
}
