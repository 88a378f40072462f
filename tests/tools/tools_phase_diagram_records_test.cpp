// What phase-diagram records of each run, end to end: the verdict's history and the time
// scales only when the scene asks for them (and then in the CSVs), the history's last
// sample giving the run's verdict, the opt-in early stop ending a run at the sample where
// the full run's history says the rule is met, with the same verdict, and the keys' checks.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_workspace.hpp"
#include "csv_table.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::data_rows;
using syncseg_test::read_all;
using syncseg_test::Workspace;

namespace {

// phase-diagram's slack on "held this long": 1e-12 of t_end (sample times are k x interval).
constexpr double kEndSnap = 1e-12;

// Small and short: the plumbing is tested, not the physics. Two points, two runs each.
const char* kScene = R"(name = "records"
[system]
beads = 100
box = 10
[grid]
frequencies = [50]
amplitudes = [0.1, 0.25]
[run]
t_end = 1.2
runs = 2
[verdict]
relabellings = 19
tile = 2
)";

using Table = std::vector<syncseg_test::CsvRow>;
const auto table = syncseg_test::csv_table;

std::string run_key(const std::map<std::string, std::string>& row) {
  return row.at("f") + "," + row.at("gamma") + "," + row.at("run");
}

}  // namespace

TEST_CASE("phase-diagram records: history and time scales only when the scene asks", "[tools][cli]") {
  Workspace ws("pd_records_plain");
  ws.write("records.toml", kScene);
  const auto r = ws.run("phase-diagram records.toml -q --no-figures --out plain");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(ws.dir() / "plain/phase_diagram_history.csv"));
  const std::string header = data_rows(read_all(ws.dir() / "plain/phase_diagram_runs.csv")).at(0);
  CHECK(header.find("tau2_A") == std::string::npos);
  CHECK(header.find(",program") != std::string::npos);
}

TEST_CASE("phase-diagram records: the history's last sample is the verdict, the time scales are measured",
          "[tools][cli]") {
  Workspace ws("pd_records_full");
  ws.write("records.toml", std::string(kScene) + "history_interval = 0.3\n[time_scales]\nfrom = 0.5\nsamples = 4\n");
  const auto r = ws.run("phase-diagram records.toml -q --no-figures --out full");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Table runs = table(ws.dir() / "full/phase_diagram_runs.csv");
  const Table history = table(ws.dir() / "full/phase_diagram_history.csv");
  REQUIRE(runs.size() == 4);
  REQUIRE(history.size() == 4 * 4);  // samples at 0.3, 0.6, 0.9, 1.2
  std::map<std::string, std::map<std::string, std::string>> last;
  for (const auto& h : history) last[run_key(h)] = h;
  for (const auto& run : runs) {
    INFO(run_key(run));
    const auto& h = last.at(run_key(run));
    CHECK(std::stod(h.at("time")) == std::stod(run.at("t_end")));
    CHECK(h.at("segregated") == run.at("segregated"));
    CHECK(std::stod(h.at("ratio")) == Approx(std::stod(run.at("ratio"))).epsilon(1e-15));
    CHECK(run.at("stopped_early") == "0");
    for (const char* s : {"A", "B"}) {
      const double tau2 = std::stod(run.at(std::string("tau2_") + s));
      const double enskog = std::stod(run.at(std::string("tau2_enskog_") + s));
      CHECK(std::isfinite(tau2));
      CHECK(tau2 > 0.0);
      // Enskog's disks against the measured bilayer: the same order (a loose check of units
      // and densities; the README gives the measured ratio).
      CHECK(enskog / tau2 > 0.2);
      CHECK(enskog / tau2 < 5.0);
      const double locked = std::stod(run.at(std::string("locked_") + s));
      CHECK(locked >= 0.0);
      CHECK(locked <= 1.0);
    }
  }
}

TEST_CASE("phase-diagram records: an early stop ends a run where its full history meets the rule", "[tools][cli]") {
  Workspace ws("pd_records_early");
  const std::string scene = std::string(kScene) + "history_interval = 0.2\n";
  ws.write("full.toml", scene);
  REQUIRE(ws.run("phase-diagram full.toml -q --no-figures --out full").status == 0);
  const double hold = 0.4;
  std::string early = scene;
  early.replace(early.find("runs = 2"), 8, "runs = 2\nearly_stop_hold = 0.4");
  ws.write("early.toml", early);
  const auto r = ws.run("phase-diagram early.toml -q --no-figures --out early");
  INFO(r.err);
  REQUIRE(r.status == 0);
  // Where the rule stops each run, from the full run's history: the first sample whose verdict
  // has held for `hold` (the samples since the last change span at least it).
  std::map<std::string, std::vector<std::pair<double, std::string>>> samples;
  for (const auto& h : table(ws.dir() / "full/phase_diagram_history.csv"))
    samples[run_key(h)].push_back({std::stod(h.at("time")), h.at("segregated")});
  int stopped = 0;
  for (const auto& run : table(ws.dir() / "early/phase_diagram_runs.csv")) {
    INFO(run_key(run));
    const auto& s = samples.at(run_key(run));
    double stop = 1.2;
    std::string verdict = s.back().second;
    std::size_t since = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (s[k].second != s[since].second) since = k;
      if (s[k].first - s[since].first >= hold - kEndSnap * 1.2) {
        stop = s[k].first;
        verdict = s[k].second;
        break;
      }
    }
    CHECK(std::stod(run.at("t_end")) == Approx(stop).margin(1e-12));
    CHECK(run.at("segregated") == verdict);
    CHECK(run.at("stopped_early") == (stop < 1.2 ? "1" : "0"));
    stopped += stop < 1.2 ? 1 : 0;
  }
  CHECK(stopped > 0);  // the hold is a third of the run: some stop
}

TEST_CASE("phase-diagram records: the history and early-stop keys are checked", "[tools][cli]") {
  Workspace ws("pd_records_bad");
  struct Case {
    std::string extra, message;
  };
  const std::vector<Case> cases = {
      {"history_interval = 0.5\n", "verdict.history_interval"},  // 1.2 / 0.5 is not whole
      {"history_interval = -1\n", "verdict.history_interval"},
  };
  for (const auto& c : cases) {
    ws.write("bad.toml", std::string(kScene) + c.extra);
    const auto r = ws.run("phase-diagram bad.toml -q --no-figures --out never");
    INFO(c.extra << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(c.message));
    CHECK_FALSE(fs::exists(ws.dir() / "never"));
  }
  std::string scene = kScene;
  scene.replace(scene.find("runs = 2"), 8, "runs = 2\nearly_stop_hold = 0.4");
  ws.write("bad.toml", scene);
  const auto r = ws.run("phase-diagram bad.toml -q --no-figures --out never");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("run.early_stop_hold") && Contains("history_interval"));
  CHECK_FALSE(fs::exists(ws.dir() / "never"));
}
