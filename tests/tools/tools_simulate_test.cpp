// `syncseg simulate`: the scene reader (species counts, pair restitution, fingerprint), and
// the built program end to end on tiny bilayers: the outputs and their formats (extended
// XYZ, CSV headers), exit 2 with file:line and nothing written for a bad scene, and a run
// killed with SIGKILL and resumed with --resume that ends bit for bit where the
// uninterrupted run ends.

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_workspace.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace fs = std::filesystem;
using namespace syncseg::tools;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using Catch::Matchers::EndsWith;
using syncseg_test::read_all;
using syncseg_test::lines_of;
using syncseg_test::Result;
using syncseg_test::Workspace;
using syncseg_test::have_gnuplot;
using syncseg_test::without_run_lines;

namespace {

SimulateSetup read_setup(const std::string& text, std::vector<std::string> species = {"A", "B"}) {
  SceneDocument doc = SceneDocument::from_string(text, "scene.toml");
  const auto schema = simulate_schema(species);
  doc.check(*schema);
  return read_simulate(doc);
}

SimulateScene read_scene(const std::string& text, std::vector<std::string> species = {"A", "B"}) {
  return read_setup(text, std::move(species)).scene;
}

std::string error_of(const std::string& text, std::vector<std::string> species = {"A", "B"}) {
  try {
    (void)read_scene(text, std::move(species));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}


const char* kTinyScene = R"(name = "tiny"
[system]
beads = 100
box = 12
[run]
t_end = 0.5
[observe.snapshots]
times = [0, 0.25, 0.5]
[observe.collision_angles]
bins = 18
[observe.plate_phases]
bins = 36
[observe.segregation]
interval = 0.05
relabellings = 19
[output]
dir = "results"
)";

// Long enough (about a second) to be killed between checkpoints; two runs, so that the
// kill may fall in either, or between them.
const char* kResumeScene = R"(name = "resume"
[system]
beads = 400
box = 24
seed = 3
[run]
t_end = 6
runs = 2
checkpoint_interval = 0.25
[observe.snapshots]
times = [0, 3, 6]
figure = false
[observe.collision_angles]
figure = false
[observe.plate_phases]
figure = false
[observe.segregation]
interval = 0.1
relabellings = 19
figure = false
[output]
dir = "results"
)";

}  // namespace

// ---- the scene ---------------------------------------------------------------------------

TEST_CASE("simulate scene: the defaults are the paper's bilayer") {
  const SimulateSetup setup = read_setup("");
  const SimulateScene& s = setup.scene;
  CHECK(s.system.total() == 3136);
  CHECK(s.system.counts == std::vector<std::int64_t>{1568, 1568});
  CHECK(s.system.box == 60.0);
  CHECK(s.system.room == 0.5);
  CHECK(s.system.drive.amplitude == 0.1);
  CHECK(s.system.drive.frequency == 50.0);
  CHECK(s.system.restitution.plate == std::vector<double>{0.5, 0.8});
  CHECK(s.system.restitution.pair[0][0] == 0.5);
  CHECK(s.system.restitution.pair[1][1] == 0.8);
  CHECK(s.system.restitution.pair[0][1] == 0.7);
  CHECK(s.system.tc == 1e-5);
  CHECK(s.t_end == 90.0);
  CHECK(s.runs == 1);
  CHECK(s.checkpoint_interval == 4.5);  // t_end / 20
  CHECK(s.checkpoint == fs::path("out/simulate/checkpoint.bin"));
  CHECK_FALSE(setup.observers.find("snapshots"));
  CHECK_FALSE(setup.observers.find("segregation"));
}

TEST_CASE("simulate scene: species counts from fractions or per species, pairs either way round") {
  const SimulateScene f = read_scene("[system]\nbeads = 1000\nbox = 40\n[species.A]\nfraction = 0.3\n[species.B]\n");
  CHECK(f.system.counts == std::vector<std::int64_t>{300, 700});
  const SimulateScene b = read_scene("[system]\nbox = 40\n[species.A]\nbeads = 10\n[species.B]\nbeads = 20\n[pairs]\nBA = 0.6\n");
  CHECK(b.system.counts == std::vector<std::int64_t>{10, 20});
  CHECK(b.system.restitution.pair[0][1] == 0.6);
  CHECK(b.system.restitution.pair[1][0] == 0.6);
  // A same-species pair defaults to the species' plate restitution.
  const SimulateScene e = read_scene("[species.A]\nrestitution = 0.3\n[species.B]\n");
  CHECK(e.system.restitution.pair[0][0] == 0.3);
  // Three species with names of their own.
  const SimulateScene t = read_scene("[system]\nbeads = 90\nbox = 20\n[species.x]\nrestitution = 0.4\n[species.y]\n"
                                     "[species.z]\n[pairs]\nxz = 0.9\n",
                                     {"x", "y", "z"});
  CHECK(t.system.counts == std::vector<std::int64_t>{30, 30, 30});
  CHECK(t.system.restitution.pair[0][2] == 0.9);
  CHECK(t.system.restitution.pair[0][1] == 0.7);
}

TEST_CASE("simulate scene: bad values name the file, the line and the key") {
  CHECK_THAT(error_of("[run]\nt_ned = 1\n"), StartsWith("scene.toml:2: unknown key 'run.t_ned' (did you mean 'run.t_end'?)"));
  CHECK_THAT(error_of("[system]\nbeads = 200\nbox = 12\n"), StartsWith("scene.toml:2: key 'system.beads' = 200 is out of range"));
  CHECK_THAT(error_of("[system]\nH = 1.2\n"), StartsWith("scene.toml:2: key 'system.H' = 1.2 is out of range"));
  CHECK_THAT(error_of("[pairs]\nAB = 0.6\nBA = 0.6\n"), StartsWith("scene.toml:3: pairs.AB and pairs.BA are the same pair"));
  CHECK_THAT(error_of("[pairs]\nAC = 0.6\n"), StartsWith("scene.toml:2: unknown key 'pairs.AC'"));
  CHECK_THAT(error_of("[species.A]\nfraction = 0.6\n[species.B]\nfraction = 0.6\n"),
             StartsWith("scene.toml:4: the species fractions add up to 1.2 > 1"));
  CHECK_THAT(error_of("[species.A]\nbeads = 5\n[species.B]\n"), StartsWith("scene.toml:3: set species.B.beads too"));
  CHECK_THAT(error_of("[run]\nt_end = 10\n[observe.snapshots]\ntimes = [0, 20]\n"),
             StartsWith("scene.toml:4: key 'observe.snapshots.times' = 20 is out of range: allowed times <= run.t_end"));
  CHECK_THAT(error_of("[observe.segregation]\ntile = 0.5\n"), StartsWith("scene.toml:2: key 'observe.segregation.tile'"));
  CHECK_THAT(error_of("[observe.collision_angles]\nbins = 1\n"), StartsWith("scene.toml:2: key 'observe.collision_angles.bins'"));
}

TEST_CASE("simulate scene: default snapshot times a short run does not reach are dropped with a note") {
  // As with --observe snapshots: the table without its times takes the paper's 0 .. 90.
  const SimulateSetup setup = read_setup("[run]\nt_end = 20\n[observe.snapshots]\n");
  const SimulateScene& scene = setup.scene;
  REQUIRE(setup.observers.find("snapshots"));
  CHECK(scene.resolved.at("observe.snapshots.times") == "[0, 15]");
  REQUIRE(scene.notes.size() == 1);
  CHECK_THAT(scene.notes[0], Contains("snapshots at t = 30, 50, 80, 90 dropped"));
  // Times the scene gives itself must still fit its run.
  CHECK_THAT(error_of("[run]\nt_end = 20\n[observe.snapshots]\ntimes = [0, 30]\n"),
             Contains("allowed times <= run.t_end = 20"));
}

TEST_CASE("simulate scene: a tc below the default with inelastic pairs gets a note, elastic or one bead none") {
  const SimulateScene low = read_scene("[system]\ntc = 1e-7\n");
  REQUIRE(low.notes.size() == 1);
  CHECK_THAT(low.notes[0], StartsWith("note: scene.toml:2: system.tc = 1e-07 is below 1e-05: inelastic beads pressed"));
  CHECK(read_scene("[system]\ntc = 1e-5\n").notes.empty());
  CHECK(read_scene("[system]\ntc = 0\nbeads = 1\n").notes.empty());
  CHECK(read_scene("[system]\ntc = 0\n[species.A]\nrestitution = 1\n[species.B]\nrestitution = 1\n[pairs]\n"
                   "AB = 1\n")
            .notes.empty());
}

TEST_CASE("simulate scene: the fingerprint follows the physics, not the output locations") {
  const SimulateScene a = read_scene("[output]\ndir = \"a\"\n");
  const SimulateScene b = read_scene("[output]\ndir = \"b\"\n[run]\ncheckpoint = \"x.bin\"\nkeep_checkpoint = true\n");
  const SimulateScene c = read_scene("[system]\nseed = 2\n");
  const SimulateScene d = read_scene("[observe.segregation]\n");
  CHECK(a.fingerprint == b.fingerprint);
  CHECK(a.fingerprint != c.fingerprint);
  CHECK(a.fingerprint != d.fingerprint);
  CHECK_THAT(a.fingerprint, Contains("system.seed = 1\n"));
}

// ---- end to end --------------------------------------------------------------------------

TEST_CASE("simulate: a tiny scene writes extended XYZ, CSVs with full headers and the summary") {
  const Workspace ws("simulate_tiny");
  ws.write("tiny.toml", kTinyScene);
  const bool figures = have_gnuplot();
  if (!figures) WARN("gnuplot is not on PATH: the PNGs are not checked");
  const Result r = ws.run(std::string("simulate tiny.toml -q") + (figures ? "" : " --no-figures"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, StartsWith("tiny: bilayer of 100 beads (A 50 (ε 0.5), B 50 (ε 0.8)), L = 12"));
  CHECK_THAT(r.out, Contains("  events: "));
  CHECK_THAT(r.out, Contains(" events/s, "));
  CHECK_THAT(r.out, Contains(" collisions/s"));
  CHECK_THAT(r.out, Contains("  TC model: "));
  CHECK_THAT(r.out, !Contains("  note: TC made"));  // the paper's bilayer: few pressed contacts
  CHECK_THAT(r.out, Contains("  invariant checks: 10 passed"));
  CHECK_THAT(r.out, Contains(" bytes per bead"));
  CHECK_THAT(r.out, Contains("  verdict: "));
  const fs::path out = ws.dir() / "results";
  for (const char* name : {"final.xyz", "events.csv", "snapshots.xyz", "collision_angles.csv", "plate_phases.csv",
                           "segregation.csv", "segregation_runs.csv", "segregation_fit.csv", "mobility.csv"}) {
    INFO(name);
    CHECK(fs::exists(out / name));
    CHECK_THAT(r.out, Contains(std::string("wrote results/") + name));
  }
  if (figures)
    for (const char* name : {"snapshots.png", "collision_angles.png", "plate_phases_A.png", "plate_phases_B.png",
                             "segregation.png", "mobility.png"}) {
      INFO(name);
      CHECK(fs::file_size(out / name) > 1000);
    }
  // Nothing else: no checkpoint left after a successful run, no temporaries.
  for (const auto& e : fs::directory_iterator(out)) {
    CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
    CHECK(e.path().filename() != "checkpoint.bin");
  }

  // Extended XYZ: N, the comment line OVITO reads, then N bead lines; three frames.
  const auto xyz = lines_of(read_all(out / "snapshots.xyz"));
  REQUIRE(xyz.size() == 3 * 102);
  for (int f = 0; f < 3; ++f) {
    const std::string& count = xyz[std::size_t(f) * 102];
    const std::string& comment = xyz[std::size_t(f) * 102 + 1];
    CHECK(count == "100");
    CHECK_THAT(comment, StartsWith("Lattice=\"12 0 0 0 12 0 0 0 1.5\" "));
    CHECK_THAT(comment, Contains(" Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:id:I:1 "));
    CHECK_THAT(comment, Contains(" pbc=\"T T F\""));
    CHECK_THAT(comment, Contains(" Time="));
  }
  CHECK_THAT(xyz[1], Contains(" Time=0 "));
  std::istringstream bead(xyz[2]);
  std::string species;
  double x, y, z, vx, vy, vz, radius;
  int id = -1;
  bead >> species >> x >> y >> z >> vx >> vy >> vz >> radius >> id;
  CHECK((species == "A" || species == "B"));
  CHECK(radius == 0.5);
  CHECK(id == 0);
  CHECK((x >= 0 && x < 12 && y >= 0 && y < 12));
  const auto final_xyz = lines_of(read_all(out / "final.xyz"));
  REQUIRE(final_xyz.size() == 102);
  CHECK_THAT(final_xyz[1], Contains(" Time=0.5 "));

  const std::string seg = read_all(out / "segregation.csv");
  CHECK_THAT(seg, StartsWith("# program = syncseg "));
  CHECK_THAT(seg, Contains("# command = syncseg simulate tiny.toml -q"));
  CHECK_THAT(seg, Contains("# system.beads = 100\n"));
  CHECK_THAT(seg, Contains("# species.B.beads = 50\n"));
  CHECK_THAT(seg, Contains("# pairs.AB = 0.7\n"));
  CHECK_THAT(seg, Contains("\nt,S,S_error,S_relabelled,S_relabelled_error,L,L_error,L_runs\n"));
  CHECK_THAT(read_all(out / "collision_angles.csv"), Contains("\npair,bin,theta,theta_deg,count,held,density,eps_eff\nA-A,0,"));
  CHECK_THAT(read_all(out / "plate_phases.csv"), Contains("\nspecies,plate,bin,phase,count,density\nA,bottom,0,"));
  CHECK_THAT(read_all(out / "mobility.csv"), Contains("\nwindow,psi,mobility,mobility_error,samples\nearly,"));
  CHECK_THAT(read_all(out / "segregation_fit.csv"), Contains("\nrun,seed,exponent,exponent_error,prefactor,points,"
                                                             "segregated,ratio,p_value,confidence\n1,1,"));
  CHECK_THAT(read_all(out / "events.csv"), Contains("\nrun,seed,t_end,events,collisions,pair,bottom,top,cell,"));
}

TEST_CASE("simulate: a run too short for a figure leaves it out with a note and keeps the rest") {
  // t_end = 0.005: one segregation sample (t = 0, no L on log axes yet) and an angle window
  // that starts after the end. gnuplot refused such figures and the whole run was lost.
  syncseg_test::skip_without_gnuplot("leaving out a figure with nothing to plot");
  const Workspace ws("simulate_short");
  std::string scene = kTinyScene;
  const std::string bins = "[observe.collision_angles]\nbins = 18\n";
  REQUIRE(scene.find(bins) != std::string::npos);
  scene.replace(scene.find(bins), bins.size(), bins + "start = 1\n");
  ws.write("tiny.toml", scene);
  const Result r = ws.run("simulate tiny.toml -q --t-end 0.005");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err, Contains("note: segregation.png not drawn: nothing to plot (no sample with a characteristic length"));
  CHECK_THAT(r.err, Contains("note: collision_angles.png not drawn: nothing to plot (no pair collision at t >= "
                             "observe.collision_angles.start = 1)"));
  const fs::path out = ws.dir() / "results";
  CHECK_FALSE(fs::exists(out / "segregation.png"));
  CHECK_FALSE(fs::exists(out / "collision_angles.png"));
  for (const char* name : {"segregation.csv", "collision_angles.csv", "plate_phases.csv", "final.xyz"}) {
    INFO(name);
    CHECK(fs::exists(out / name));
  }
  CHECK(fs::file_size(out / "plate_phases_A.png") > 1000);  // what has data is still drawn
  for (const auto& e : fs::directory_iterator(out)) CHECK_FALSE(syncseg_test::is_leftover_temporary(e.path()));
}

TEST_CASE("simulate: a run spent on pressed contacts says so in its summary") {
  // ε = 0 with the plates below g (Γω² = 493 < 980): beads land on riding beads and stay
  // pressed on them; TC makes nearly every pair collision elastic.
  const Workspace ws("simulate_pressed");
  ws.write("pressed.toml", R"(name = "pressed"
[system]
beads = 100
box = 12
[drive]
amplitude = 0.005
[species.A]
restitution = 0.0
[species.B]
restitution = 0.0
[pairs]
AA = 0.0
BB = 0.0
AB = 0.0
[run]
t_end = 0.02
runs = 2
[output]
dir = "results"
)");
  const Result r = ws.run("simulate pressed.toml -q --no-figures");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("  note: TC made "));
  CHECK_THAT(r.out, Contains("% of the pair collisions elastic: beads pressed on one another"));
  CHECK_THAT(r.out, Contains("invariant checks: "));
  // Collisions with a riding bead: the summary's count is the sum of events.csv's column
  // over both runs (the summary's sum once left a counter out).
  const std::string events = read_all(ws.dir() / "results" / "events.csv");
  const auto header = events.find("\nrun,");
  REQUIRE(header != std::string::npos);
  std::istringstream rows(events.substr(header + 1));
  std::string line;
  std::getline(rows, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  const auto column = std::find(names.begin(), names.end(), "held_pair") - names.begin();
  REQUIRE(column < std::ptrdiff_t(names.size()));
  std::int64_t held = 0;
  int runs = 0;
  while (std::getline(rows, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (std::ptrdiff_t k = 0; k <= column; ++k) std::getline(cells, cell, ',');
    held += std::stoll(cell);
    ++runs;
  }
  CHECK(runs == 2);
  CHECK(held > 0);
  std::string digits = std::to_string(held), grouped;  // the summary groups thousands with commas
  for (std::size_t k = 0; k < digits.size(); ++k) grouped += (k > 0 && (digits.size() - k) % 3 == 0 ? "," : "") + digits.substr(k, 1);
  CHECK_THAT(r.out, Contains("rides on a plate, " + grouped + " pair collisions with a riding bead"));
}

TEST_CASE("simulate: a scene typo is exit 2 with file:line and key, and nothing is written") {
  const Workspace ws("simulate_typo");
  ws.write("typo.toml", "name = \"typo\"\n[system]\nbeads = 100\nbox = 12\n[run]\nt_ned = 0.5\n");
  const Result r = ws.run("simulate typo.toml");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, StartsWith("typo.toml:6: unknown key 'run.t_ned' (did you mean 'run.t_end'?)"));
  CHECK(r.out.empty());
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

TEST_CASE("simulate: intervals too short to run, and a checkpoint never or nowhere to be written, are refused") {
  const Workspace ws("simulate_intervals");
  ws.write("checks.toml", "[system]\nbeads = 100\nbox = 12\n[run]\nt_end = 0.5\ninvariant_checks = 1e-12\n");
  const Result checks = ws.run("simulate checks.toml -q");
  CHECK(checks.status == 2);
  CHECK(checks.err == "checks.toml:6: key 'run.invariant_checks' = 1e-12 is out of range: allowed 0 (the default) or "
                      ">= run.t_end / 1e6 = 5e-07\n");
  ws.write("nock.toml", "[system]\nbeads = 100\nbox = 12\n[run]\nt_end = 0.5\ncheckpoints = false\n");
  const Result keep = ws.run("simulate nock.toml -q --keep-checkpoint");
  CHECK(keep.status == 2);
  CHECK_THAT(keep.err, StartsWith("--keep-checkpoint: key 'run.keep_checkpoint' = true needs run.checkpoints = true"));
  // A checkpoint folder that cannot exist (below a file) is found before the run, by key (the
  // output folder's own check, which every writing subcommand makes, comes first).
  ws.write("plain.txt", "a file, not a folder");
  ws.write("on.toml", "[system]\nbeads = 100\nbox = 12\n[run]\nt_end = 0.1\n");
  const Result below = ws.run("simulate on.toml -q --out plain.txt/results");
  CHECK(below.status == 2);
  CHECK_THAT(below.err, StartsWith("--out: key 'output.dir' = \"plain.txt/results\": the outputs cannot be written"));
  ws.write("ck.toml", "[system]\nbeads = 100\nbox = 12\n[run]\nt_end = 0.1\ncheckpoint = \"plain.txt/ck.bin\"\n");
  const Result ck = ws.run("simulate ck.toml -q");
  CHECK(ck.status == 2);
  CHECK_THAT(ck.err, StartsWith("ck.toml:6: key 'run.checkpoint' = \"plain.txt/ck.bin\": the checkpoint cannot be "
                                "written there ("));
  CHECK_THAT(ck.err, EndsWith("plain.txt is not a folder)\n"));
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

TEST_CASE("simulate: --resume needs a checkpoint of the same scene") {
  const Workspace ws("simulate_resume_refusals");
  ws.write("tiny.toml", kTinyScene);
  const Result none = ws.run("simulate tiny.toml --resume --no-figures -q");
  CHECK(none.status == 2);
  CHECK_THAT(none.err, StartsWith("results/checkpoint.bin: no checkpoint to resume"));
  // Keep a checkpoint, then ask to resume it for another seed.
  const Result kept = ws.run("simulate tiny.toml --keep-checkpoint --no-figures -q");
  INFO(kept.err);
  REQUIRE(kept.status == 0);
  REQUIRE(fs::exists(ws.dir() / "results" / "checkpoint.bin"));
  const Result other = ws.run("simulate tiny.toml --resume --seed 9 --no-figures -q");
  CHECK(other.status == 2);
  CHECK_THAT(other.err, Contains("the checkpoint was written for another scene (system.seed = 1 there, 9 now)"));
  // A damaged checkpoint is refused too.
  std::ofstream(ws.dir() / "results" / "checkpoint.bin", std::ios::binary | std::ios::app) << "x";
  const Result damaged = ws.run("simulate tiny.toml --resume --no-figures -q");
  CHECK(damaged.status == 2);
  CHECK_THAT(damaged.err, Contains("not a usable checkpoint"));
}

TEST_CASE("simulate: a run killed with SIGKILL and resumed ends bit for bit as the uninterrupted run") {
  const Workspace reference("simulate_reference");
  reference.write("resume.toml", kResumeScene);
  const Result ref = reference.run("simulate resume.toml -q");
  INFO(ref.err);
  REQUIRE(ref.status == 0);

  const Workspace ws("simulate_killed");
  ws.write("resume.toml", kResumeScene);
  const fs::path checkpoint = ws.dir() / "results" / "checkpoint.bin";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (chdir(ws.dir().c_str()) != 0) _exit(127);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(SYNCSEG_PROGRAM, SYNCSEG_PROGRAM, "simulate", "resume.toml", "-q", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it a little after its first checkpoint.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFSIGNALED(status));  // killed, not finished
  REQUIRE(fs::exists(checkpoint));
  CHECK_FALSE(fs::exists(ws.dir() / "results" / "final.xyz"));  // no output of a killed run

  const Result resumed = ws.run("simulate resume.toml -q --resume");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.out, Contains("since the resume"));
  CHECK_FALSE(fs::exists(checkpoint));

  // The final states and the snapshots: the same text, so the same doubles bit for bit.
  // (final.xyz: a frame per run; snapshots.xyz: the first run's three frames.)
  for (const auto& [name, frames] : {std::pair{"final.xyz", 2}, std::pair{"snapshots.xyz", 3}}) {
    INFO(name);
    const std::string a = read_all(reference.dir() / "results" / name), b = read_all(ws.dir() / "results" / name);
    REQUIRE(lines_of(a).size() == std::size_t(frames) * 402);
    CHECK(a == b);
  }
  // Every CSV, apart from the date and command lines.
  for (const char* name : {"events.csv", "collision_angles.csv", "plate_phases.csv", "segregation.csv",
                           "segregation_runs.csv", "segregation_fit.csv", "mobility.csv"}) {
    INFO(name);
    const std::string a = without_run_lines(read_all(reference.dir() / "results" / name));
    const std::string b = without_run_lines(read_all(ws.dir() / "results" / name));
    CHECK(a.size() > 100);
    CHECK(a == b);
  }
}

TEST_CASE("bench edmd runs in a tiny configuration and writes its CSV (and both subcommands have --help)") {
  const Workspace ws("bench_edmd");
  for (const char* cmd : {"simulate --help", "bench edmd --help"}) {
    const Result r = ws.run(cmd);
    INFO(cmd);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Contains("Usage:"));
  }
  const Result r = ws.run("bench edmd --sizes 100,200 --repeats 1 --events 2000 --csv bench/edmd.csv -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("bilayer       100"));
  CHECK_THAT(r.out, Contains("cube          200"));
  CHECK_THAT(r.out, Contains("Smallenburg (EPJE 2022): 388k at N = 32,000"));
  const std::string csv = read_all(ws.dir() / "bench" / "edmd.csv");
  CHECK_THAT(csv, StartsWith("# program = syncseg "));
  CHECK_THAT(csv, Contains("\ngeometry,beads,box,observers,repeats,events_per_segment,simulated_per_segment,events_rate,"
                           "collisions_rate,"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') >= 8 + 2 * 2 * 2);
  const Result bad = ws.run("bench edmd --sizes 5 -q");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, StartsWith("--sizes: 5 is out of range"));
}

TEST_CASE("bench edmd measures the machine's random-read yardstick when the cube runs at 10^4 and above") {
  const Workspace ws("bench_edmd_memory");
  const Result r = ws.run("bench edmd --geometry cube --sizes 10000,12000 --repeats 1 --events 2000 --warmup-cube 0.05 "
                          "--csv bench/edmd.csv -q");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("machine: an independent random 64-byte read costs "));
  CHECK_THAT(r.out, Contains("(the N = 10^4 cube's state)"));
  const std::string csv = read_all(ws.dir() / "bench" / "edmd.csv");
  for (const char* key : {"# bench.random_read_ns_small = ", "# bench.random_read_ns_large = "}) {
    const std::size_t at = csv.find(key);
    INFO(key);
    REQUIRE(at != std::string::npos);
    const double ns = std::stod(csv.substr(at + std::strlen(key)));
    CHECK(ns > 0.0);
    CHECK(ns < 1e4);  // a read slower than 10 us would be a broken timer, not a slow memory
  }
}

// Regression: the last chunk of a run ended at k * (t_end / n), which can come out an ulp
// short of t_end (t_end = 0.11: 20 * (0.11 / 20) = 0.10999999999999999); the sample due at
// t_end was then taken there, and segregation.csv said t = 0.10999999999999999.
TEST_CASE("simulate: a sample due at t_end is taken at t_end, whatever rounding the chunk grid has") {
  Workspace ws("simulate_end_sample");
  ws.write("end.toml", R"(name = "end"
[system]
beads = 64
box = 8
[run]
t_end = 0.11
[observe.segregation]
interval = 0.055
relabellings = 19
tile = 2
figure = false
[output]
dir = "results"
)");
  const Result r = ws.run("simulate end.toml -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto rows = lines_of(read_all(ws.dir() / "results/segregation.csv"));
  REQUIRE_FALSE(rows.empty());
  CHECK_THAT(rows.back(), StartsWith("0.11,"));
  CHECK_THAT(r.out, Contains("segregation at t = 0.11:"));
}
