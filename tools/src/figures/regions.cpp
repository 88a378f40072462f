#include "syncseg/core/constants.hpp"
#include "syncseg/tools/figures/regions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

int shade_colour(Shade r) {
  switch (r) {
    case Shade::AllPS: return 0x404040;
    case Shade::GrayBand: return 0x8c8c8c;
    case Shade::FirstOnly: return 0xc8c8c8;
    case Shade::OtherOnly: return 0xcfdff0;
    case Shade::None: return 0xffffff;
  }
  return 0xffffff;
}

// Strips between neighbouring axis values: the curves are straight there, the region
// boundaries of a strip too; 8 keep a crossing of two species' curves within 1/8 of a step.
constexpr int kStripsPerStep = 8;

// One species' unique intervals at a fraction t of the way from point a to point b; with as
// many intervals at both, interpolated, else a's in a strip whose centre is nearer a.
std::vector<ps::GammaInterval> interpolated(const ps::SpeciesWindow& a, const ps::SpeciesWindow& b, double t,
                                            bool nearer_a) {
  if (a.unique.size() != b.unique.size()) return nearer_a ? a.unique : b.unique;
  std::vector<ps::GammaInterval> out = a.unique;
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].low.gamma = (1.0 - t) * a.unique[k].low.gamma + t * b.unique[k].low.gamma;
    out[k].high.gamma = (1.0 - t) * a.unique[k].high.gamma + t * b.unique[k].high.gamma;
  }
  return out;
}

ps::WindowMapPoint interpolated(const ps::WindowMapPoint& a, const ps::WindowMapPoint& b, double t, bool nearer_a) {
  ps::WindowMapPoint out = a;
  for (std::size_t s = 0; s < out.species.size(); ++s)
    out.species[s].unique = interpolated(a.species[s], b.species[s], t, nearer_a);
  return out;
}

// Every unique end of every species, in a fixed order (species, interval, low/high), clipped to [0, top].
std::vector<double> ends_of(const ps::WindowMapPoint& p, double top) {
  std::vector<double> out;
  for (const auto& w : p.species)
    for (const auto& u : w.unique)
      for (const double g : {u.low.gamma, u.high.gamma}) out.push_back(std::clamp(g, 0.0, top));
  return out;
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

Shade shade_of(const ps::WindowMapPoint& point, double gamma) {
  const ps::Region r = ps::classify(point, gamma);
  switch (r) {
    case ps::Region::AllPS: return Shade::AllPS;
    case ps::Region::None: return Shade::None;
    default: break;
  }
  // Some in PS: the gray band if every species not in PS is at or past its last unique end.
  const bool gray = std::all_of(point.species.begin(), point.species.end(), [&](const ps::SpeciesWindow& w) {
    const bool in = std::any_of(w.unique.begin(), w.unique.end(),
                                [&](const ps::GammaInterval& u) { return gamma > u.low.gamma && gamma < u.high.gamma; });
    return in || (!w.unique.empty() && gamma >= w.unique.back().high.gamma);
  });
  if (gray) return Shade::GrayBand;
  return r == ps::Region::FirstOnly ? Shade::FirstOnly : Shade::OtherOnly;
}

std::vector<ShadePolygon> shade_polygons(const ps::WindowMap& map, double top, bool log_scale, int strips) {
  std::vector<ShadePolygon> out;
  const auto& pts = map.points;
  if (pts.empty() || strips < 1) return out;
  std::vector<double> x;
  for (const auto& p : pts) x.push_back(p.axis_value);
  const auto edges = cell_edges(x, log_scale);
  const auto along = [&](double a, double b, double t) {
    return log_scale ? std::exp((1.0 - t) * std::log(a) + t * std::log(b)) : (1.0 - t) * a + t * b;
  };
  // One strip from (xa, pa) to (xb, pb): the ends pair up by their fixed order; between
  // consecutive ends (ordered at the strip's centre) a quadrilateral, shaded at its centre.
  const auto strip = [&](double xa, const ps::WindowMapPoint& pa, double xb, const ps::WindowMapPoint& pb,
                         const ps::WindowMapPoint& centre) {
    std::vector<double> ea = ends_of(pa, top), eb = ends_of(pb, top), ec = ends_of(centre, top);
    if (ea.size() != eb.size() || ea.size() != ec.size())
      throw std::logic_error("shade_polygons: a strip's edges have different window ends");  // counts are per strip
    std::vector<std::size_t> order(ec.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return ec[i] < ec[j]; });
    std::vector<double> la = {0.0}, lb = {0.0}, lc = {0.0};
    for (const std::size_t k : order) {
      la.push_back(ea[k]);
      lb.push_back(eb[k]);
      lc.push_back(ec[k]);
    }
    la.push_back(top);
    lb.push_back(top);
    lc.push_back(top);
    for (std::size_t k = 0; k + 1 < la.size(); ++k) {
      if (la[k + 1] <= la[k] && lb[k + 1] <= lb[k]) continue;  // empty band
      const Shade shade = shade_of(centre, 0.5 * (lc[k] + lc[k + 1]));
      if (shade == Shade::None) continue;
      // Merged with the band below when it has the same shade (fewer, larger polygons).
      if (!out.empty() && out.back().shade == shade && out.back().vertices.size() == 4 &&
          out.back().vertices[0].first == xa && out.back().vertices[2].first == xb &&
          out.back().vertices[3].second == la[k] && out.back().vertices[2].second == lb[k]) {
        out.back().vertices[2].second = lb[k + 1];
        out.back().vertices[3].second = la[k + 1];
        continue;
      }
      out.push_back({shade, {{xa, la[k]}, {xb, lb[k]}, {xb, lb[k + 1]}, {xa, la[k + 1]}}});
    }
  };
  // The outer half-steps: the first and last values' own windows.
  strip(edges.front(), pts.front(), x.front(), pts.front(), pts.front());
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    for (int j = 0; j < strips; ++j) {
      const double ta = double(j) / strips, tb = double(j + 1) / strips, tc = 0.5 * (ta + tb);
      const bool nearer_a = tc < 0.5;
      strip(along(x[i], x[i + 1], ta), interpolated(pts[i], pts[i + 1], ta, nearer_a), along(x[i], x[i + 1], tb),
            interpolated(pts[i], pts[i + 1], tb, nearer_a), interpolated(pts[i], pts[i + 1], tc, nearer_a));
    }
  strip(x.back(), pts.back(), edges.back(), pts.back(), pts.back());
  return out;
}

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

  // The shading: polygons bounded by the window ends (shade_polygons), behind the curves.
  int object = 0;
  for (const auto& poly : shade_polygons(map, top, plot.log_scale, kStripsPerStep)) {
    std::vector<std::string> at;
    for (const auto& [x, y] : poly.vertices) at.push_back(fmt::format("{},{}", format_number(x), format_number(y)));
    s += fmt::format("set object {} polygon from {} to {} fc rgb '#{:06x}' fillstyle solid 1.0 border lc rgb '#{:06x}' "
                     "lw 0.5 behind\n",
                     ++object, join(at, " to "), at.front(), shade_colour(poly.shade), shade_colour(poly.shade));
  }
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
  std::vector<std::string> clauses = {fmt::format("NaN with boxes fc rgb '#{:06x}' title {}",
                                                  shade_colour(Shade::AllPS),
                                                  gnuplot_string(species.size() > 1 ? "all species in PS" : "in PS"))};
  if (species.size() > 1) {
    clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", shade_colour(Shade::GrayBand),
                                  gnuplot_string("gray band: the others past their window's top")));
    clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", shade_colour(Shade::FirstOnly),
                                  gnuplot_string("only " + species.front() + " in PS (otherwise)")));
    clauses.push_back(fmt::format("NaN with boxes fc rgb '#{:06x}' title {}", shade_colour(Shade::OtherOnly),
                                  gnuplot_string(species.size() == 2 ? "only " + species[1] + " in PS (otherwise)"
                                                                     : "only others in PS (otherwise)")));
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
