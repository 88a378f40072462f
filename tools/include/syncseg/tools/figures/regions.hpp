#pragma once
// The predicted PS regions in the Γ–axis plane (the paper's Fig. 7) as a gnuplot script:
// the Γ cells of each axis value shaded from ps::classify at their centres (every species
// in PS dark, only the first light gray, only others pale blue), each species' unique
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
  std::int64_t gamma_grid = 240;  ///< Γ cells per axis value
  double gamma_max = 0.0;         ///< top of the Γ axis; 0: 1.1 × the largest stable end or closed Γ_max
  /// gnuplot settings given just before the plot (e.g. tics at chosen values).
  std::string settings;
  /// Drawn over the regions: inline gnuplot data blocks, and the plot clauses that use them.
  std::string overlay_data;
  std::vector<std::string> overlay_clauses;
};

/// The script for `map` (its points' axis values ascending), species named `species`.
std::string regions_figure_script(const FigureOptions& figure, const RegionsPlot& plot, const ps::WindowMap& map,
                                  const std::vector<std::string>& species);

/// The Γ axis top regions_figure_script uses for `gamma_max` = 0.
double regions_gamma_top(const ps::WindowMap& map, double gamma_max);

}  // namespace syncseg::tools
