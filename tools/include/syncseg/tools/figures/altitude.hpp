#pragma once
// The altitude of beads against time with both plates' contact heights, as a gnuplot
// script: the paper's Fig. 1 (beads merging into one n = 1 trajectory) and Fig. 2 (the A
// and B orbits, out of phase). The script carries its data inline, so a kept script
// redraws the figure on its own.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace syncseg::tools {

struct AltitudeSeries {
  std::size_t species = 0;
  std::vector<std::pair<double, double>> points;  ///< (t, z)
};

struct AltitudePlot {
  std::string title;
  bool colour_by_species = false;  ///< false: a colour per bead (Fig. 1); true: per species (Fig. 2)
  std::int64_t width = 1200, height = 700;
  // The plates: bead-centre contact heights Γ sin ωt (bottom) and H + Γ sin ωt (top).
  double amplitude = 0.1, omega = 0.0, room = 0.5;
  double t_begin = 0.0, t_end = 1.0;
  std::vector<std::string> species_names;
  std::vector<AltitudeSeries> beads;
};

/// The gnuplot script; it writes to the gnuplot variable `outfile` if set (gnuplot -e),
/// else to `default_output`.
std::string altitude_plot_script(const AltitudePlot& plot, const std::string& default_output);

}  // namespace syncseg::tools
