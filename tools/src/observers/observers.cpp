#include "syncseg/tools/observers/observers.hpp"

namespace syncseg::tools {

// The bindings, each defined in its own file of this folder. Adding an observer is its
// edmd file, its binding file here, and its line in this declaration and this list (and
// in tools/CMakeLists.txt): an explicit list, since a static library drops objects that
// would register themselves.
const ObserverBinding& snapshots_binding();
const ObserverBinding& collision_angles_binding();
const ObserverBinding& plate_phases_binding();
const ObserverBinding& segregation_binding();

const std::vector<const ObserverBinding*>& observer_bindings() {
  static const std::vector<const ObserverBinding*> bindings = {&snapshots_binding(), &collision_angles_binding(),
                                                               &plate_phases_binding(), &segregation_binding()};
  return bindings;
}

std::vector<std::string> observer_names() {
  std::vector<std::string> names;
  for (const auto* b : observer_bindings()) names.push_back(b->name());
  return names;
}

SceneObservers SceneObservers::read(const SceneDocument& doc, SimulateScene& scene) {
  SceneObservers observers;
  for (const auto* b : observer_bindings()) observers.slots_.push_back(b->read(doc, scene));
  return observers;
}

bool SceneObservers::any_figure() const noexcept {
  for (const auto& o : slots_)
    if (o && o->figure().enabled) return true;
  return false;
}

const SceneObserver* SceneObservers::find(std::string_view name) const {
  for (std::size_t k = 0; k < slots_.size(); ++k)
    if (observer_bindings()[k]->name() == name) return slots_[k].get();
  return nullptr;
}

void SceneObservers::start(const SimulateScene& scene, std::uint32_t run) {
  for (const auto& o : slots_)
    if (o) o->start(scene, run);
}

void SceneObservers::attach(const SimulateScene& scene, edmd::Simulation& sim, std::uint32_t run) {
  for (const auto& o : slots_)
    if (o) o->attach(scene, sim, run);
}

void SceneObservers::save(BinaryWriter& w) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k])
      slots_[k]->save(w);
    else
      observer_bindings()[k]->save_absent(w);
  }
}

void SceneObservers::load(const SimulateScene& scene, BinaryReader& r, std::uint32_t run) {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k])
      slots_[k]->load(scene, r, run);
    else
      observer_bindings()[k]->skip_absent(r);
  }
}

void SceneObservers::write_outputs(const OutputContext& out) const {
  for (const auto& o : slots_)
    if (o) o->write_outputs(out);
}

std::vector<std::string> SceneObservers::summary(const SimulateScene& scene) const {
  std::vector<std::string> lines;
  for (const auto& o : slots_)
    if (o)
      for (auto& line : o->summary(scene)) lines.push_back(std::move(line));
  return lines;
}

std::shared_ptr<const TableSpec> simulate_schema(const std::vector<std::string>& species) {
  std::vector<TableSpec> tables;
  for (const auto* b : observer_bindings()) tables.push_back(b->table());
  return simulate_scene_schema(species, SceneFlavour::Simulate, tables);
}

SimulateSetup read_simulate(const SceneDocument& doc) {
  SimulateSetup setup;
  setup.scene = read_simulate_scene(doc, SceneFlavour::Simulate,
                                    [&](SimulateScene& scene) { setup.observers = SceneObservers::read(doc, scene); });
  return setup;
}

}  // namespace syncseg::tools
