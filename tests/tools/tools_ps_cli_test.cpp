// End to end: the ps_analysis subcommands (window, orbit, windows-map, fig3, bench ps) of
// the built `syncseg` program on tiny scenes: exit 0 with the outputs in place and CSV
// headers in the project's format, `--json` documents that parse, with the numbers of
// ps::find_windows itself; exit 2 with a one-line message and nothing written for bad
// input; a range without a window is a message, not an error. The window digits the
// outputs are checked for are regression pins, each paired with the precise reference.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include <fmt/core.h>

#include "cli_workspace.hpp"
#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/io/json.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg::tools::Json;
using syncseg::tools::parse_json;
using syncseg_test::read_all;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

std::string scene_path(const std::string& name) { return std::string(SYNCSEG_SOURCE_DIR) + "/data/scenes/" + name; }

// The number at a path of object keys ("species" indices are given as numbers in the path).
double number_at(const Json& root, std::initializer_list<std::string> path) {
  const Json* j = &root;
  for (const auto& key : path) {
    if (j->is_array()) {
      j = &j->at(std::stoul(key));
    } else {
      if (!j->contains(key)) FAIL("missing key " << key);
      j = &j->at(key);
    }
  }
  REQUIRE(j->is_number());
  return j->get<double>();
}

std::size_t data_rows(const std::string& csv) {
  std::istringstream lines(csv);
  std::size_t n = 0;
  for (std::string line; std::getline(lines, line);) n += (!line.empty() && line[0] != '#') ? 1 : 0;
  return n > 0 ? n - 1 : 0;  // minus the column row
}

// Regression pins: the paper's windows (H = 0.5, f = 50, g = 980; species A ε = 0.5, B
// ε = 0.8) as the program prints them, pinned from the program's output on 2026-12-13
// (the unique windows to 7 decimals on 2026-12-14, which tools_phase_diagram_test chooses its
// points by: its kPinnedUniqueA, kPinnedUniqueB). The independent check is the
// test "the pinned window digits are the precise reference's to the printed digits"
// below: each end solved as its boundary condition in 50 digits (ps::precise_window_end)
// and printed the same way.
constexpr const char* kPinnedStableA = "0.0524713680063 < Γ < 0.246885516758";  // window: %.12g
constexpr const char* kPinnedUniqueA = "0.0524713680063 < Γ < 0.23286796419";   // (%.12g drops a final 0)
constexpr const char* kPinnedStableLowA10 = "0.05247136800";                    // windows.csv, 10 digits of 17
constexpr const char* kPinnedStableLowA11 = "0.052471368006";                   // windows_map.csv, 11 digits
constexpr const char* kPinnedUniqueA6 = "0.0524714 < Γ < 0.232868";             // fig3: %g
constexpr const char* kPinnedUniqueA7 = "0.0524714-0.2328680";                  // %.7f, as in the phase-
constexpr const char* kPinnedUniqueB7 = "0.0178126-0.1912602";                  // diagram test's comment

const char* kTinyWindowScene = R"(name = "tinywin"
[species.A]
restitution = 0.5
[species.B]
restitution = 0.8
[attractor]
velocity_samples = 2
phase_samples = 2
probe_step = 0.1
resolution = 0.05
min_transient_periods = 50
max_transient_periods = 300
[output]
dir = "results"
csv = true
)";

}  // namespace

// ---- window --------------------------------------------------------------------------

TEST_CASE("window: a tiny scene reports the three levels and writes the CSV of the window ends") {
  const Workspace ws("ps_window");
  ws.write("tiny.toml", kTinyWindowScene);
  const Result r = ws.run("window tiny.toml -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("species A (ε = 0.5)"));
  CHECK_THAT(r.out, Contains("species B (ε = 0.8)"));
  CHECK_THAT(r.out, Contains(std::string("stable             ") + kPinnedStableA));
  CHECK_THAT(r.out, Contains(std::string("unique period-1    ") + kPinnedUniqueA));
  CHECK_THAT(r.out, Contains("unique attractor"));
  CHECK_THAT(r.out, Contains("(± 0.05: bisected basin check)"));
  CHECK_THAT(r.out, Contains("closed forms (the g = 0 limit"));
  CHECK_THAT(r.out, Contains("fold (lambda -> +1, two orbits merge)"));
  CHECK_THAT(r.out, Contains("period doubling (lambda -> -1)"));
  CHECK_THAT(r.out, Contains("achieved error:"));
  CHECK_THAT(r.out, Contains("wrote results/windows.csv"));
  const std::string csv = read_all(ws.dir() / "results" / "windows.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("# command = syncseg window tiny.toml -q\n"));
  CHECK_THAT(csv, Contains("# species.B.restitution = 0.8\n"));
  CHECK_THAT(csv, Contains("\nspecies,restitution,level,interval,end,gamma,error,kind,gamma_omega2_over_g,phi1,phi2,V,"
                           "V_top,T1,T2,lambda1_re,lambda1_im,lambda2_re,lambda2_im,max_modulus,condition1,condition2,"
                           "recovery_time\n"));
  CHECK_THAT(csv, Contains(std::string("\nA,0.5,stable,0,low,") + kPinnedStableLowA10));
  CHECK_THAT(csv, Contains("\nA,0.5,closed_form,0,high,"));
  for (const auto& e : fs::directory_iterator(ws.dir() / "results")) CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
}

TEST_CASE("window --json parses and carries ps::find_windows' own numbers") {
  const Workspace ws("ps_window_json");
  const Result r = ws.run("window --eps 0.5 --no-attractor --json -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Json doc = parse_json(r.out);
  REQUIRE(doc.contains("species"));
  REQUIRE(doc.at("species").size() == 1);
  const Json& a = doc.at("species").front();
  CHECK(a.at("name").get<std::string>() == "A");
  CHECK(a.at("window_found").get<bool>());
  CHECK_FALSE(a.at("attractor").at("enabled").get<bool>());

  const auto direct = syncseg::ps::find_windows(syncseg::ps::OrbitParams{});
  REQUIRE(direct.stable);
  CHECK(number_at(a, {"stable", "low", "gamma"}) == direct.stable->low.gamma);
  CHECK(number_at(a, {"stable", "high", "gamma"}) == direct.stable->high.gamma);
  CHECK(number_at(a, {"stable", "high", "error"}) == direct.stable->high.error);
  REQUIRE(a.at("unique").size() == direct.unique.size());
  for (std::size_t k = 0; k < direct.unique.size(); ++k) {
    const std::string i = std::to_string(k);
    CHECK(number_at(a, {"unique", i, "low", "gamma"}) == direct.unique[k].low.gamma);
    CHECK(number_at(a, {"unique", i, "high", "gamma"}) == direct.unique[k].high.gamma);
  }
  CHECK(number_at(a, {"max_error"}) == direct.max_error);
  CHECK(a.at("stable").at("low").at("kind").get<std::string>() == "fold");
  CHECK(a.at("stable").at("high").at("kind").get<std::string>() == "period_doubling");
  CHECK(a.at("unique").back().at("high").at("orbit_branch").get<std::string>() == "other");
  // Every number a script needs is a finite number (JSON has no NaN: a non-finite one would be null).
  for (const char* end : {"low", "high"}) {
    CHECK(std::isfinite(number_at(a, {"stable", end, "orbit", "phi1"})));
    CHECK(std::isfinite(number_at(a, {"stable", end, "orbit", "V_top"})));
    CHECK(std::isfinite(number_at(a, {"stable", end, "orbit", "T2"})));
    CHECK(std::isfinite(number_at(a, {"stable", end, "multipliers", "max_modulus"})));
    CHECK(std::isfinite(number_at(a, {"stable", end, "multipliers", "condition", "0"})));
    CHECK(std::isfinite(number_at(a, {"stable", end, "gamma_omega2_over_g"})));
  }
  CHECK(number_at(a, {"closed_form", "gamma_min"}) > 0.05);
  CHECK(std::abs(number_at(a, {"closed_form", "relative_difference", "gamma_min_vs_stable_low"})) < 0.05);
  CHECK(number_at(a, {"error"}) < 1e-14);
}

// At f = 30, B's primary orbit loses stability in a period doubling at Γ = 0.0574 and its
// family is stable again from 0.0775 to 0.204, where the paper-size sweep finds B locked (97 %
// of its impacts period-1 returns at Γ = 0.1). The window lists that piece; `orbit`, which
// solves the orbit equations at one Γ and takes the stability from the multipliers there,
// confirms each end from either side.
TEST_CASE("window lists the stable pieces beyond the primary one and orbit confirms each end") {
  const Workspace ws("ps_window_other_pieces");
  const Result r = ws.run("window --eps 0.8 -f 30 --no-attractor -q");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto at = r.out.find("other stable ");
  REQUIRE(at != std::string::npos);
  std::istringstream line(r.out.substr(at + std::string("other stable ").size()));
  double low = 0.0, high = 0.0;
  std::string less, gamma, less2;
  line >> low >> less >> gamma >> less2 >> high;
  REQUIRE(less == "<");
  CHECK(low == Approx(0.0775).margin(5e-4));   // the orbit scan's 5e-4 grid
  CHECK(high == Approx(0.2044).margin(5e-4));
  constexpr double kStep = 1e-3;  // either side of an end, well beyond its 1e-15 error
  const auto stable_count = [&](double g) {
    const Result o = ws.run("orbit --eps 0.8 -f 30 --gamma " + fmt::format("{:.6f}", g));
    REQUIRE(o.status == 0);
    return o.out.find("1 stable and admissible") != std::string::npos ? 1
           : o.out.find("0 stable and admissible") != std::string::npos ? 0 : -1;
  };
  CHECK(stable_count(low - kStep) == 0);
  CHECK(stable_count(low + kStep) == 1);
  CHECK(stable_count(0.5 * (low + high)) == 1);
  CHECK(stable_count(high - kStep) == 1);
  CHECK(stable_count(high + kStep) == 0);
}

TEST_CASE("window: a range without a window is a message and exit 0") {
  const Workspace ws("ps_window_none");
  const Result r = ws.run("window --eps 0.5 --gamma-range 0.001,0.04 -q");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("no PS window in 0.001 <= Γ <= 0.04"));
  const Result j = ws.run("window --eps 0.5 --gamma-range 0.001,0.04 -q --json");
  REQUIRE(j.status == 0);
  const Json doc = parse_json(j.out);
  const Json& a = doc.at("species").front();
  CHECK_FALSE(a.at("window_found").get<bool>());
  CHECK(a.at("stable").is_null());
}

TEST_CASE("window: bad input exits 2 with one line and writes nothing") {
  const Workspace ws("ps_window_bad");
  ws.write("typo.toml", "name = \"typo\"\n[window]\ngama_low = 0.01\n[output]\ncsv = true\n");
  const Result typo = ws.run("window typo.toml");
  CHECK(typo.status == 2);
  CHECK_THAT(typo.err, StartsWith("typo.toml:3: unknown key 'window.gama_low' (did you mean 'window.gamma_low'?)"));
  CHECK(std::count(typo.err.begin(), typo.err.end(), '\n') == 1);

  ws.write("eps1.toml", "[species.A]\nrestitution = 1.0\n[output]\ncsv = true\n");
  const Result eps_scene = ws.run("window eps1.toml");
  CHECK(eps_scene.status == 2);
  CHECK(eps_scene.err == "eps1.toml:2: key 'species.A.restitution' = 1 is out of range: allowed [0, 0.99999999999]\n");

  const Result eps_flag = ws.run("window --eps 1");
  CHECK(eps_flag.status == 2);
  CHECK_THAT(eps_flag.err, StartsWith("--eps: key 'species.A.restitution' = 1 is out of range: allowed [0, 0.99999999999]"));

  const Result room = ws.run("window --H -1");
  CHECK(room.status == 2);
  CHECK_THAT(room.err, StartsWith("--H: key 'gap.H' = -1 is out of range: allowed > 0"));

  const Result range = ws.run("window --gamma-range 0.5,0.1");
  CHECK(range.status == 2);
  CHECK_THAT(range.err, StartsWith("--gamma-range: key 'window.gamma_high' = 0.1 is out of range: allowed > "
                                   "window.gamma_low"));

  const Result count = ws.run("window " + scene_path("paper.toml") + " --eps 0.5");
  CHECK(count.status == 2);
  CHECK_THAT(count.err, StartsWith("--eps: 1 value for the scene's 2 species (A, B)"));

  const Result both = ws.run("window --attractor --no-attractor");
  CHECK(both.status == 2);
  CHECK_THAT(both.err, Contains("--attractor: At Most 1 required but received 2"));

  // A resolution double precision cannot resolve ran for ever (regression_attractor_resolution).
  ws.write("fine.toml", "[attractor]\nresolution = 1e-17\n");
  const Result fine = ws.run("window fine.toml");
  CHECK(fine.status == 2);
  CHECK(fine.err == "fine.toml:2: key 'attractor.resolution' = 1e-17 is out of range: allowed >= "
                    "2.220446049250313e-16 (one ulp of window.gamma_high = 1: finer is not resolved in double "
                    "precision)\n");

  const Result one = ws.run("window --eps 0.5 --H 0.5 --f 50 --g 980 --out x --csv --gamma-range 1");
  CHECK(one.status == 2);
  CHECK_THAT(one.err, StartsWith("--gamma-range: expected two numbers LOW,HIGH, got 1"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
  CHECK_FALSE(fs::exists(ws.dir() / "x"));
}

// ---- orbit ---------------------------------------------------------------------------

TEST_CASE("orbit: every period-1 orbit at one Gamma, as text and as JSON") {
  const Workspace ws("ps_orbit");
  const Result text = ws.run("orbit " + scene_path("orbit.toml"));
  INFO(text.err);
  REQUIRE(text.status == 0);
  CHECK_THAT(text.out, Contains("species A (ε = 0.5): 2 solutions of the orbit equations, 2 admissible, 1 stable"));
  CHECK_THAT(text.out, Contains("after GSL's multiroot polish"));
  CHECK_THAT(text.out, Contains("τ1 = "));
  // Infinite values are said in words: the unstable orbit's τ1 and a monotone gap.
  CHECK_THAT(text.out, Contains("τ1 = none (|λ|max >= 1: a perturbation does not decay)"));
  CHECK_THAT(text.out, Contains("clearance unbounded (no interior minimum of either gap)"));
  CHECK_THAT(text.out, !Contains(" inf"));

  const Result r = ws.run("orbit --gamma 0.1 --eps 0.5,0.8 --json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Json doc = parse_json(r.out);
  CHECK(number_at(doc, {"parameters", "gamma"}) == 0.1);
  REQUIRE(doc.at("species").size() == 2);
  for (const auto& s : doc.at("species")) {
    CHECK(s.at("stable").get<double>() == 1);
    for (const auto& o : s.at("orbits")) {
      CHECK(o.at("admissible").is_boolean());
      CHECK(number_at(o, {"residual"}) < 1e-12);
      CHECK(number_at(o, {"polish_residual"}) < 1e-12);
      CHECK(std::isfinite(number_at(o, {"D", "1", "0"})));
      CHECK(std::abs(number_at(o, {"det_D_minus_eps4"})) < 1e-12);
      CHECK(std::isfinite(number_at(o, {"multipliers", "max_modulus"})));
      CHECK(std::isfinite(number_at(o, {"orbit", "V"})));
      if (o.at("stable").get<bool>()) CHECK(number_at(o, {"recovery_time"}) > 0.0);
    }
  }
  const Result bad = ws.run("orbit --gamma -0.1");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, StartsWith("--gamma: key 'drive.amplitude' = -0.1 is out of range: allowed >= 0"));
}

// ---- windows-map ---------------------------------------------------------------------

TEST_CASE("windows-map: a CSV row per axis value, the closed-form comparison, and the figures") {
  syncseg_test::skip_without_gnuplot("windows-map's figures (the next test checks the CSV without them)");
  const Workspace ws("ps_map");
  const Result r = ws.run("windows-map --eps 0.5,0.8 --values 50,100,200 --out m -q --observe figure,closed_form_error");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("windows_map: PS windows over f (3 values, list spacing)"));
  CHECK_THAT(r.out, Contains("gamma_max_unique"));
  const std::string csv = read_all(ws.dir() / "m" / "windows_map.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("# axis.values = [50, 100, 200]\n"));
  CHECK_THAT(csv, Contains("\nf,A_stable_low,A_stable_low_kind,A_stable_high,A_stable_high_kind,A_unique_low,"
                           "A_unique_high,A_unique_high_kind,A_unique_intervals,A_closed_min,A_closed_max,"));
  CHECK_THAT(csv, Contains(std::string(",B_max_error\n50,") + kPinnedStableLowA11));
  CHECK(data_rows(csv) == 3);
  const std::string closed = read_all(ws.dir() / "m" / "closed_forms.csv");
  CHECK_THAT(closed, Contains("\nf,species,end,exact,error,closed_form,relative_difference,gamma_omega2_over_g\n"));
  CHECK(data_rows(closed) == 3 * 2 * 3);
  CHECK(fs::file_size(ws.dir() / "m" / "windows_map.png") > 1000);
  CHECK(fs::file_size(ws.dir() / "m" / "closed_form_error.png") > 1000);
}

TEST_CASE("windows-map: the CSV alone without figures and bad axis values exit 2") {
  const Workspace ws("ps_map_bad");
  const Result r = ws.run("windows-map --eps 0.8 --axis H --range 0.4,0.6,2 --spacing linear --out h -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string csv = read_all(ws.dir() / "h" / "windows_map.csv");
  CHECK_THAT(csv, Contains("\nH,A_stable_low,"));
  CHECK_THAT(csv, Contains("\n0.4,"));
  CHECK_THAT(csv, Contains("\n0.6,"));
  CHECK_FALSE(fs::exists(ws.dir() / "h" / "windows_map.png"));

  const Result axis = ws.run("windows-map --axis q");
  CHECK(axis.status == 2);
  CHECK_THAT(axis.err, StartsWith("--axis: key 'axis.name' = \"q\" is out of range: allowed one of \"f\", \"H\", \"g\""));
  const Result negative = ws.run("windows-map --values 50,-1");
  CHECK(negative.status == 2);
  CHECK_THAT(negative.err, StartsWith("--values: key 'axis.values' element 2 = -1 is out of range: allowed >= 0"));
  const Result zero = ws.run("windows-map --values 0");
  CHECK(zero.status == 2);
  CHECK_THAT(zero.err, StartsWith("--values: key 'axis.values' element 1 = 0 is out of range: allowed > 0"));
  const Result second = ws.run("windows-map --values 20,0");  // the physics check names the element too
  CHECK(second.status == 2);
  CHECK_THAT(second.err, StartsWith("--values: key 'axis.values' element 2 = 0 is out of range: allowed > 0"));
  const Result observe = ws.run("windows-map --observe figur");
  CHECK(observe.status == 2);
  CHECK_THAT(observe.err, StartsWith("--observe: 'figur' is not an observable (did you mean 'figure'?)"));
  // Flags that would be ignored beside --values, and an eps axis over two species (whose
  // columns would be copies of one), are refused.
  const Result both = ws.run("windows-map --values 10,20 --range 10,1000,3");
  CHECK(both.status == 2);
  CHECK_THAT(both.err, Contains("--values excludes --range"));
  const Result spacing = ws.run("windows-map --values 10,20 --spacing log");
  CHECK(spacing.status == 2);
  CHECK_THAT(spacing.err, Contains("--values excludes --spacing"));
  const Result eps_axis = ws.run("windows-map " + scene_path("fig7_map.toml") + " --axis eps --values 0.5,0.6");
  CHECK(eps_axis.status == 2);
  CHECK_THAT(eps_axis.err, StartsWith("--axis: key 'axis.name' = \"eps\" needs one species: the scene has 2"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

// ---- fig3 ----------------------------------------------------------------------------

TEST_CASE("fig3: the phase histogram as CSV, with the predicted windows") {
  const Workspace ws("ps_fig3");
  const Result r = ws.run("fig3 --gamma-range 0.08,0.12 --steps 3 --beads 2 --out f -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("3 values of Γ in [0.08, 0.12], 2 beads each"));
  CHECK_THAT(r.out, Contains("simulated: a single bottom phase"));
  CHECK_THAT(r.out, Contains(std::string("predicted: unique period-1 ") + kPinnedUniqueA6));
  const std::string csv = read_all(ws.dir() / "f" / "fig3.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("# histogram.gamma_steps = 3\n"));
  CHECK_THAT(csv, Contains("\ngamma,plate,phase_bin_centre,count\n"));
  CHECK(data_rows(csv) == 3 * 2 * 90);
  CHECK_THAT(read_all(ws.dir() / "f" / "fig3_spread.csv"),
             Contains("\ngamma,bottom_spread,riding_forever,bottom_impacts,top_impacts,single_phase\n"));

  const Result bad = ws.run("fig3 --steps 1");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, StartsWith("--steps: key 'histogram.gamma_steps' = 1 is out of range: allowed [2, 1000000]"));
  const Result two = ws.run("fig3 --eps 0.5,0.8");
  CHECK(two.status == 2);
  CHECK_THAT(two.err, Contains("fig3 draws one species; the scene has 2 (A, B)"));
}

// ---- the shipped scenes, made tiny by flags --------------------------------------------

TEST_CASE("the shipped ps scenes read and run (shortened by flags)") {
  const Workspace ws("ps_scenes");
  const Result paper = ws.run("window " + scene_path("paper.toml") + " --no-attractor -q");
  INFO(paper.err);
  CHECK(paper.status == 0);
  CHECK_THAT(paper.out, Contains("paper: PS windows in Γ at H = 0.5, f = 50, g = 980"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));  // csv = false: nothing written
}

TEST_CASE("the shipped ps scenes draw their figures (shortened by flags)") {
  syncseg_test::skip_without_gnuplot("the shipped ps scenes' figures");
  const Workspace ws("ps_scene_figures");
  const Result map = ws.run("windows-map " + scene_path("fig7_map.toml") + " --range 40,60,2 --out m -q");
  INFO(map.err);
  CHECK(map.status == 0);
  CHECK(fs::exists(ws.dir() / "m" / "fig7_map.png"));
  const Result closed = ws.run("windows-map " + scene_path("closed_forms.toml") + " --range 100,400,3 --out c -q");
  INFO(closed.err);
  CHECK(closed.status == 0);
  CHECK(fs::exists(ws.dir() / "c" / "closed_form_error.png"));
  const Result fig3 = ws.run("fig3 " + scene_path("fig3.toml") + " --steps 3 --beads 2 --no-attractor --out f -q");
  INFO(fig3.err);
  CHECK(fig3.status == 0);
  CHECK(fs::exists(ws.dir() / "f" / "fig3.png"));
}

// ---- bench ps ------------------------------------------------------------------------

TEST_CASE("bench ps runs in a tiny configuration and writes its CSV") {
  const Workspace ws("ps_bench");
  const Result r = ws.run("bench ps --quick --map-points 2 --spacings 0.05 --beads 2 --transient 20 --record 5 "
                          "--scan 0.05,0.25 --csv b/ps.csv -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("exact windows (ps::find_windows"));
  CHECK_THAT(r.out, Contains("Fig. 7 map (ps::window_map): 2 frequencies"));
  CHECK_THAT(r.out, Contains("brute force"));
  const std::string csv = read_all(ws.dir() / "b" / "ps.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("\nbenchmark,species,spacing,work,seconds,low,high,error,low_minus_unique,"
                           "high_minus_unique,low_minus_attractor\n"));
  CHECK_THAT(csv, Contains("\nexact,A,nan,"));
  CHECK_THAT(csv, Contains("\nbrute,B,0.05,"));
  const Result bad = ws.run("bench ps --spacings 0");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, StartsWith("--spacings: 0 is out of range"));
}

// ---- the pins against the precise reference -----------------------------------------

namespace {

std::string printed(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

}  // namespace

TEST_CASE("the pinned window digits are the precise reference's to the printed digits") {
  // The double solver only seeds the reference; its kinds say which boundary condition
  // each end is. The reference's ends are printed as the program prints them.
  struct Ends {
    double stable_low, stable_high, unique_high;
  };
  auto reference = [](double eps) {
    syncseg::ps::OrbitParams p;
    p.restitution = eps;
    const auto w = syncseg::ps::find_windows(p);
    REQUIRE(w.stable);
    REQUIRE(w.unique.size() == 1);
    auto solve = [&](const syncseg::ps::WindowEnd& e) {
      const auto ref = syncseg::ps::precise_window_end(p, e.kind, e.orbit);
      REQUIRE(ref.converged);
      return ref.gamma;
    };
    return Ends{solve(w.stable->low), solve(w.stable->high), solve(w.unique.front().high)};
  };
  const Ends a = reference(0.5), b = reference(0.8);
  CHECK(printed("%.12g", a.stable_low) + " < Γ < " + printed("%.12g", a.stable_high) == kPinnedStableA);
  CHECK(printed("%.12g", a.stable_low) + " < Γ < " + printed("%.12g", a.unique_high) == kPinnedUniqueA);
  CHECK(printed("%.17g", a.stable_low).rfind(kPinnedStableLowA10, 0) == 0);
  CHECK(printed("%.17g", a.stable_low).rfind(kPinnedStableLowA11, 0) == 0);
  CHECK(printed("%g", a.stable_low) + " < Γ < " + printed("%g", a.unique_high) == kPinnedUniqueA6);
  CHECK(printed("%.7f", a.stable_low) + "-" + printed("%.7f", a.unique_high) == kPinnedUniqueA7);
  CHECK(printed("%.7f", b.stable_low) + "-" + printed("%.7f", b.unique_high) == kPinnedUniqueB7);
}

TEST_CASE("orbit says a multiplier within 1e-9 of -1 is ill-conditioned, and says nothing well inside the window") {
  // Γ 1e-9 (relative) inside species A's period-doubling end, found by the library itself.
  const syncseg::ps::WindowReport w = syncseg::ps::find_windows(syncseg::ps::OrbitParams{});
  REQUIRE(w.stable);
  REQUIRE(w.stable->high.kind == syncseg::ps::BoundaryKind::PeriodDoubling);
  const double near_end = w.stable->high.gamma * (1.0 - 1e-9);
  const Workspace ws("ps_orbit_ill_conditioned");
  const Result text = ws.run(fmt::format("orbit --gamma {:.17g} --eps 0.5", near_end));
  INFO(text.out << text.err);
  REQUIRE(text.status == 0);
  CHECK_THAT(text.out, Contains("ILL-CONDITIONED: a multiplier within"));
  const Result json = ws.run(fmt::format("orbit --gamma {:.17g} --eps 0.5 --json", near_end));
  REQUIRE(json.status == 0);
  // (A second stable orbit exists there too, well conditioned: the unique level ends below.)
  int flagged = 0;
  const Json doc = parse_json(json.out);  // kept: a range-for over a temporary's member would dangle
  for (const auto& o : doc.at("species").front().at("orbits"))
    if (o.at("multipliers").at("ill_conditioned").get<bool>()) {
      ++flagged;
      CHECK(number_at(o, {"multipliers", "unit_distance"}) < 1e-7);
    }
  CHECK(flagged == 1);
  const Result inside = ws.run("orbit --gamma 0.1 --eps 0.5");
  REQUIRE(inside.status == 0);
  CHECK_THAT(inside.out, !Contains("ILL-CONDITIONED"));
}
