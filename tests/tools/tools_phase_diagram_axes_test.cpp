// `syncseg phase-diagram`'s grid axes beyond (f, Γ), end to end: grid.gaps gives per-H
// predictions equal to `syncseg window --H <h>`'s (unique period-1 and unique-attractor
// levels); grid.area_fractions gives runs of the rounded bead counts (bad list elements:
// tools_phase_diagram_test's bad scenes); a checkpoint of a sweep without the axes is reused whole by
// the same scene, and for the system's own H given as an axis.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_workspace.hpp"
#include "csv_table.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::data_rows;
using syncseg_test::read_all;
using syncseg_test::Workspace;

namespace {

// Small and short: the plumbing is tested, not the physics (the verdicts of such runs mean little).
const char* kTinyScene = R"(name = "axes"
[system]
beads = 64
box = 8
H = 0.5
[grid]
frequencies = [50]
amplitudes = [0.1, 0.2]
[run]
t_end = 0.2
[verdict]
relabellings = 19
tile = 2
[output]
dir = "results"
)";

using Row = syncseg_test::CsvRow;
using syncseg_test::csv_table;

// One species' intervals at one level of `syncseg window`'s windows.csv.
std::vector<std::pair<double, double>> window_intervals(const std::vector<Row>& ends, const std::string& species,
                                                        const std::string& level) {
  std::map<int, std::pair<double, double>> by_index;
  for (const auto& e : ends) {
    if (e.at("species") != species || e.at("level") != level) continue;
    auto& iv = by_index[std::stoi(e.at("interval"))];
    (e.at("end") == "low" ? iv.first : iv.second) = std::stod(e.at("gamma"));
  }
  std::vector<std::pair<double, double>> out;
  for (const auto& [k, iv] : by_index) out.push_back(iv);
  return out;
}

bool inside(const std::vector<std::pair<double, double>>& intervals, double gamma) {
  for (const auto& [low, high] : intervals)
    if (gamma > low && gamma < high) return true;
  return false;
}

// The region code phase_diagram.csv writes, from whether A and B are in PS.
std::string region_code(bool a, bool b) {
  if (a && b) return "all";
  if (a) return "only_A";
  if (b) return "only_B";
  return "none";
}

}  // namespace

TEST_CASE("phase-diagram axes: each gap's prediction is syncseg window's at that H, attractor level included",
          "[tools][cli]") {
  Workspace ws("phase_axes_gaps");
  // A coarse attractor search (seconds, not tens of them), the same in both scenes.
  const std::string attractor =
      "[attractor]\nvelocity_samples = 2\nphase_samples = 2\nprobe_step = 0.01\nresolution = 0.002\n";
  std::string scene = kTinyScene + attractor;
  scene.replace(scene.find("[grid]\n") + 7, 0, "gaps = [0.7, 0.5]\n");
  ws.write("gaps.toml", scene);
  const auto r = ws.run("phase-diagram gaps.toml -q --no-figures --jobs 2 --attractor");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto points = csv_table(ws.dir() / "results/phase_diagram.csv");
  REQUIRE(points.size() == 4);  // 2 gaps x 2 amplitudes
  const auto runs = csv_table(ws.dir() / "results/phase_diagram_runs.csv");
  REQUIRE(runs.size() == 4);
  std::set<std::string> run_gaps;
  for (const auto& run : runs) run_gaps.insert(run.at("H"));
  CHECK(run_gaps == std::set<std::string>{"0.5", "0.7"});
  // The same species and [window], [attractor] defaults in a window scene: the levels at each H.
  ws.write("w.toml", "name = \"w\"\n[drive]\nfrequency = 50\n[species.A]\nrestitution = 0.5\n[species.B]\n"
                     "restitution = 0.8\n" + attractor);
  for (const std::string h : {"0.5", "0.7"}) {
    INFO("H = " << h);
    const auto w = ws.run("window w.toml -q --csv --H " + h + " --out w" + h);
    REQUIRE(w.status == 0);
    const auto ends = csv_table(ws.dir() / ("w" + h) / "windows.csv");
    CHECK_FALSE(window_intervals(ends, "A", "attractor").empty());  // the level is there to compare
    int checked = 0;
    for (const auto& pt : points) {
      if (pt.at("H") != h) continue;
      const double gamma = std::stod(pt.at("gamma"));
      INFO("gamma = " << gamma);
      for (const std::string level : {"unique", "attractor"}) {
        const auto a = window_intervals(ends, "A", level), b = window_intervals(ends, "B", level);
        CHECK(pt.at("region_" + level) == region_code(inside(a, gamma), inside(b, gamma)));
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto* ivs : {&a, &b})
          for (const auto& [low, high] : *ivs) nearest = std::min({nearest, std::abs(gamma - low), std::abs(gamma - high)});
        // Both print the ends in full (17 digits): the distances agree to the rounding of a subtraction.
        constexpr double kPrinted = 1e-12;
        CHECK(std::stod(pt.at("boundary_distance_" + level)) == Approx(nearest).margin(kPrinted));
      }
      ++checked;
    }
    CHECK(checked == 2);
  }
  // The two gaps predict differently somewhere (else the test could not tell them apart).
  std::map<std::string, std::string> distance_by_h;
  for (const auto& pt : points)
    if (pt.at("gamma") == "0.1") distance_by_h[pt.at("H")] = pt.at("boundary_distance_unique");
  CHECK(distance_by_h.at("0.5") != distance_by_h.at("0.7"));
  CHECK_THAT(r.out, Contains("(2 gaps H)"));
  CHECK_THAT(r.out, Contains("H = 0.7:"));
}

TEST_CASE("phase-diagram axes: each area fraction's runs have its rounded bead count", "[tools][cli]") {
  Workspace ws("phase_axes_fractions");
  std::string scene = kTinyScene;
  scene.replace(scene.find("[grid]\n") + 7, 0, "area_fractions = [0.5, 0.3]\namplitudes = [0.1]\n");
  scene.replace(scene.find("amplitudes = [0.1, 0.2]\n"), 24, "");
  ws.write("phi.toml", scene);
  const auto r = ws.run("phase-diagram phi.toml -q --no-figures --jobs 2 --runs 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto runs = csv_table(ws.dir() / "results/phase_diagram_runs.csv");
  REQUIRE(runs.size() == 4);  // 2 area fractions x 2 runs
  constexpr double kBox = 8.0;
  std::set<long> beads_seen;
  for (const auto& run : runs) {
    // The run's beads, N = phi L^2 4 / pi from its own record, an integer ...
    const double beads = std::stod(run.at("area_fraction")) * kBox * kBox * 4.0 / std::numbers::pi;
    constexpr double kPrinted = 1e-9;  // 17 printed digits of phi, times ~80
    CHECK(beads == Approx(std::round(beads)).margin(kPrinted));
    beads_seen.insert(std::lround(beads));
  }
  // ... and round(phi 4 L^2 / pi) of the grid's values.
  CHECK(beads_seen == std::set<long>{std::lround(0.3 * 4 * kBox * kBox / std::numbers::pi),
                                     std::lround(0.5 * 4 * kBox * kBox / std::numbers::pi)});
  const auto points = csv_table(ws.dir() / "results/phase_diagram.csv");
  REQUIRE(points.size() == 2);
  CHECK(points[0].at("area_fraction") != points[1].at("area_fraction"));
  CHECK_THAT(r.out, Contains(fmt::format("({} beads)", std::lround(0.3 * 4 * kBox * kBox / std::numbers::pi))));
}

TEST_CASE("phase-diagram axes: a checkpoint of a sweep without the axes is reused by the same scene and by its own H "
          "as an axis",
          "[tools][cli]") {
  Workspace ws("phase_axes_resume");
  ws.write("plain.toml", kTinyScene);
  REQUIRE(ws.run("phase-diagram plain.toml -q --no-figures --jobs 2").status == 0);
  const std::string fresh = read_all(ws.dir() / "results/phase_diagram_runs.csv");
  const auto again = ws.run("phase-diagram plain.toml -q --no-figures --resume");
  INFO(again.out << again.err);
  REQUIRE(again.status == 0);
  CHECK_THAT(again.err, Contains("resumed: 2 of 2 runs"));
  CHECK(data_rows(read_all(ws.dir() / "results/phase_diagram_runs.csv")) == data_rows(fresh));
  // The system's H given as the axis names the same runs; a second gap adds runs of its own.
  std::string scene = kTinyScene;
  scene.replace(scene.find("[grid]\n") + 7, 0, "gaps = [0.5, 0.6]\n");
  ws.write("gaps.toml", scene);
  const auto grown = ws.run("phase-diagram gaps.toml -q --no-figures --resume --jobs 2");
  INFO(grown.out << grown.err);
  REQUIRE(grown.status == 0);
  CHECK_THAT(grown.err, Contains("resumed: 2 of 4 runs"));
}
