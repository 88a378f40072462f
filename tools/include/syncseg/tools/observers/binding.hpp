#pragma once
// One binding per edmd observer (edmd/observers/*.hpp) that `syncseg simulate` offers: the
// observer's [observe.<name>] table, what a scene asks of it (read and validated from that
// table), its edmd observer(s) over the runs, its part of the checkpoint, its CSV/XYZ/figure
// outputs and its summary lines. Adding an observer means its edmd file and one file in
// tools/src/observers/ (and its line in observer_bindings()).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/xyz.hpp"
#include "syncseg/tools/run/checkpoint.hpp"
#include "syncseg/tools/scene/schema.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {

/// Where the observers write at the end of a simulate.
struct OutputContext {
  const SimulateScene& scene;
  const Metadata& metadata;  ///< the output headers
  OutputBatch& batch;
  const std::optional<std::filesystem::path>& gnuplot;  ///< empty: no figures

  /// The output headers with a "columns" line.
  Metadata with_columns(const std::string& columns) const;
  /// Stage `name` with `text` as its bytes.
  void write_text(const std::string& name, const std::string& text) const;
  /// A figure with nothing to plot (a run too short for its observable, or an observable
  /// that starts after the end) is left out with a note on stderr; gnuplot would refuse it
  /// and lose the run. True when so (the figure is to be left out; its CSV is written).
  bool nothing_to_plot(const FigureRequestOptions& fig, const std::string& base, bool has_data,
                       const std::string& why) const;
  /// Draw `base`.png from `script` (nothing without gnuplot or with the figure off).
  void render(const FigureRequestOptions& fig, const std::string& base, const std::string& script) const;
};

/// "<beads> beads, L = .., H = .., Γ = .., f = ..": the physics in a figure title.
std::string physics_title(const SimulateScene& scene);
/// The scene's box and species, for extended XYZ frames.
XyzCell xyz_cell(const SimulateScene& scene);

/// One observer a scene asks for: its options (from its table), its edmd observer(s) over
/// the runs, and what they become at the end.
class SceneObserver {
 public:
  explicit SceneObserver(FigureRequestOptions figure) : figure_(std::move(figure)) {}
  virtual ~SceneObserver() = default;
  SceneObserver(const SceneObserver&) = delete;
  SceneObserver& operator=(const SceneObserver&) = delete;

  const FigureRequestOptions& figure() const noexcept { return figure_; }
  /// Its edmd observer(s) afresh, for a simulate at run `run` (0-based).
  virtual void start(const SimulateScene& scene, std::uint32_t run) = 0;
  /// Subscribes it to run `run`'s simulation.
  virtual void attach(const SimulateScene& scene, edmd::Simulation& sim, std::uint32_t run) = 0;
  /// Its part of the checkpoint; load reads it back (after start(scene, run)).
  virtual void save(BinaryWriter& w) const = 0;
  virtual void load(const SimulateScene& scene, BinaryReader& r, std::uint32_t run) = 0;
  /// Its CSV, XYZ and figures, staged in out.batch.
  virtual void write_outputs(const OutputContext& out) const = 0;
  /// Its lines of the summary (unindented, one finding each).
  virtual std::vector<std::string> summary(const SimulateScene& scene) const = 0;
  /// Its edmd observer of run `run` (null when it has none yet): what the Python module reads
  /// a scene's observers' data from.
  virtual const edmd::Observer* edmd_observer(std::uint32_t run) const = 0;

 private:
  FigureRequestOptions figure_;
};

class ObserverBinding {
 public:
  virtual ~ObserverBinding() = default;
  /// Its name in [observe.<name>] and in --observe.
  virtual std::string name() const = 0;
  /// Its table (named name(), optional) in the simulate schema.
  virtual TableSpec table() const = 0;
  /// What a checked document asks of it; null when the scene does not ask for it. Errors
  /// are InputError at the key; notes go to scene.notes, resolved values to scene.resolved.
  virtual std::unique_ptr<SceneObserver> read(const SceneDocument& doc, SimulateScene& scene) const = 0;
  /// Its place in a checkpoint when the scene does not ask for it: written, and read past.
  virtual void save_absent(BinaryWriter& w) const = 0;
  virtual void skip_absent(BinaryReader& r) const = 0;
  /// "observe.<name>"
  std::string table_path() const { return "observe." + name(); }
};

/// An observer's [observe.<name>] table (optional): its own keys, then figure_request_keys.
TableSpec observer_table(std::string name, std::string help, std::vector<KeySpec> keys, std::int64_t figure_width,
                         std::int64_t figure_height, const std::string& figure_what);

/// An edmd observer's bytes, for a checkpoint (empty for none).
std::string observer_blob(const edmd::Observer* o);
/// Load `blob` into `o` (nothing for none); InputError naming `what` when it does not load.
void load_observer_blob(edmd::Observer* o, const std::string& blob, const char* what);

/// A SceneObserver of one edmd observer that every run feeds in turn (or the first run only).
template <class Observer>
class SingleSceneObserver : public SceneObserver {
 public:
  SingleSceneObserver(FigureRequestOptions figure, const char* what, bool first_run_only)
      : SceneObserver(std::move(figure)), what_(what), first_run_only_(first_run_only) {}
  void attach(const SimulateScene&, edmd::Simulation& sim, std::uint32_t run) override {
    if (observer_ && (run == 0 || !first_run_only_)) sim.add_observer(observer_.get());
  }
  void save(BinaryWriter& w) const override { w.put_string(observer_blob(observer_.get())); }
  void load(const SimulateScene&, BinaryReader& r, std::uint32_t) override {
    load_observer_blob(observer_.get(), r.get_string(), what_);
  }
  const edmd::Observer* edmd_observer(std::uint32_t run) const override {
    return run == 0 || !first_run_only_ ? observer_.get() : nullptr;
  }

 protected:
  std::unique_ptr<Observer> observer_;

 private:
  const char* what_;  ///< its name in a refusal to load ("the <what> data do not load")
  bool first_run_only_;
};

/// The binding of a SingleSceneObserver: its checkpoint place is one blob, empty when absent.
class SingleObserverBinding : public ObserverBinding {
 public:
  void save_absent(BinaryWriter& w) const override { w.put_string(""); }
  void skip_absent(BinaryReader& r) const override { (void)r.get_string(); }
};

}  // namespace syncseg::tools
