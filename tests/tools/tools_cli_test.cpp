// End to end: the built `syncseg` program on tiny scenes. Exit status 0 with the outputs
// in place; 2 with one file:line message (or flag message) and nothing written for bad
// input; 1 with nothing written when the run itself fails.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::read_all;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

const char* kTinyScene = R"(name = "tiny"
[species.A]
restitution = 0.5
beads = 3
[species.B]
restitution = 0.8
beads = 2
[run]
transient = 2
periods = 3
[observe.altitude]
samples_per_period = 4
[observe.impacts]
[observe.phase_spread]
[output]
dir = "results"
)";

}  // namespace

TEST_CASE("a tiny scene runs and writes its CSVs with full headers") {
  const Workspace ws("tiny");
  ws.write("tiny.toml", kTinyScene);
  const Result r = ws.run("bounce tiny.toml --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("species A"));
  CHECK_THAT(r.out, Contains("species B"));
  CHECK_THAT(r.out, Contains("wrote results/altitude.csv"));
  const std::string altitude = read_all(ws.dir() / "results" / "altitude.csv");
  CHECK_THAT(altitude, StartsWith("# program = syncseg "));
  CHECK_THAT(altitude, Contains("# command = syncseg bounce tiny.toml --quiet\n"));
  CHECK_THAT(altitude, Contains("# scene = tiny.toml\n"));
  CHECK_THAT(altitude, Contains("# drive.amplitude = 0.1 [bead diameters]\n"));
  CHECK_THAT(altitude, Contains("# species.B.restitution = 0.8\n"));
  CHECK_THAT(altitude, Contains("\nt,bead,species,z\n"));
  // 5 beads x (4 samples x 3 periods + 1): header lines start with '#', then one column row.
  std::istringstream lines(altitude);
  int data = 0;
  for (std::string line; std::getline(lines, line);) data += (!line.empty() && line[0] != '#') ? 1 : 0;
  CHECK(data == 1 + 5 * 13);
  CHECK_THAT(read_all(ws.dir() / "results" / "impacts.csv"), Contains("\nt,phase,plate,kind,v_before,v_after,bead,species\n"));
  CHECK(fs::exists(ws.dir() / "results" / "phase_spread.csv"));
  // No temporaries left.
  for (const auto& e : fs::directory_iterator(ws.dir() / "results")) CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
}

TEST_CASE("a scene with a typo exits 2 with file:line, and writes nothing") {
  const Workspace ws("typo");
  ws.write("typo.toml", "name = \"typo\"\n[drive]\namplitude = 0.1\nfrequncy = 50\n[observe.impacts]\n");
  const Result r = ws.run("bounce typo.toml");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, StartsWith("typo.toml:4: unknown key 'drive.frequncy' (did you mean 'drive.frequency'?)"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

TEST_CASE("flags alone make a scene, and override one") {
  const Workspace ws("flags");
  const Result alone = ws.run("bounce --eps 0.5 --gamma 0.1 --f 50 --periods 5 --beads 2");
  INFO(alone.err);
  CHECK(alone.status == 0);
  CHECK_THAT(alone.out, Contains("species A (ε = 0.5, 2 beads)"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));  // nothing asked for, nothing written

  ws.write("tiny.toml", kTinyScene);
  const Result over = ws.run("bounce tiny.toml --gamma 0.12 --periods 2 --out elsewhere -q");
  INFO(over.err);
  REQUIRE(over.status == 0);
  const std::string altitude = read_all(ws.dir() / "elsewhere" / "altitude.csv");
  CHECK_THAT(altitude, Contains("# drive.amplitude = 0.12 [bead diameters]\n"));
  CHECK_THAT(altitude, Contains("# run.periods = 2 [periods]\n"));
  CHECK_FALSE(fs::exists(ws.dir() / "results"));
}

TEST_CASE("flag values are range-checked with the scene's messages") {
  const Workspace ws("flagrange");
  const Result r = ws.run("bounce --gamma -1");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, StartsWith("--gamma: key 'drive.amplitude' = -1 is out of range: allowed >= 0"));
  const Result unknown = ws.run("bounce --gama 0.1");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.err, Contains("--gama"));
  // A speed the clock cannot resolve is refused up front, not found stuck at run time.
  const Result fast = ws.run("bounce --speed 1e300");
  CHECK(fast.status == 2);
  CHECK_THAT(fast.err, StartsWith("--speed: key 'initial.speed' = 1e+300 is out of range: allowed [0, 1000000]"));
}

TEST_CASE("beads that end riding (Γ = 0) have no phase spread, said in words, not nan") {
  const Workspace ws("still");
  ws.write("tiny.toml", kTinyScene);
  const Result r = ws.run("bounce tiny.toml -q --gamma 0");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("no phase spread: no bottom impact in the last period (the beads ride a plate)"));
  CHECK_THAT(r.out, !Contains("nan"));
}

TEST_CASE("the altitude figure draws at most 64 beads of a species, and says so") {
  syncseg_test::skip_without_gnuplot("the altitude figure");
  const Workspace ws("manybeads");
  ws.write("many.toml", "name = \"many\"\n[species.A]\nbeads = 70\n[run]\ntransient = 1\nperiods = 1\n"
                        "[observe.figure]\nsamples_per_period = 4\nkeep_script = true\n[output]\ndir = \"results\"\n");
  const Result r = ws.run("bounce many.toml -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string script = read_all(ws.dir() / "results" / "many.gp");
  CHECK_THAT(script, Contains("(the first 64 beads of each species drawn)"));
  CHECK_THAT(script, Contains("$bead63 << EOD"));
  CHECK_THAT(script, !Contains("$bead64 << EOD"));
}

TEST_CASE("an empty flag value or an unknown subcommand is refused, naming it") {
  const Workspace ws("emptyflag");
  // CLI11 alone would read "" as 0.
  const Result empty = ws.run("bounce --gamma '' -q");
  CHECK(empty.status == 2);
  CHECK(empty.err == "syncseg: empty value for --gamma (give a value, or leave the flag out)\n");
  const Result equals = ws.run("bounce --gamma= -q");
  CHECK(equals.status == 2);
  CHECK(equals.err == "syncseg: empty value for --gamma (give a value, or leave the flag out)\n");
  const Result unknown = ws.run("bounse");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.err, StartsWith("syncseg: unknown subcommand 'bounse' (did you mean 'bounce'?); the subcommands: "));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

TEST_CASE("a flag value written non-zero that underflows to 0 is refused, not read as 0") {
  const Workspace ws("underflow");
  const Result spaced = ws.run("bounce --gamma 1e-999 -q");
  CHECK(spaced.status == 2);
  CHECK(spaced.err ==
        "syncseg: --gamma = 1e-999 underflows to 0 in double precision (allowed: 0, or a magnitude of at least "
        "4.9e-324)\n");
  const Result joined = ws.run("bounce --gamma=-2.5e-400 -q");
  CHECK(joined.status == 2);
  CHECK_THAT(joined.err, StartsWith("syncseg: --gamma = -2.5e-400 underflows to 0"));
  const Result listed = ws.run("window --eps 0.5,1e-400");
  CHECK(listed.status == 2);
  CHECK_THAT(listed.err, StartsWith("syncseg: --eps = 1e-400 underflows to 0"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
  // Zero written as zero, and the smallest subnormal, are values, not errors.
  CHECK(ws.run("bounce --gamma 0e-999 --periods 1 --transient 0 --beads 1 -q").status == 0);
  CHECK(ws.run("bounce --gamma 4.9e-324 --periods 1 --transient 0 --beads 1 -q").status == 0);
}

TEST_CASE("an integer flag beyond 64 bits is refused as typed, not clamped") {
  const Workspace ws("int64");
  const Result big = ws.run("orbit --grid 99999999999999999999");
  CHECK(big.status == 2);
  CHECK(big.err ==
        "syncseg: --grid = 99999999999999999999 does not fit a 64-bit integer (see --scene-keys for the allowed "
        "range)\n");
  const Result joined = ws.run("bounce --seed=-99999999999999999999 -q");
  CHECK(joined.status == 2);
  CHECK_THAT(joined.err, StartsWith("syncseg: --seed = -99999999999999999999 does not fit a 64-bit integer"));
  // A float flag takes the same digits as a number.
  const Result as_float = ws.run("orbit --gamma 99999999999999999999");
  CHECK_THAT(as_float.err, !Contains("64-bit"));
}

TEST_CASE("a run that fails (here: gnuplot) exits 1 and leaves no files") {
  const Workspace ws("gnuplot");
  fs::create_directories(ws.dir() / "bin");
  const fs::path fake = ws.write("bin/gnuplot", "#!/bin/sh\necho 'fake gnuplot: no' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  ws.write("tiny.toml", std::string(kTinyScene) + "[observe.figure]\n");
  const Result r = ws.run("bounce tiny.toml -q", "PATH=\"" + (ws.dir() / "bin").string() + ":$PATH\"");
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("gnuplot failed"));
  CHECK_FALSE(fs::exists(ws.dir() / "results"));
}

TEST_CASE("a run the engine cannot finish exits 1 and leaves no files") {
  const Workspace ws("engine");
  // One monotone piece per solve is too few: the contact solver gives up at once.
  ws.write("tiny.toml", std::string(kTinyScene) + "[contact]\nmax_pieces = 1\n");
  const Result r = ws.run("bounce tiny.toml -q");
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("contact solver gave up"));
  CHECK_FALSE(fs::exists(ws.dir() / "results"));
}

TEST_CASE("every subcommand has --help") {
  const Workspace ws("help");
  for (const char* cmd : {"--help", "bounce --help", "bench --help", "bench core --help", "window --help",
                          "orbit --help", "windows-map --help", "fig3 --help", "bench ps --help"}) {
    const Result r = ws.run(cmd);
    INFO(cmd);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Contains("Usage:"));
  }
  for (const char* cmd : {"bounce", "window", "orbit", "windows-map", "fig3"}) {
    const Result keys = ws.run(std::string(cmd) + " --scene-keys");
    INFO(cmd);
    CHECK(keys.status == 0);
    CHECK_THAT(keys.out, StartsWith("Scene keys (TOML)."));
  }
}

TEST_CASE("bench core runs in a tiny configuration and writes its CSV") {
  const Workspace ws("bench");
  const Result r = ws.run("bench core --quick --configurations 4 --periods 40 --repeats 1 --min-seconds 0 "
                          "--csv bench/core.csv -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("solves/s"));
  CHECK_THAT(r.out, Contains("impacts/s"));
  const std::string csv = read_all(ws.dir() / "bench" / "core.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("\nbenchmark,case,parameters,time_tolerance,"));
  CHECK_THAT(csv, Contains("\ncontact,paper,"));
  CHECK_THAT(csv, Contains("\nengine,paper A (eps = 0.5),"));
}

// Regression: CLI11 drops the empty items of a comma-separated list and concatenates a
// repeated list flag, so "--sizes 1e3,,1e4" ran two sizes and "--amplitudes 0.1
// --amplitudes 0.2" one grid of both, with no word said. Both are refused, naming the flag.
TEST_CASE("regression: a list flag with an empty item, or given twice, is refused, naming it") {
  const Workspace ws("listflags");
  const Result empty = ws.run("bench edmd --sizes 1e3,,1e4 -q");
  CHECK(empty.status == 2);
  CHECK(empty.err ==
        "syncseg: --sizes = 1e3,,1e4: item 2 is empty (allowed: a comma-separated list with no empty item)\n");
  const Result trailing = ws.run("bench edmd --sizes=1e3, -q");
  CHECK(trailing.status == 2);
  CHECK_THAT(trailing.err, StartsWith("syncseg: --sizes = 1e3,: item 2 is empty"));
  const Result twice = ws.run("windows-map --values 20,50 --H 0.5 --values 100 -q");
  CHECK(twice.status == 2);
  CHECK(twice.err == "syncseg: --values is given more than once (again as 100; allowed: one comma-separated list)\n");
  // A list takes one token: space-separated items after it are not more of the list (CLI11
  // would take them, and drop their empty items unseen).
  const Result spaced = ws.run("windows-map --values 20 50,,60 -q");
  CHECK(spaced.status == 2);
  CHECK_THAT(spaced.err, Contains("50,,60"));
  const Result spaced_numbers = ws.run("windows-map --values 20 50 -q");
  CHECK(spaced_numbers.status == 2);
  CHECK(spaced_numbers.err ==
        "syncseg: --values takes one comma-separated list: 50 follows its value 20 (allowed: --values 20,50)\n");
  // A scene file after a list is still the scene file.
  const Result scene_after = ws.run("windows-map --values 20,50 missing.toml -q");
  CHECK(scene_after.status == 2);
  CHECK_THAT(scene_after.err, StartsWith("missing.toml: cannot open scene file"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
  // A list whose first item is negative is still read as the flag's value (and range-checked).
  const Result negative = ws.run("bench edmd --sizes -5,10 -q");
  CHECK(negative.status == 2);
  CHECK(negative.err == "--sizes: -5 is out of range: allowed whole numbers in [10, 2e7]\n");
  const Result negative_empty = ws.run("bench edmd --sizes -5,,10 -q");
  CHECK(negative_empty.status == 2);
  CHECK_THAT(negative_empty.err, StartsWith("syncseg: --sizes = -5,,10: item 2 is empty"));
}
