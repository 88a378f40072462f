#include "syncseg/tools/figures/simulate.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/gnuplot.hpp"

namespace syncseg::tools {
namespace {

std::string number(double x) { return std::isfinite(x) ? format_number(x) : "NaN"; }

// A data block; NaN y values become blank lines (gaps in a line plot).
std::string curve_block(const std::string& name, const std::vector<std::pair<double, double>>& points) {
  std::string s = fmt::format("${} << EOD\n", name);
  for (const auto& [x, y] : points) s += std::isfinite(y) ? number(x) + " " + number(y) + "\n" : "\n";
  return s + "EOD\n";
}

std::string error_block(const std::string& name, const std::vector<ErrorPoint>& points, bool positive_only) {
  std::string s = fmt::format("${} << EOD\n", name);
  for (const auto& p : points) {
    if (!std::isfinite(p.y) || (positive_only && !(p.x > 0.0 && p.y > 0.0))) continue;
    s += fmt::format("{} {} {}\n", number(p.x), number(p.y), std::isfinite(p.error) ? number(p.error) : "0");
  }
  return s + "EOD\n";
}

const char* extra_colour(std::size_t s) {
  static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  return colours[s % (sizeof colours / sizeof colours[0])];
}

std::string curve_clauses(const std::string& prefix, const std::vector<Curve>& curves, bool titles) {
  std::vector<std::string> clauses;
  for (std::size_t k = 0; k < curves.size(); ++k)
    clauses.push_back(fmt::format("${}{} using 1:2 with lines lw 2 dashtype {} lc rgb '{}' {}", prefix, k,
                                  curves[k].dashtype, curves[k].colour,
                                  titles ? "title " + gnuplot_string(curves[k].label) : "notitle"));
  return join(clauses, ", \\\n     ");
}

}  // namespace

std::string projection_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                              double box, const std::vector<std::string>& species,
                              const std::vector<ProjectionPanel>& panels, int columns) {
  const int n = int(panels.size());
  const int cols = columns > 0 ? std::min(columns, n) : std::max(1, int(std::ceil(std::sqrt(double(n)) - 1e-9)));
  const int rows = (n + cols - 1) / cols;
  std::string s = "# syncseg simulate figure: x-y projections of the beads (the paper's Fig. 5).\n";
  FigureOptions f = figure;
  s += figure_preamble(f, default_output, title);
  s += "unset title\n";
  for (int p = 0; p < n; ++p)
    for (std::size_t sp = 0; sp < panels[std::size_t(p)].by_species.size(); ++sp)
      s += curve_block(fmt::format("f{}s{}", p, sp), panels[std::size_t(p)].by_species[sp]);
  s += fmt::format("set multiplot layout {},{} title {}\n", rows, cols,
                   gnuplot_string(figure.title.empty() ? title : figure.title));
  s += "set size ratio -1\nunset key\n";
  s += fmt::format("set xrange [0:{0}]\nset yrange [0:{0}]\n", number(box));
  s += "set tics out nomirror scale 0.5\n";
  for (int p = 0; p < n; ++p) {
    const auto& panel = panels[std::size_t(p)];
    s += fmt::format("set title {}\n", gnuplot_string(fmt::format("t = {}", format_number(panel.time))));
    std::vector<std::string> clauses;
    for (std::size_t sp = 0; sp < panel.by_species.size(); ++sp) {
      std::string style;
      if (sp == 0) style = "fs solid 1.0 noborder lc rgb '#000000'";
      else if (sp == 1) style = "fc rgb '#ffffff' fs solid 1.0 border lc rgb '#000000'";
      else style = fmt::format("fs solid 1.0 noborder lc rgb '{}'", extra_colour(sp - 2));
      clauses.push_back(fmt::format("$f{}s{} using 1:2:(0.5) with circles {} title {}", p, sp, style,
                                    gnuplot_string(sp < species.size() ? species[sp] : "?")));
    }
    s += "plot " + join(clauses, ", \\\n     ") + "\n";
  }
  s += "unset multiplot\n";
  return s;
}

std::string collision_angle_script(const FigureOptions& figure, const std::string& default_output,
                                   const std::string& title, const std::vector<Curve>& density,
                                   const std::vector<Curve>& effective, double theta_max) {
  std::string s = "# syncseg simulate figure: collision-angle distributions and eps_eff(theta) (the paper's Fig. 4).\n";
  s += figure_preamble(figure, default_output, title);
  for (std::size_t k = 0; k < density.size(); ++k) s += curve_block(fmt::format("d{}", k), density[k].points);
  for (std::size_t k = 0; k < effective.size(); ++k) s += curve_block(fmt::format("e{}", k), effective[k].points);
  s += "set multiplot\n";
  s += "set xlabel 'collision angle θ between the horizontal and the line of centres (degrees)'\n";
  s += fmt::format("set ylabel 'probability density (1/degree)'\nset xrange [0:{}]\nset yrange [0:*]\n",
                   number(theta_max));
  s += "set key at graph 0.95, graph 0.30 right top box opaque width 1\nset grid lc rgb '#e4e4e4'\n";
  s += "plot " + curve_clauses("d", density, true) + "\n";
  // The inset: upper right.
  s += "unset title\nunset grid\nset origin 0.52, 0.40\nset size 0.45, 0.48\n";
  s += "set xlabel 'θ (degrees)' offset 0,0.5\nset ylabel 'ε_eff' offset 1.5,0\n"
       "set yrange [*:*]\n";
  s += "set xtics auto\nset key off\nset object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb '#ffffff' "
       "fillstyle solid 1.0\n";
  s += "plot " + curve_clauses("e", effective, false) + ", 1 with lines lw 1 dashtype 4 lc rgb '#888888' notitle\n";
  s += "unset multiplot\n";
  return s;
}

std::string plate_phase_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                               const std::vector<Curve>& curves) {
  std::string s = "# syncseg simulate figure: plate phases at the bead-plate impacts.\n";
  s += figure_preamble(figure, default_output, title);
  for (std::size_t k = 0; k < curves.size(); ++k) s += curve_block(fmt::format("c{}", k), curves[k].points);
  s += "set xlabel 'plate phase ω t at the impact (rad)'\nset ylabel 'probability density (1/rad)'\n";
  s += "set xrange [0:2*pi]\nset yrange [0:*]\n";
  s += "set xtics ('0' 0, 'π/2' pi/2, 'π' pi, '3π/2' 3*pi/2, '2π' 2*pi)\n";
  s += "set key top right\nset grid lc rgb '#e4e4e4'\n";
  std::vector<std::string> clauses;
  for (std::size_t k = 0; k < curves.size(); ++k)
    clauses.push_back(fmt::format("$c{} using 1:2 with steps lw 2 dashtype {} lc rgb '{}' title {}", k,
                                  curves[k].dashtype, curves[k].colour, gnuplot_string(curves[k].label)));
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
}

std::string length_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                          const std::vector<ErrorPoint>& points, const std::string& points_label,
                          const std::optional<PowerLawLine>& fit) {
  std::string s = "# syncseg simulate figure: the characteristic length L(t) (the paper's Fig. 6).\n";
  s += figure_preamble(figure, default_output, title);
  s += error_block("L", points, true);
  s += "set logscale xy\nset xlabel 't (time units)'\nset ylabel 'characteristic length L(t) (bead diameters)'\n";
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  for (const auto& p : points) {
    if (!(p.x > 0.0 && p.y > 0.0 && std::isfinite(p.y))) continue;
    const double lo = p.y - (std::isfinite(p.error) ? p.error : 0.0), hi = p.y + (std::isfinite(p.error) ? p.error : 0.0);
    x_lo = x_lo > 0 ? std::min(x_lo, p.x) : p.x, x_hi = std::max(x_hi, p.x);
    y_lo = y_lo > 0 ? std::min(y_lo, lo > 0 ? lo : p.y) : (lo > 0 ? lo : p.y), y_hi = std::max(y_hi, hi);
  }
  if (x_hi > 0.0) {
    const auto [lo, hi] = log_axis_range(x_lo, x_hi, 1.25);
    s += fmt::format("set xrange [{}:{}]\n", number(lo), number(hi));
  }
  if (y_hi > 0.0) {
    const auto [lo, hi] = log_axis_range(y_lo, y_hi, 1.3);
    s += fmt::format("set yrange [{}:{}]\n", number(lo), number(hi));
  }
  s += "set key top left\nset grid lc rgb '#e4e4e4'\nset mxtics 10\nset mytics 10\n";
  std::vector<std::string> clauses = {
      "$L using 1:2:3 with yerrorbars pt 7 ps 0.8 lc rgb '#000000' title " + gnuplot_string(points_label)};
  if (fit && fit->prefactor > 0.0 && fit->to > fit->from) {
    s += fmt::format("fit_a = {}\nfit_b = {}\n", number(fit->prefactor), number(fit->exponent));
    s += fmt::format("set samples 200\nfit_line(x) = (x >= {} && x <= {}) ? fit_a * x**fit_b : 1/0\n", number(fit->from),
                     number(fit->to));
    clauses.push_back("fit_line(x) with lines lw 2 dashtype 2 lc rgb '#c0392b' title " + gnuplot_string(fit->label));
  }
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
}

std::string mobility_script(const FigureOptions& figure, const std::string& default_output, const std::string& title,
                            const std::vector<ErrorPoint>& early, const std::vector<ErrorPoint>& late) {
  std::string s = "# syncseg simulate figure: mobility against the local order parameter (the paper's Fig. 6 inset).\n";
  s += figure_preamble(figure, default_output, title);
  s += error_block("early", early, false);
  s += error_block("late", late, false);
  s += "set xlabel 'local order parameter ψ'\nset ylabel 'mobility: mean horizontal kinetic energy'\n";
  s += "set xrange [-1:1]\nset yrange [0:*]\nset key top right\nset grid lc rgb '#e4e4e4'\n";
  s += "plot $early using 1:2:3 with yerrorlines pt 7 lw 2 lc rgb '#000000' title 'early stage', \\\n"
       "     $late using 1:2:3 with yerrorlines pt 5 lw 2 lc rgb '#9a9a9a' title 'late stage'\n";
  return s;
}

}  // namespace syncseg::tools
