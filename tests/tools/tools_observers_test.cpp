// The observer bindings of `syncseg simulate` (tools/observers/): each binding's table is in
// the schema once, its name is an --observe value, the scene asks for it by its table, its
// checkpoint place is read back whole (asked for or not), and a run checkpointed and resumed
// through the bindings ends with the same outputs and summary as the run straight through.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/observers/segregation.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/scene_flags.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

using namespace syncseg;
using namespace syncseg::tools;
namespace fs = std::filesystem;

namespace {

// Every observer, no figure; a small bilayer (the tables may come in any order).
const char* kAllObservers = R"(name = "bindings"
[observe.segregation]
relabellings = 19
interval = 0.05
figure = false
[observe.plate_phases]
figure = false
bins = 36
[observe.collision_angles]
figure = false
bins = 18
[observe.snapshots]
figure = false
times = [0, 0.25, 0.5]
[run]
t_end = 0.5
[system]
box = 12
beads = 100
)";

SceneDocument checked(const std::string& text) {
  static const auto schema = simulate_schema({"A", "B"});  // the document keeps a pointer to it
  SceneDocument doc = SceneDocument::from_string(text, "scene.toml");
  doc.check(*schema);
  return doc;
}

const TableSpec& table_named(const TableSpec& parent, const std::string& name) {
  const auto it =
      std::find_if(parent.tables.begin(), parent.tables.end(), [&](const TableSpec& t) { return t.name == name; });
  REQUIRE(it != parent.tables.end());
  return *it;
}

void run_to(edmd::Simulation& sim, double t) {
  while (sim.run_until(t, kEventsBetweenProgress) == edmd::RunStatus::Paused) {
  }
}

// Every file the observers write (no figures), by name, and their summary lines.
struct Written {
  std::map<std::string, std::string> files;
  std::vector<std::string> summary;
};

Written outputs_of(const SimulateScene& scene, const SceneObservers& observers, const std::string& where) {
  const fs::path dir = fs::temp_directory_path() / ("syncseg_observers_test_" + where);
  fs::remove_all(dir);
  Written w;
  {
    OutputBatch batch(dir);
    const Metadata metadata = {{"name", scene.name, ""}};
    const std::optional<fs::path> no_gnuplot;
    observers.write_outputs(OutputContext{scene, metadata, batch, no_gnuplot});
    for (const auto& path : batch.commit()) {
      std::ifstream in(path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      w.files[path.filename().string()] = text.str();
    }
  }
  fs::remove_all(dir);
  w.summary = observers.summary(scene);
  return w;
}

}  // namespace

TEST_CASE("observer bindings: names unique, each table in the simulate schema exactly once", "[tools]") {
  const auto& bindings = observer_bindings();
  REQUIRE(bindings.size() == 4);
  const std::vector<std::string> names = observer_names();
  CHECK(names == std::vector<std::string>{"snapshots", "collision_angles", "plate_phases", "segregation"});
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());

  const auto schema = simulate_schema({"A", "B"});
  const TableSpec& observe = table_named(*schema, "observe");
  // No [observe.*] table without a binding, and none of a binding twice.
  CHECK(observe.tables.size() == bindings.size());
  for (const auto* b : bindings) {
    INFO(b->name());
    CHECK(b->table().name == b->name());
    CHECK(b->table().optional);
    CHECK(std::count_if(observe.tables.begin(), observe.tables.end(),
                        [&](const TableSpec& t) { return t.name == b->name(); }) == 1);
    CHECK(b->table_path() == "observe." + b->name());
  }
  // The phase-diagram flavour: the segregation binding's [verdict] after [run], no observers.
  const auto sweep = simulate_scene_schema({"A", "B"}, SceneFlavour::PhaseDiagram, {verdict_table()});
  CHECK(table_named(*sweep, "verdict").keys.size() == verdict_table().keys.size());
  CHECK(table_named(*sweep, "observe").tables.empty());
}

TEST_CASE("observer bindings: --observe takes every binding's name, and a scene asks for each by its table",
          "[tools]") {
  SceneDocument doc = SceneDocument::from_string("[run]\nt_end = 100\n", "scene.toml");
  const auto schema = simulate_schema({"A", "B"});
  doc.check(*schema);
  apply_observe(doc, observer_names(), observer_names());
  doc.check(*schema);
  const SimulateSetup all = read_simulate(doc);
  for (const auto& name : observer_names()) {
    INFO(name);
    CHECK(all.observers.find(name) != nullptr);
  }
  CHECK(all.observers.any_figure());
  CHECK_THROWS_AS(apply_observe(doc, {"collision_angle"}, observer_names()), InputError);

  const SimulateSetup none = read_simulate(checked(""));
  for (const auto& name : observer_names()) CHECK(none.observers.find(name) == nullptr);
  CHECK_FALSE(none.observers.any_figure());
}

TEST_CASE("observer bindings: the checkpoint place of an observer not asked for is read back whole", "[tools]") {
  for (const auto* b : observer_bindings()) {
    INFO(b->name());
    BinaryWriter w;
    b->save_absent(w);
    w.put(std::uint32_t(7));  // what follows it in a checkpoint
    BinaryReader r(w.bytes());
    b->skip_absent(r);
    CHECK(r.get<std::uint32_t>() == 7);
    CHECK(r.done());
  }
  const SimulateSetup none = read_simulate(checked(""));
  BinaryWriter w;
  none.observers.save(w);
  // The format of the checkpoints written so far: three empty blobs and no segregation run.
  CHECK(w.bytes() == std::string(4 * sizeof(std::uint64_t), '\0'));
}

TEST_CASE("observer bindings: saved at a checkpoint and loaded, the observers end with the same outputs", "[tools]") {
  SimulateSetup straight = read_simulate(checked(kAllObservers));
  const SimulateScene& scene = straight.scene;
  straight.observers.start(scene, 0);
  edmd::Simulation a(scene.system);
  straight.observers.attach(scene, a, 0);
  run_to(a, 0.25);
  a.synchronise();
  run_to(a, 0.5);

  SimulateSetup first = read_simulate(checked(kAllObservers));
  first.observers.start(scene, 0);
  edmd::Simulation b(scene.system);
  first.observers.attach(scene, b, 0);
  run_to(b, 0.25);
  b.synchronise();
  BinaryWriter saved;
  first.observers.save(saved);
  std::ostringstream sim_bytes(std::ios::binary);
  b.save(sim_bytes);

  SimulateSetup resumed = read_simulate(checked(kAllObservers));
  resumed.observers.start(scene, 0);
  BinaryReader r(saved.bytes());
  resumed.observers.load(scene, r, 0);
  CHECK(r.done());
  BinaryWriter again;
  resumed.observers.save(again);
  CHECK(again.bytes() == saved.bytes());  // save, load, save: the same bytes
  edmd::Simulation c(scene.system);
  resumed.observers.attach(scene, c, 0);
  std::istringstream in(sim_bytes.str(), std::ios::binary);
  c.load(in);
  run_to(c, 0.5);

  const Written want = outputs_of(scene, straight.observers, "straight");
  const Written got = outputs_of(scene, resumed.observers, "resumed");
  // Every binding wrote something and said something.
  for (const char* file : {"snapshots.xyz", "collision_angles.csv", "plate_phases.csv", "segregation.csv",
                           "segregation_runs.csv", "segregation_fit.csv", "mobility.csv"})
    CHECK(want.files.count(file) == 1);
  CHECK(want.summary.size() >= 4);
  CHECK(got.files == want.files);
  CHECK(got.summary == want.summary);
}
