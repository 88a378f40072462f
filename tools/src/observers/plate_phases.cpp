// [observe.plate_phases]: the plate phase omega t at bead-plate impacts, per species and
// plate, over every run (edmd::PlatePhaseObserver), with a histogram figure per species.

#include <cmath>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {
namespace {

using core::kNaN;

class PlatePhases final : public SingleSceneObserver<edmd::PlatePhaseObserver> {
 public:
  PlatePhases(FigureRequestOptions figure, int bins, double start)
      : SingleSceneObserver(std::move(figure), "plate-phase", false), bins_(bins), start_(start) {}

  void start(const SimulateScene& scene, std::uint32_t) override {
    observer_ = std::make_unique<edmd::PlatePhaseObserver>(scene.species_count(), bins_, start_);
  }

  void write_outputs(const OutputContext& out) const override {
    const SimulateScene& scene = out.scene;
    const auto& obs = *observer_;
    const double width = 2.0 * std::numbers::pi / obs.bins();
    CsvWriter csv(out.batch.stage("plate_phases.csv"),
                  out.with_columns("species; plate: bottom | top; bin; phase: bin centre, the plate phase "
                                   "omega t in [0, 2 pi) at the impact (rad); count: impacts (all runs, t >= "
                                   "start); density: count / (impacts of the species on that plate x bin "
                                   "width), 1/rad (nan: no impact of the species on that plate)"),
                  {"species", "plate", "bin", "phase", "count", "density"});
    for (std::size_t s = 0; s < scene.species_count(); ++s) {
      std::vector<Curve> curves;
      for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top}) {
        const auto& counts = obs.counts(s, plate);
        const std::int64_t total = std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
        const char* name = plate == core::Plate::Bottom ? "bottom" : "top";
        Curve c;
        c.label = fmt::format("{} plate ({} impacts)", name, total);
        c.dashtype = plate == core::Plate::Bottom ? 1 : 2;
        c.colour = plate == core::Plate::Bottom ? "#000000" : "#8c8c8c";
        for (int k = 0; k < obs.bins(); ++k) {
          const double dens = total > 0 ? double(counts[std::size_t(k)]) / (double(total) * width) : kNaN;
          csv.row(scene.species_name(s), name, k, (k + 0.5) * width, counts[std::size_t(k)], dens);
          c.points.emplace_back(k * width, dens);  // steps: drawn from each bin's left edge
        }
        if (!c.points.empty()) c.points.emplace_back(2.0 * std::numbers::pi, c.points.back().second);
        curves.push_back(std::move(c));
      }
      const std::string base = "plate_phases_" + scene.species_name(s);
      const std::string title = fmt::format(
          "{}: plate phases at the impacts of {} (ε = {}) for t >= {}; {}", scene.name, scene.species_name(s),
          format_number(scene.system.restitution.plate[s]), format_number(start_), physics_title(scene));
      bool impacts = false;
      for (const auto& c : curves)
        for (const auto& pt : c.points) impacts = impacts || std::isfinite(pt.second);
      if (!out.nothing_to_plot(figure(), base, impacts,
                               fmt::format("no impact of {} at t >= observe.plate_phases.start = {}",
                                           scene.species_name(s), format_number(start_))))
        out.render(figure(), base, plate_phase_script(figure().figure, base + ".png", title, curves));
    }
    csv.close();
  }

  std::vector<std::string> summary(const SimulateScene& scene) const override {
    std::int64_t total = 0;
    for (std::size_t s = 0; s < scene.species_count(); ++s)
      for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top})
        for (const auto c : observer_->counts(s, plate)) total += c;
    return {fmt::format("plate phases (t >= {}): {} impacts histogrammed", format_number(start_), total)};
  }

 private:
  int bins_;
  double start_;
};

class PlatePhasesBinding final : public SingleObserverBinding {
 public:
  std::string name() const override { return "plate_phases"; }

  TableSpec table() const override {
    return observer_table(
        name(), "histograms of the plate phase at bead-plate impacts, per species and plate",
        {
            integer_key("bins", 90, Range::between(2, 100000), "", "bins over the phase omega t in [0, 2 pi)"),
            number_key("start", 0.0, Range::at_least(0), "time units", "impacts before are ignored"),
        },
        1000, 650, "a histogram per species (both plates)");
  }

  std::unique_ptr<SceneObserver> read(const SceneDocument& doc, SimulateScene&) const override {
    if (!doc.has("observe.plate_phases")) return nullptr;
    const int bins = int(doc.integer("observe.plate_phases.bins"));
    const double start = doc.number("observe.plate_phases.start");
    return std::make_unique<PlatePhases>(read_figure_request(doc, "observe.plate_phases"), bins, start);
  }
};

}  // namespace

const ObserverBinding& plate_phases_binding() {
  static const PlatePhasesBinding binding;
  return binding;
}

}  // namespace syncseg::tools
