#pragma once
// The predicted PS regions in the Γ–axis plane (the paper's Fig. 7) as a gnuplot script:
// polygons between the window ends (every species in PS dark, the gray band mid gray, only
// the first in PS otherwise light gray, only others pale blue), each species' unique
// period-1 ends solid, its stable high end dotted and its closed forms dashed. Used by
// `syncseg windows-map` (the prediction alone) and `syncseg phase-diagram` (with the
// simulated verdicts drawn over it).

#include <cstdint>
#include <string>
#include <vector>

#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"

namespace syncseg::tools {

struct RegionsPlot {
  std::string comment;      ///< the script's first line (after "# ")
  std::string output_name;  ///< default output file, e.g. "fig7_map.png"
  std::string title;
  std::string axis_label;
  bool log_scale = true;    ///< of the axis
  std::int64_t gamma_grid = 240;  ///< kept for the scenes' key; the shading is polygons (shade_polygons)
  double gamma_max = 0.0;         ///< top of the Γ axis; 0: 1.1 × the largest stable end or closed Γ_max
  /// gnuplot settings given just before the plot (e.g. tics at chosen values).
  std::string settings;
  /// Drawn over the regions: inline gnuplot data blocks, and the plot clauses that use them.
  std::string overlay_data;
  std::vector<std::string> overlay_clauses;
};

/// A region's shade: ps::Region, with the gray band (some species in PS, every other past
/// its window's top: the paper's "B bifurcates, collisions with A drive it to one
/// attractor") apart from the rest of "only some in PS".
enum class Shade : std::uint8_t { AllPS, GrayBand, FirstOnly, OtherOnly, None };
Shade shade_of(const ps::WindowMapPoint& point, double gamma);

/// One shaded polygon, vertices (axis value, Γ) in order around it.
struct ShadePolygon {
  Shade shade = Shade::None;
  std::vector<std::pair<double, double>> vertices;
};

/// The shading as polygons bounded by the window ends (unique period-1 level). Between
/// neighbouring axis values, `strips` strips each; at a strip's edges every species' ends
/// are interpolated linearly in the plotted axis (in log on a log axis: where the curves
/// through the same samples are drawn) when the species has as many unique intervals at
/// both values, else taken from the nearer value (a step at the midpoint). Within a strip
/// the ends bound quadrilaterals, each shaded at its centre; Γ clipped to [0, top]; the
/// outer half-steps continue the first and last values. No polygon for Shade::None.
std::vector<ShadePolygon> shade_polygons(const ps::WindowMap& map, double top, bool log_scale, int strips);

/// The script for `map` (its points' axis values ascending), species named `species`.
std::string regions_figure_script(const FigureOptions& figure, const RegionsPlot& plot, const ps::WindowMap& map,
                                  const std::vector<std::string>& species);

/// The Γ axis top regions_figure_script uses for `gamma_max` = 0.
double regions_gamma_top(const ps::WindowMap& map, double gamma_max);

}  // namespace syncseg::tools
