// [observe.collision_angles]: the angle theta between the horizontal and the line of
// centres at bead-bead collisions, per species pair, over every run
// (edmd::CollisionAngleObserver), and eps_eff(theta), like the paper's Fig. 4.

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/figures/simulate.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {
namespace {

using core::kNaN;
constexpr double kDegree = 180.0 / std::numbers::pi;

// Pairs of species in the observer's order (a <= b).
std::vector<std::pair<std::size_t, std::size_t>> species_pairs(std::size_t n) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b) out.emplace_back(a, b);
  return out;
}

std::string pair_label(const SimulateScene& scene, std::size_t a, std::size_t b) {
  return scene.species_name(a) + "-" + scene.species_name(b);
}

// The paper's line styles: A-A solid, B-B dashed, A-B dotted.
Curve pair_style(std::size_t a, std::size_t b) {
  static const char* same_colours[] = {"#000000", "#555555", "#1f77b4", "#2ca02c"};
  static const char* cross_colours[] = {"#c0392b", "#9467bd", "#ff7f0e", "#8c564b"};
  Curve c;
  if (a == b) {
    c.dashtype = a == 0 ? 1 : (a == 1 ? 2 : int(3 + a));
    c.colour = same_colours[a % 4];
  } else {
    c.dashtype = 3;
    c.colour = cross_colours[(a + b - 1) % 4];
  }
  return c;
}

class CollisionAngles final : public SingleSceneObserver<edmd::CollisionAngleObserver> {
 public:
  CollisionAngles(FigureRequestOptions figure, edmd::CollisionAngleOptions options)
      : SingleSceneObserver(std::move(figure), "collision-angle", false), options_(options) {}

  void start(const SimulateScene& scene, std::uint32_t) override {
    observer_ = std::make_unique<edmd::CollisionAngleObserver>(scene.species_count(), options_);
  }

  void write_outputs(const OutputContext& out) const override {
    const SimulateScene& scene = out.scene;
    std::vector<Curve> density, effective;
    const double theta_max = write_csv(out, density, effective);
    const auto& obs = *observer_;
    const auto pairs = species_pairs(scene.species_count());
    const std::string title =
        fmt::format("{}: collision angles for t >= {} ({}); inset: ε_eff(θ) in bins of >= max(10, 1e-4 n) collisions",
                    scene.name, format_number(options_.start), physics_title(scene));
    std::int64_t collisions = 0;
    for (const auto& [a, b] : pairs) collisions += obs.total(obs.pair_index(a, b));
    if (!out.nothing_to_plot(figure(), "collision_angles", collisions > 0,
                             fmt::format("no pair collision at t >= observe.collision_angles.start = {}",
                                         format_number(options_.start))))
      out.render(figure(), "collision_angles",
                 collision_angle_script(figure().figure, "collision_angles.png", title, density, effective, theta_max));
  }

  std::vector<std::string> summary(const SimulateScene& scene) const override {
    const auto& obs = *observer_;
    std::vector<std::string> parts;
    for (const auto& [a, b] : species_pairs(scene.species_count())) {
      const std::size_t p = obs.pair_index(a, b);
      const std::int64_t held = obs.total_held(p);
      if (obs.total(p) == 0) {
        parts.push_back(fmt::format("{} none (n = 0)", pair_label(scene, a, b)));
        continue;
      }
      parts.push_back(fmt::format("{} {:.2f}° (n = {}{})", pair_label(scene, a, b), obs.mean_angle(p) * kDegree,
                                  obs.total(p), held ? fmt::format(", {} with a riding bead", held) : ""));
    }
    return {fmt::format("collision angles (t >= {}): mean θ {}", format_number(options_.start), join(parts))};
  }

 private:
  // collision_angles.csv; the curves of the figure, and the end of its theta axis.
  double write_csv(const OutputContext& out, std::vector<Curve>& density, std::vector<Curve>& effective) const {
    const SimulateScene& scene = out.scene;
    const auto& obs = *observer_;
    const auto pairs = species_pairs(scene.species_count());
    const double width = 0.5 * std::numbers::pi / obs.bins();
    CsvWriter csv(
        out.batch.stage("collision_angles.csv"),
        out.with_columns(
            "pair: the two species; bin; theta: bin centre, the angle between the "
            "horizontal plane and the line of centres (rad), theta_deg (degrees); count: "
            "collisions of that pair in the bin (all runs, t >= start); held: of count, those "
            "with a bead riding a plate (the plate takes part of the impulse); density: "
            "count / (total of the pair x bin width), 1/rad (nan: the pair never collided); eps_eff: mean ratio of the "
            "pair's horizontal kinetic energy after / before over the collisions not held "
            "(nan: none)"),
        {"pair", "bin", "theta", "theta_deg", "count", "held", "density", "eps_eff"});
    int last_bin = 0;  // the x range ends a little past the last collision
    for (const auto& [a, b] : pairs) {
      const auto& counts = obs.counts(obs.pair_index(a, b));
      for (int k = 0; k < obs.bins(); ++k)
        if (counts[std::size_t(k)] > 0) last_bin = std::max(last_bin, k);
    }
    const double theta_max = std::min(90.0, 5.0 * std::ceil((last_bin + 1.5) * width * kDegree / 5.0));
    for (const auto& [a, b] : pairs) {
      const std::size_t p = obs.pair_index(a, b);
      const auto& counts = obs.counts(p);
      const auto eff = obs.effective_restitution(p);
      const std::int64_t total = obs.total(p);
      Curve d = pair_style(a, b), e = pair_style(a, b);
      d.label = fmt::format("{} ({} collisions)", pair_label(scene, a, b), total);
      e.label = pair_label(scene, a, b);
      for (int k = 0; k < obs.bins(); ++k) {
        const double dens = total > 0 ? double(counts[std::size_t(k)]) / (double(total) * width) : kNaN;
        csv.row(pair_label(scene, a, b), k, obs.bin_centre(k), obs.bin_centre(k) * kDegree, counts[std::size_t(k)],
                obs.held(p)[std::size_t(k)], dens, eff[std::size_t(k)]);
        d.points.emplace_back(obs.bin_centre(k) * kDegree, dens / kDegree);
        // The inset shows the bins with enough collisions for a mean (the CSV has them all).
        const double free = double(counts[std::size_t(k)] - obs.held(p)[std::size_t(k)]);
        const bool enough = free >= std::max(10.0, 1e-4 * double(total));
        e.points.emplace_back(obs.bin_centre(k) * kDegree, enough ? eff[std::size_t(k)] : kNaN);
      }
      density.push_back(std::move(d));
      effective.push_back(std::move(e));
    }
    csv.close();
    return theta_max;
  }

  edmd::CollisionAngleOptions options_;
};

class CollisionAnglesBinding final : public SingleObserverBinding {
 public:
  std::string name() const override { return "collision_angles"; }

  TableSpec table() const override {
    const edmd::CollisionAngleOptions defaults;
    return observer_table(
        name(),
        "histograms of the angle theta between the horizontal and the line of centres at bead-bead collisions, "
        "per species pair, and the effective horizontal restitution eps_eff(theta) (the paper's Fig. 4)",
        {
            integer_key("bins", defaults.bins, Range::between(2, 100000), "", "bins over theta in [0, pi/2]"),
            number_key("start", defaults.start, Range::at_least(0), "time units", "collisions before are ignored"),
        },
        1100, 750, "the distributions with an eps_eff(theta) inset");
  }

  std::unique_ptr<SceneObserver> read(const SceneDocument& doc, SimulateScene&) const override {
    if (!doc.has("observe.collision_angles")) return nullptr;
    edmd::CollisionAngleOptions o{int(doc.integer("observe.collision_angles.bins")),
                                  doc.number("observe.collision_angles.start")};
    FigureRequestOptions figure = read_figure_request(doc, "observe.collision_angles");
    doc.validate_with([&] { o.validate(); });
    return std::make_unique<CollisionAngles>(std::move(figure), o);
  }
};

}  // namespace

const ObserverBinding& collision_angles_binding() {
  static const CollisionAnglesBinding binding;
  return binding;
}

}  // namespace syncseg::tools
