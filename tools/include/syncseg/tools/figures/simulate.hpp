#pragma once
// The gnuplot scripts of `syncseg simulate` (data inline, drawing to the gnuplot variable
// `outfile`): the x-y projections like the paper's Fig. 5, the collision-angle
// distributions with the eps_eff(theta) inset like Fig. 4, plate-phase histograms, and
// L(t) with error bars and the mobility against psi like Fig. 6.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "syncseg/tools/scene/ps_scene.hpp"

namespace syncseg::tools {

struct ProjectionPanel {
  double time = 0.0;
  std::vector<std::vector<std::pair<double, double>>> by_species;  ///< (x, y) of each species' beads
};

/// One panel per time: species 0 dark filled circles, species 1 white circles with an
/// outline, further species in colours; radius 0.5, the box [0, L]².
std::string projection_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                              double box, const std::vector<std::string>& species,
                              const std::vector<ProjectionPanel>& panels, int columns);

struct Curve {
  std::string label;
  std::vector<std::pair<double, double>> points;  ///< NaN y: a gap
  int dashtype = 1;
  std::string colour = "#000000";
};

/// Fig. 4: the distributions of theta (degrees, up to theta_max) with an inset of eps_eff(theta).
std::string collision_angle_script(const FigureOptions& figure, const std::string& default_output,
                                   const std::string& title, const std::vector<Curve>& density,
                                   const std::vector<Curve>& effective, double theta_max);

/// Phase histograms (density against the plate phase, rad) of both plates.
std::string plate_phase_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                               const std::vector<Curve>& curves);

struct ErrorPoint {
  double x = 0.0, y = 0.0, error = 0.0;  ///< error NaN: no bar
};

struct PowerLawLine {
  double prefactor = 0.0, exponent = 0.0, from = 0.0, to = 0.0;
  std::string label;
};

/// Fig. 6: L(t) on log-log axes with error bars, and the fitted power law.
std::string length_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                          const std::vector<ErrorPoint>& points, const std::string& points_label,
                          const std::optional<PowerLawLine>& fit);

/// Fig. 6's left inset: the mobility against psi, early (black) and late (grey).
std::string mobility_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                            const std::vector<ErrorPoint>& early, const std::vector<ErrorPoint>& late);

}  // namespace syncseg::tools
