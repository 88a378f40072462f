#include "syncseg/core/constants.hpp"
#include "syncseg/tools/figures/regions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"

namespace syncseg::tools {
namespace {

using core::kNaN;

const char* species_colour(std::size_t s) {
  static const char* colours[] = {"#c0392b", "#1f5fa8", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  return colours[s % (sizeof colours / sizeof colours[0])];
}

// Region shades: every species in PS dark, only the first light gray, only others pale blue.
int region_colour(ps::Region r) {
  switch (r) {
    case ps::Region::AllPS: return 0x404040;
    case ps::Region::FirstOnly: return 0xb4b4b4;
    case ps::Region::OtherOnly: return 0xcfdff0;
    case ps::Region::None: return 0xffffff;
  }
  return 0xffffff;
}

// Cell edges around each axis value: midpoints (geometric on a log axis).
std::vector<double> cell_edges(const std::vector<double>& x, bool log_scale) {
  std::vector<double> e(x.size() + 1);
  auto mid = [&](double a, double b) { return log_scale ? std::sqrt(a * b) : 0.5 * (a + b); };
  if (x.size() == 1) {
    e[0] = log_scale ? x[0] / 1.1 : x[0] - 0.5;
    e[1] = log_scale ? x[0] * 1.1 : x[0] + 0.5;
    return e;
  }
  for (std::size_t i = 1; i < x.size(); ++i) e[i] = mid(x[i - 1], x[i]);
  e[0] = log_scale ? x[0] * x[0] / e[1] : 2.0 * x[0] - e[1];
  e[x.size()] = log_scale ? x.back() * x.back() / e[x.size() - 1] : 2.0 * x.back() - e[x.size() - 1];
  return e;
}

}  // namespace

double regions_gamma_top(const ps::WindowMap& map, double gamma_max) {
  if (gamma_max > 0.0) return gamma_max;
  double top = 0.0;
  for (const auto& pt : map.points)
    for (const auto& w : pt.species) {
      if (w.stable) top = std::max(top, w.stable->high.gamma);
      top = std::max(top, w.closed.gamma_max);
    }
  return top > 0.0 ? 1.1 * top : 0.3;
}

std::string regions_figure_script(const FigureOptions& fig, const RegionsPlot& plot, const ps::WindowMap& map,
                                  const std::vector<std::string>& species) {
  const double top = regions_gamma_top(map, plot.gamma_max);
  const std::int64_t gamma_grid = plot.gamma_grid;
  std::vector<double> values;
  for (const auto& pt : map.points) values.push_back(pt.axis_value);
  std::string s = "# " + plot.comment + "\n";
  s += figure_preamble(fig, plot.output_name, plot.title);
  s += fmt::format("set xlabel {}\nset ylabel 'Γ (bead diameters)'\n", gnuplot_string(plot.axis_label));
  const auto edges = cell_edges(values, plot.log_scale);
  if (plot.log_scale) s += "set logscale x\n";
  s += fmt::format("set xrange [{}:{}]\nset yrange [0:{}]\n", format_number(edges.front()), format_number(edges.back()),
                   format_number(top));
  s += "set key below left Left reverse maxcols 4\nset style fill solid 1.0 noborder\nset grid front lc rgb '#888888'\n";

  // The shading: the Γ cells of each axis value classified at their centres, runs of one
  // region merged into one box; boxes overlap their neighbours slightly (no seams).
  s += "$cells << EOD\n";
  const double dy = top / double(gamma_grid);
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    const auto& pt = map.points[i];
    const double widen = 0.02 * (edges[i + 1] - edges[i]);
    std::int64_t k = 0;
    while (k < gamma_grid) {
      const ps::Region r = ps::classify(pt, (double(k) + 0.5) * dy);
      std::int64_t m = k + 1;
      while (m < gamma_grid && ps::classify(pt, (double(m) + 0.5) * dy) == r) ++m;
      if (r != ps::Region::None)
        s += fmt::format("{} {} {} {} {} {} {}\n", format_number(pt.axis_value), format_number(edges[i] - widen),
                         format_number(edges[i + 1] + widen), format_number(0.5 * double(k + m) * dy),
                         format_number(double(k) * dy), format_number(double(m) * dy), region_colour(r));
      k = m;
    }
  }
  s += "EOD\n";
  // The curves: per species, unique interval ends (solid), the stable high end (dotted), closed forms (dashed).
  std::size_t max_unique = 1;
  for (const auto& pt : map.points)
    for (const auto& w : pt.species) max_unique = std::max(max_unique, w.unique.size());
  for (std::size_t sp = 0; sp < species.size(); ++sp) {
    s += fmt::format("$species{} << EOD\n", sp);
    for (const auto& pt : map.points) {
      const auto& w = pt.species[sp];
      std::vector<std::string> fields = {format_number(pt.axis_value), csv_field(w.stable ? w.stable->high.gamma : kNaN),
                                         format_number(w.closed.gamma_min), format_number(w.closed.gamma_max)};
      for (std::size_t k = 0; k < max_unique; ++k) {
        fields.push_back(csv_field(k < w.unique.size() ? w.unique[k].low.gamma : kNaN));
        fields.push_back(csv_field(k < w.unique.size() ? w.unique[k].high.gamma : kNaN));
      }
      s += join(fields, " ");
      s += '\n';
    }
    s += "EOD\n";
  }
  s += plot.overlay_data;
  std::vector<std::string> clauses = {"$cells using 1:4:2:3:5:6:7 with boxxy fc rgb variable notitle"};
  clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", region_colour(ps::Region::AllPS),
                                gnuplot_string(species.size() > 1 ? "all species in PS" : "in PS")));
  if (species.size() > 1) {
    clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", region_colour(ps::Region::FirstOnly),
                                  gnuplot_string("only " + species.front() + " in PS")));
    clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", region_colour(ps::Region::OtherOnly),
                                  gnuplot_string(species.size() == 2 ? "only " + species[1] + " in PS"
                                                                     : "only others in PS")));
  }
  for (std::size_t sp = 0; sp < species.size(); ++sp) {
    const std::string c = species_colour(sp);
    const std::string& n = species[sp];
    for (std::size_t k = 0; k < max_unique; ++k) {
      clauses.push_back(fmt::format("$species{} using 1:{} with linespoints lw 2 pt 7 ps 0.5 lc rgb '{}' {}", sp,
                                    5 + 2 * k, c, k == 0 ? "title " + gnuplot_string(n + ": unique period-1 ends (exact)") : "notitle"));
      clauses.push_back(fmt::format("$species{} using 1:{} with linespoints lw 2 pt 7 ps 0.5 lc rgb '{}' notitle", sp,
                                    6 + 2 * k, c));
    }
    clauses.push_back(fmt::format("$species{} using 1:2 with lines lw 1.5 dashtype 3 lc rgb '{}' title {}", sp, c,
                                  gnuplot_string(n + ": stable high end (period doubling)")));
    clauses.push_back(fmt::format("$species{} using 1:3 with lines lw 1.5 dashtype 2 lc rgb '{}' title {}", sp, c,
                                  gnuplot_string(n + ": closed forms Γ_min, Γ_max")));
    clauses.push_back(fmt::format("$species{} using 1:4 with lines lw 1.5 dashtype 2 lc rgb '{}' notitle", sp, c));
  }
  for (const auto& c : plot.overlay_clauses) clauses.push_back(c);
  s += plot.settings;
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
}

}  // namespace syncseg::tools
