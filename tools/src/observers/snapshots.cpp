// [observe.snapshots]: bead configurations of the first run at given times
// (edmd::SnapshotObserver), as extended XYZ and the x-y projections like the paper's Fig. 5.

#include <algorithm>

#include <fmt/format.h>

#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/xyz.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {
namespace {

class Snapshots final : public SingleSceneObserver<edmd::SnapshotObserver> {
 public:
  Snapshots(FigureRequestOptions figure, std::vector<double> times, std::int64_t columns)
      : SingleSceneObserver(std::move(figure), "snapshot", true), times_(std::move(times)), columns_(columns) {}

  void start(const SimulateScene&, std::uint32_t) override {
    observer_ = std::make_unique<edmd::SnapshotObserver>(times_);
  }

  void write_outputs(const OutputContext& out) const override {
    const SimulateScene& scene = out.scene;
    const std::size_t n_species = scene.species_count();
    const auto& frames = observer_->frames();
    const XyzCell cell = xyz_cell(scene);
    std::string text;
    for (const auto& f : frames) text += xyz_frame(cell, f.time, f.beads, {{"run", "1"}});
    out.write_text("snapshots.xyz", text);
    std::vector<ProjectionPanel> panels;
    for (const auto& f : frames) {
      ProjectionPanel panel;
      panel.time = f.time;
      panel.by_species.resize(n_species);
      for (const auto& b : f.beads) panel.by_species[b.species].emplace_back(b.x, b.y);
      panels.push_back(std::move(panel));
    }
    const std::string title =
        fmt::format("{}: x-y projections, {} dark, {} white; {}", scene.name, scene.species_name(0),
                    n_species > 1 ? scene.species_name(1) : "-", physics_title(scene));
    if (!out.nothing_to_plot(figure(), "snapshots", !panels.empty(), "no snapshot time was reached"))
      out.render(figure(), "snapshots",
                 projection_script(figure().figure, "snapshots.png", title, scene.system.box,
                                   scene.system.restitution.species, panels, int(columns_)));
  }

  std::vector<std::string> summary(const SimulateScene&) const override {
    std::vector<std::string> times;
    for (const auto& f : observer_->frames()) times.push_back(fmt::format("{:.6g}", f.time));
    return {fmt::format("snapshots: {} frame{} (run 1) at t = {}", times.size(), times.size() == 1 ? "" : "s",
                        join(times))};
  }

 private:
  std::vector<double> times_;
  std::int64_t columns_;  ///< panels per row of the figure (0: about sqrt(frames))
};

class SnapshotsBinding final : public SingleObserverBinding {
 public:
  std::string name() const override { return "snapshots"; }

  TableSpec table() const override {
    return observer_table(
        name(), "bead configurations (species, position, velocity, id) as extended XYZ, and the x-y projection",
        {
            number_list_key("times", {0, 15, 30, 50, 80, 90}, Range::at_least(0), "time units",
                            "ascending snapshot times (the paper's Fig. 5: 0, 15, 30, 50, 80, 90), <= run.t_end"),
            integer_key("columns", 0, Range::between(0, 100), "", "figure panels per row; 0: about sqrt(frames)"),
        },
        1500, 1000, "the x-y projections (A dark, B white), one panel per time");
  }

  std::unique_ptr<SceneObserver> read(const SceneDocument& doc, SimulateScene& scene) const override {
    if (!doc.has("observe.snapshots")) return nullptr;
    std::vector<double> times = doc.numbers("observe.snapshots.times");
    const std::int64_t columns = doc.integer("observe.snapshots.columns");
    FigureRequestOptions figure = read_figure_request(doc, "observe.snapshots");
    if (times.empty())
      doc.fail("observe.snapshots.times", "key 'observe.snapshots.times' is empty: give at least one time");
    if (!std::is_sorted(times.begin(), times.end()))
      doc.fail("observe.snapshots.times", "key 'observe.snapshots.times' is out of range: allowed ascending times");
    if (times.back() > scene.t_end) drop_late_times(doc, scene, times);
    scene.resolved["observe.snapshots.times"] = times.empty() ? "[]" : format_value(times);
    if (times.empty()) return nullptr;
    return std::make_unique<Snapshots>(std::move(figure), std::move(times), columns);
  }

 private:
  // A scene's own times must fit its run; a shorter run asked for by a flag, or default
  // times (e.g. from --observe snapshots), drop those it does not reach (with a note).
  static void drop_late_times(const SceneDocument& doc, SimulateScene& scene, std::vector<double>& times) {
    const bool default_times = !doc.has("observe.snapshots.times");  // not in the file, no flag
    const std::string t_end_origin =
        default_times ? "the default observe.snapshots.times with run.t_end" : doc.origin("run.t_end");
    if (!default_times && t_end_origin.rfind("--", 0) != 0)
      doc.fail("observe.snapshots.times",
               fmt::format("key 'observe.snapshots.times' = {} is out of range: allowed times <= run.t_end = {}",
                           format_number(times.back()), format_number(scene.t_end)));
    std::vector<std::string> dropped;
    for (const double t : times)
      if (t > scene.t_end) dropped.push_back(format_number(t));
    std::erase_if(times, [&](double t) { return t > scene.t_end; });
    scene.notes.push_back(fmt::format("note: {} = {}: snapshots at t = {} dropped{}", t_end_origin,
                                      format_number(scene.t_end), join(dropped),
                                      times.empty() ? " (no snapshot left: [observe.snapshots] is off)" : ""));
  }
};

}  // namespace

const ObserverBinding& snapshots_binding() {
  static const SnapshotsBinding binding;
  return binding;
}

}  // namespace syncseg::tools
