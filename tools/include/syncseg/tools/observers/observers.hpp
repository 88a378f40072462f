#pragma once
// The observers of `syncseg simulate`, one binding each (binding.hpp), and what the
// subcommand does with them together: the schema's [observe.<name>] tables, the scene's
// observers read from them, and, over the runs, their construction, subscription,
// checkpoint, outputs and summary lines, each in observer_bindings()'s order.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "syncseg/tools/observers/binding.hpp"

namespace syncseg::tools {

/// Every binding, in the order of the schema, the checkpoint, the outputs and the summary.
const std::vector<const ObserverBinding*>& observer_bindings();
/// Their names (--observe's allowed values).
std::vector<std::string> observer_names();

/// The observers of one simulate scene: one slot per binding, in observer_bindings()'s
/// order; null where the scene does not ask for that observer.
class SceneObservers {
 public:
  /// Each binding reads its table of a checked document.
  static SceneObservers read(const SceneDocument& doc, SimulateScene& scene);

  bool any_figure() const noexcept;
  /// The observer of binding `name`; null when the scene does not ask for it.
  const SceneObserver* find(std::string_view name) const;

  /// Every observer afresh, for run `run`.
  void start(const SimulateScene& scene, std::uint32_t run);
  /// Subscribe them to run `run`'s simulation.
  void attach(const SimulateScene& scene, edmd::Simulation& sim, std::uint32_t run);
  /// Their part of a checkpoint, one place per binding (asked for or not); load reads it
  /// back after start(scene, run).
  void save(BinaryWriter& w) const;
  void load(const SimulateScene& scene, BinaryReader& r, std::uint32_t run);
  void write_outputs(const OutputContext& out) const;
  std::vector<std::string> summary(const SimulateScene& scene) const;

 private:
  std::vector<std::unique_ptr<SceneObserver>> slots_;  ///< aligned with observer_bindings()
};

/// The schema of a `syncseg simulate` scene whose species are `species`.
std::shared_ptr<const TableSpec> simulate_schema(const std::vector<std::string>& species);

/// A `syncseg simulate` scene and its observers, from a checked document.
struct SimulateSetup {
  SimulateScene scene;
  SceneObservers observers;
};
SimulateSetup read_simulate(const SceneDocument& doc);

}  // namespace syncseg::tools
