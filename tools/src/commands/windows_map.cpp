// `syncseg windows-map`: the exact PS windows continued over one axis (f, H or g) for
// each species (ps::window_map), written as one CSV row per axis value, with
//  * [observe.figure]: the predicted regions of the paper's Fig. 7 in the Γ–axis plane
//    (shaded from ps::classify on a Γ grid: every species in PS, only the first, ...), the
//    exact window ends drawn, the closed forms dashed beside them;
//  * [observe.closed_form_error]: how far the closed forms are from the exact ends, as a
//    function of Γω²/g (CSV and a log–log PNG), with the measured convergence rates.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/figures/regions.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace syncseg::tools {
namespace {

using Clock = std::chrono::steady_clock;
using core::kNaN;
const std::vector<std::string> kObservables = {"figure", "closed_form_error"};
constexpr double kMaxAxisValues = 1e5;

}  // namespace

const TableSpec& windows_map_scene_schema() {
  static const TableSpec schema = [] {
    TableSpec root;
    root.keys = ps_root_keys("syncseg windows-map");
    TableSpec axis = table_spec(
        "axis", "the axis the windows are continued over; its parameter's own key is then ignored",
        {
            string_key("name", "f", Range::one_of({"f", "H", "g", "eps"}),
                       "f: drive.frequency, H: gap.H, g: gravity, eps: every species' restitution (use one species)"),
            string_key("spacing", "log", Range::one_of({"log", "linear", "list"}),
                       "log or linear: count values from `from` to `to`; list: the values in `values`"),
            number_key("from", 20.0, Range::at_least(0), "", "first value (log spacing: > 0)"),
            number_key("to", 1000.0, Range::at_least(0), "", "last value"),
            integer_key("count", 40, Range::between(1, kMaxAxisValues), "", "number of values (log, linear)"),
            number_list_key("values", {}, Range::at_least(0), "", "the values (spacing = \"list\")"),
        });
    TableSpec figure = table_spec("figure",
                                  "a PNG like the paper's Fig. 7: predicted PS regions in the Gamma-axis plane "
                                  "(unique period-1 level), exact ends solid, closed forms dashed",
                                  figure_keys(1100, 800), true);
    figure.keys.push_back(integer_key("gamma_grid", 240, Range::between(10, 10000), "",
                                      "unused since the shading became polygons between the window ends (accepted for older scenes)"));
    figure.keys.push_back(number_key("gamma_max", 0.0, Range::at_least(0), "bead diameters",
                                     "top of the Gamma axis; 0 for 1.1 x the largest stable end"));
    TableSpec closed = table_spec("closed_form_error",
                                  "closed_forms.csv: exact/closed - 1 at each window end against Gamma omega^2 / g, "
                                  "and a log-log PNG of it",
                                  figure_keys(1000, 750), true);
    closed.keys.push_back(boolean_key("png", true, "also draw closed_form_error.png (needs gnuplot)"));
    TableSpec observe = table_spec("observe", "what to draw: each table present is one output", {});
    observe.tables = {figure, closed};
    root.tables = {ps_drive_table(false), ps_gap_table(), ps_species_table({"A"}), axis, ps_window_table(), observe,
                   ps_output_table(false)};
    return root;
  }();
  return schema;
}

namespace {

struct MapFlags {
  std::string scene;
  std::vector<std::string> observe;
  bool quiet = false, scene_keys = false;
  SceneFlags keys;  ///< the flags that set scene keys
};

struct AxisSpec {
  ps::MapAxis axis = ps::MapAxis::Frequency;
  std::string name = "f", spacing = "log";
  std::vector<double> values;
  bool log_scale = true;
  std::string label() const {
    switch (axis) {
      case ps::MapAxis::Frequency: return "f (1/time unit)";
      case ps::MapAxis::Room: return "H (bead diameters)";
      case ps::MapAxis::Gravity: return "g (bead diameters per time unit^2)";
      case ps::MapAxis::Restitution: return "eps (bead-plate restitution)";
    }
    return name;
  }
};

AxisSpec read_axis(const SceneDocument& doc, const ps::OrbitParams& base) {
  AxisSpec a;
  a.name = doc.string("axis.name");
  a.spacing = doc.string("axis.spacing");
  a.axis = a.name == "f"   ? ps::MapAxis::Frequency
           : a.name == "H" ? ps::MapAxis::Room
           : a.name == "g" ? ps::MapAxis::Gravity
                           : ps::MapAxis::Restitution;
  const char* param_key = a.axis == ps::MapAxis::Frequency ? "drive.frequency"
                          : a.axis == ps::MapAxis::Room    ? "gap.H"
                          : a.axis == ps::MapAxis::Gravity ? "gravity"
                                                           : "restitution";
  // Each value must make valid parameters; errors point at the key that gave it.
  auto check = [&](double x, const std::string& key) {
    ps::OrbitParams p = base;
    switch (a.axis) {
      case ps::MapAxis::Frequency: p.frequency = x; break;
      case ps::MapAxis::Room: p.room = x; break;
      case ps::MapAxis::Gravity: p.gravity = x; break;
      case ps::MapAxis::Restitution: p.restitution = x; break;
    }
    doc.validate_with([&] { p.validate(); }, {{param_key, key}});
  };
  if (a.spacing == "list") {
    a.values = doc.numbers("axis.values");
    if (a.values.empty()) doc.fail("axis.values", "key 'axis.values' is empty: spacing = \"list\" needs at least one value");
    for (std::size_t i = 0; i < a.values.size(); ++i) check(a.values[i], fmt::format("axis.values[{}]", i));
    std::sort(a.values.begin(), a.values.end());
    a.values.erase(std::unique(a.values.begin(), a.values.end()), a.values.end());
    a.log_scale = a.values.front() > 0.0 && a.values.back() / a.values.front() >= 10.0;
    return a;
  }
  const double from = doc.number("axis.from"), to = doc.number("axis.to");
  const auto count = doc.integer("axis.count");
  check(from, "axis.from");
  check(to, "axis.to");
  a.log_scale = a.spacing == "log";
  if (a.log_scale)
    for (const auto& [key, x] : {std::pair{"axis.from", from}, std::pair{"axis.to", to}})
      if (!(x > 0.0)) doc.fail_out_of_range(key, format_number(x), "> 0 with spacing = \"log\"");
  for (std::int64_t i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : double(i) / double(count - 1);
    double x = a.log_scale ? std::exp(std::log(from) + t * (std::log(to) - std::log(from))) : from + t * (to - from);
    if (i == count - 1) x = to;  // exactly
    if (i == 0) x = from;
    a.values.push_back(x);
  }
  std::sort(a.values.begin(), a.values.end());
  a.values.erase(std::unique(a.values.begin(), a.values.end()), a.values.end());
  return a;
}

// ---- the closed-form comparison -------------------------------------------------------

struct ClosedFormRow {
  double axis_value = 0.0;
  std::string species;
  std::string end;  // gamma_min | gamma_max_unique | gamma_max_stable
  double exact = kNaN, closed = kNaN, error = kNaN;
  double relative() const { return exact / closed - 1.0; }
  double x = kNaN;  // Γω²/g at the exact end
};

const char* kEnds[] = {"gamma_min", "gamma_max_unique", "gamma_max_stable"};

std::vector<ClosedFormRow> closed_form_rows(const ps::WindowMap& map) {
  std::vector<ClosedFormRow> rows;
  for (const auto& point : map.points)
    for (const auto& w : point.species) {
      const ps::OrbitParams p = with_restitution(point.params, w.species.restitution);
      auto add = [&](const char* end, const ps::WindowEnd& e, double closed) {
        ClosedFormRow r;
        r.axis_value = point.axis_value;
        r.species = w.species.name;
        r.end = end;
        r.exact = e.gamma;
        r.closed = closed;
        r.error = e.error;
        r.x = peak_acceleration_over_g(p, e.gamma);
        rows.push_back(r);
      };
      // Only ends of the kind the closed form describes: the fold at Γ_min; the fold of the
      // other branch (or the pitchfork, at g = 0) at the unique level's Γ_max.
      if (w.stable && w.stable->low.kind == ps::BoundaryKind::Fold) add(kEnds[0], w.stable->low, w.closed.gamma_min);
      if (!w.unique.empty()) {
        const auto& high = w.unique.back().high;
        if (high.kind == ps::BoundaryKind::OtherBranchFold || high.kind == ps::BoundaryKind::Pitchfork)
          add(kEnds[1], high, w.closed.gamma_max);
      }
      if (w.stable && w.stable->high.kind != ps::BoundaryKind::RangeEnd) add(kEnds[2], w.stable->high, w.closed.gamma_max);
    }
  return rows;
}

// Least-squares slope of ln|rel| against ln(Γω²/g) over the upper half of the x range,
// ignoring values at the rounding floor. NaN with fewer than 3 usable points.
double convergence_slope(const std::vector<ClosedFormRow>& rows, const std::string& species, const std::string& end) {
  std::vector<std::pair<double, double>> pts;
  for (const auto& r : rows)
    if (r.species == species && r.end == end && std::isfinite(r.x) && r.x > 0.0 && std::abs(r.relative()) > 1e-12)
      pts.emplace_back(std::log(r.x), std::log(std::abs(r.relative())));
  if (pts.size() < 6) return kNaN;
  std::sort(pts.begin(), pts.end());
  pts.erase(pts.begin(), pts.begin() + std::ptrdiff_t(pts.size() / 2));
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : pts) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = double(pts.size());
  const double den = n * sxx - sx * sx;
  return den > 0.0 ? (n * sxy - sx * sy) / den : kNaN;
}

// ---- CSV -----------------------------------------------------------------------------

std::string intervals_text(const std::vector<ps::GammaInterval>& unique) {
  std::vector<std::string> parts;
  for (const auto& u : unique) parts.push_back(fmt::format("{}-{}", format_number(u.low.gamma), format_number(u.high.gamma)));
  return join(parts, ";");
}

void write_map_csv(const std::filesystem::path& path, Metadata metadata, const AxisSpec& axis, const ps::WindowMap& map,
                   const std::vector<PsSpecies>& species) {
  metadata.push_back({"columns",
                      fmt::format("{}: the axis value; per species S: S_stable_low/high (level 1) with the kind of "
                                  "each end, S_unique_low/high (the first interval's low end, the last one's high "
                                  "end), S_unique_intervals (every unique period-1 interval, low-high;...), "
                                  "S_closed_min/max (the closed forms), S_*_accel (Gamma omega^2/g at that end), "
                                  "S_max_error (largest boundary error in Gamma); nan where there is no window",
                                  axis.name),
                      ""});
  std::vector<std::string> columns = {axis.name};
  for (const auto& s : species)
    for (const char* c : {"stable_low", "stable_low_kind", "stable_high", "stable_high_kind", "unique_low",
                          "unique_high", "unique_high_kind", "unique_intervals", "closed_min", "closed_max",
                          "stable_low_accel", "stable_high_accel", "unique_high_accel", "max_error"})
      columns.push_back(s.name + "_" + c);
  CsvWriter csv(path, metadata, columns);
  for (const auto& point : map.points) {
    std::vector<std::string> line = {csv_field(point.axis_value)};
    for (const auto& w : point.species) {
      const ps::OrbitParams p = with_restitution(point.params, w.species.restitution);
      const bool s = w.stable.has_value(), u = !w.unique.empty();
      auto num = [&](double x) { line.push_back(csv_field(x)); };
      auto text = [&](const std::string& t) { line.push_back(csv_field(std::string_view(t))); };
      num(s ? w.stable->low.gamma : kNaN);
      text(s ? kind_code(w.stable->low.kind) : "");
      num(s ? w.stable->high.gamma : kNaN);
      text(s ? kind_code(w.stable->high.kind) : "");
      num(u ? w.unique.front().low.gamma : kNaN);
      num(u ? w.unique.back().high.gamma : kNaN);
      text(u ? kind_code(w.unique.back().high.kind) : "");
      text(intervals_text(w.unique));
      num(w.closed.gamma_min);
      num(w.closed.gamma_max);
      num(s ? peak_acceleration_over_g(p, w.stable->low.gamma) : kNaN);
      num(s ? peak_acceleration_over_g(p, w.stable->high.gamma) : kNaN);
      num(u ? peak_acceleration_over_g(p, w.unique.back().high.gamma) : kNaN);
      num(w.max_error);
    }
    csv.row_fields(line);
  }
  csv.close();
}

void write_closed_csv(const std::filesystem::path& path, Metadata metadata, const AxisSpec& axis,
                      const std::vector<ClosedFormRow>& rows) {
  metadata.push_back({"columns",
                      fmt::format("{}: the axis value; species; end: gamma_min (the fold, vs the closed Gamma_min), "
                                  "gamma_max_unique (the unique period-1 high end, vs Gamma_max), gamma_max_stable "
                                  "(the stable high end, a period doubling, vs Gamma_max); exact, error (bound in "
                                  "Gamma), closed_form; relative_difference = exact/closed - 1; "
                                  "gamma_omega2_over_g: Gamma omega^2 / g at the exact end",
                                  axis.name),
                      ""});
  CsvWriter csv(path, metadata,
                {axis.name, "species", "end", "exact", "error", "closed_form", "relative_difference", "gamma_omega2_over_g"});
  for (const auto& r : rows) csv.row(r.axis_value, r.species, r.end, r.exact, r.error, r.closed, r.relative(), r.x);
  csv.close();
}

// ---- figures -------------------------------------------------------------------------

std::string map_figure_script(const FigureOptions& fig, std::int64_t gamma_grid, double gamma_max_key,
                              const std::string& name, const AxisSpec& axis, const ps::WindowMap& map,
                              const std::vector<PsSpecies>& species, const ps::OrbitParams& base) {
  std::vector<std::string> names, labels;
  for (const auto& s : species) {
    names.push_back(s.name);
    labels.push_back(fmt::format("{} (ε = {})", s.name, format_number(s.restitution)));
  }
  std::string fixed;
  if (axis.axis != ps::MapAxis::Frequency) fixed += fmt::format(", f = {}", format_number(base.frequency));
  if (axis.axis != ps::MapAxis::Room) fixed += fmt::format(", H = {}", format_number(base.room));
  if (axis.axis != ps::MapAxis::Gravity) fixed += fmt::format(", g = {}", format_number(base.gravity));
  RegionsPlot plot;
  plot.comment = "syncseg windows-map figure: predicted PS regions in the Gamma-axis plane (paper Fig. 7).";
  plot.output_name = name + ".png";
  plot.title = fmt::format("{}: predicted PS regions (unique period-1 level) of {}{}", name, join(labels), fixed);
  plot.axis_label = axis.label();
  plot.log_scale = axis.log_scale;
  plot.gamma_grid = gamma_grid;
  plot.gamma_max = gamma_max_key;
  return regions_figure_script(fig, plot, map, names);
}

std::string closed_figure_script(const FigureOptions& fig, const std::string& name, const std::vector<ClosedFormRow>& rows,
                                 const std::vector<PsSpecies>& species) {
  const std::string title = fmt::format("{}: closed forms against the exact window ends", name);
  std::string s = "# syncseg windows-map figure: |exact/closed - 1| at each window end against Gamma omega^2/g.\n";
  s += figure_preamble(fig, "closed_form_error.png", title);
  s += "set xlabel 'Γω²/g at the exact end'\nset ylabel '|exact / closed form - 1|'\n";
  s += "set logscale xy\nset format x '10^%T'\nset format y '10^%T'\nset grid lc rgb '#dddddd'\n";
  s += "set key below left Left reverse maxcols 1\n";
  const char* end_titles[] = {"Γ_min vs the fold (low end)", "Γ_max vs the unique period-1 high end",
                              "Γ_max vs the stable high end (period doubling)"};
  const int point_types[] = {7, 5, 9};
  const char* end_colours[] = {"#c0392b", "#1f5fa8", "#2ca02c"};
  std::vector<std::string> clauses;
  double x_min = std::numeric_limits<double>::infinity(), x_max = 0.0;
  for (std::size_t sp = 0; sp < species.size(); ++sp)
    for (int e = 0; e < 3; ++e) {
      std::string block;
      std::vector<std::pair<double, double>> pts;
      for (const auto& r : rows)
        if (r.species == species[sp].name && r.end == kEnds[e] && std::isfinite(r.x) && r.x > 0.0 &&
            std::abs(r.relative()) > 0.0) {
          pts.emplace_back(r.x, std::abs(r.relative()));
          x_min = std::min(x_min, r.x);
          x_max = std::max(x_max, r.x);
        }
      if (pts.empty()) continue;
      std::sort(pts.begin(), pts.end());
      s += fmt::format("$s{}e{} << EOD\n", sp, e);
      for (const auto& [x, y] : pts) s += format_number(x) + " " + format_number(y) + "\n";
      s += "EOD\n";
      // Colour by end, point type by species.
      clauses.push_back(fmt::format("$s{}e{} using 1:2 with linespoints lw 2 pt {} ps 0.8 lc rgb '{}' title {}", sp, e,
                                    point_types[sp % 3], end_colours[e],
                                    gnuplot_string(fmt::format("{} (ε = {}): {}", species[sp].name,
                                                               format_number(species[sp].restitution), end_titles[e]))));
      // Guides: the README's rates, through the middle point of the series.
      if (e < 2 && pts.size() >= 3) {
        const auto [x0, y0] = pts[pts.size() / 2];
        const double power = e == 0 ? 2.0 : 2.0 / 3.0;
        // Offset by x 3 so that the guide stays visible beside the data.
        clauses.push_back(fmt::format("{} * ({} / x)**{} with lines dashtype 2 lw 1.5 lc rgb '{}' title {}",
                                      format_number(3.0 * y0), format_number(x0), format_number(power), end_colours[e],
                                      gnuplot_string(e == 0 ? "guide ∝ (g/Γω²)² (README)" : "guide ∝ (g/Γω²)^(2/3) (README)")));
      }
    }
  if (clauses.empty()) clauses.push_back("NaN notitle");
  if (x_max > 0.0) {
    const auto [lo, hi] = log_axis_range(x_min, x_max, 1.2);
    s += fmt::format("set xrange [{}:{}]\n", format_number(lo), format_number(hi));
  }
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
}

// ---- text ----------------------------------------------------------------------------

void print_text(const std::string& name, const AxisSpec& axis, const ps::OrbitParams& base, const ps::WindowMap& map,
                const std::vector<PsSpecies>& species, double seconds) {
  std::vector<std::string> names;
  for (const auto& s : species) names.push_back(fmt::format("{} (ε = {})", s.name, format_number(s.restitution)));
  std::vector<std::string> fixed;
  if (axis.axis != ps::MapAxis::Frequency) fixed.push_back(fmt::format("f = {}", format_number(base.frequency)));
  if (axis.axis != ps::MapAxis::Room) fixed.push_back(fmt::format("H = {}", format_number(base.room)));
  if (axis.axis != ps::MapAxis::Gravity) fixed.push_back(fmt::format("g = {}", format_number(base.gravity)));
  fmt::print("{}: PS windows over {} ({} value{}, {} spacing) at {}; species {}\n", name, axis.name, axis.values.size(),
             axis.values.size() == 1 ? "" : "s", axis.spacing, join(fixed), join(names));
  std::string header = fmt::format("{:>10}", axis.name);
  for (const auto& s : species) header += fmt::format("  {:<34} {:>11}", s.name + ": unique period-1", "stable high");
  fmt::print("{}\n", header);
  for (const auto& pt : map.points) {
    std::string line = fmt::format("{:>10.5g}", pt.axis_value);
    for (const auto& w : pt.species) {
      std::vector<std::string> parts;
      for (const auto& u : w.unique) parts.push_back(fmt::format("{:.7g} – {:.7g}", u.low.gamma, u.high.gamma));
      const std::string unique = parts.empty() ? "none" : join(parts, ", ");
      line += fmt::format("  {:<34} {:>11}", unique, w.stable ? fmt::format("{:.7g}", w.stable->high.gamma) : "-");
    }
    fmt::print("{}\n", line);
  }
  for (std::size_t sp = 0; sp < species.size() && !map.points.empty(); ++sp) {
    const auto& c = map.points.back().species[sp].closed;
    // The closed forms depend on ε and H only (see the CSV for their values along those axes).
    if (axis.axis != ps::MapAxis::Room && axis.axis != ps::MapAxis::Restitution)
      fmt::print("closed forms for {}: Γ_min = {:.7g}, Γ_max = {:.7g} (independent of {})\n", species[sp].name,
                 c.gamma_min, c.gamma_max, axis.name);
  }
  fmt::print("largest boundary error {:.2g} in Γ; {} window searches in {:.3g} s\n", map.max_error,
             map.points.size() * species.size(), seconds);
}

void print_closed_summary(const std::vector<ClosedFormRow>& rows, const std::vector<PsSpecies>& species) {
  const char* expected[] = {"-2 (README: ∝ (g/Γω²)²)", "-2/3 (README: ∝ (g/Γω²)^(2/3))",
                            "0 (README: no convergence, -> +0.408 at ε = 0.5)"};
  fmt::print("closed forms against the exact ends (exact/closed - 1):\n");
  for (const auto& s : species)
    for (int e = 0; e < 3; ++e) {
      const ClosedFormRow* last = nullptr;
      for (const auto& r : rows)
        if (r.species == s.name && r.end == kEnds[e] && (!last || r.x > last->x)) last = &r;
      if (!last) continue;
      const double slope = convergence_slope(rows, s.name, kEnds[e]);
      fmt::print("  {} {:<17} at Γω²/g = {:<10.4g} {:+.3e};  slope d ln|rel| / d ln(Γω²/g) over the upper half: {}  "
                 "expected {}\n",
                 s.name, kEnds[e], last->x, last->relative(),
                 std::isnan(slope) ? std::string("-") : fmt::format("{:+.3f}", slope), expected[e]);
    }
}

struct MapPhysics {
  ps::OrbitParams base;
  std::vector<PsSpecies> species;
  AxisSpec axis;
  ps::WindowOptions options;
};

MapPhysics read_map_physics(const SceneDocument& doc) {
  const ps::OrbitParams base = read_orbit_params(doc);
  const auto species = read_ps_species(doc, base);
  const AxisSpec axis = read_axis(doc, base);
  // The eps axis sets every species' restitution: several species would be copies of one.
  if (axis.axis == ps::MapAxis::Restitution && species.size() > 1)
    doc.fail("axis.name", fmt::format("key 'axis.name' = \"eps\" needs one species: the scene has {} ([species.*]); "
                                      "the axis sets every species' restitution", species.size()));
  for (const auto& s : species)
    for (const double x : axis.values) {
      ps::OrbitParams p = with_restitution(base, s.restitution);
      (axis.axis == ps::MapAxis::Frequency ? p.frequency : axis.axis == ps::MapAxis::Room ? p.room : p.gravity) = x;
      doc.validate_with([&] { p.validate(); });
    }
  // An H axis replaces gap.H: the smallest H it takes bounds the search.
  const bool room_axis = axis.axis == ps::MapAxis::Room && !axis.values.empty();
  const double smallest_room = room_axis ? *std::min_element(axis.values.begin(), axis.values.end()) : base.room;
  return {base, species, axis, read_window_options(doc, smallest_room, room_axis ? "the axis' smallest H" : "gap.H")};
}

// ---- the subcommand ------------------------------------------------------------------

void run_map(const MapFlags& flags, const Invocation& invocation) {
  if (flags.scene_keys) {
    std::cout << format_schema(windows_map_scene_schema());
    return;
  }
  SceneDocument doc = load_scene(flags.scene, windows_map_scene_schema(), flags.keys, flags.observe, kObservables);

  const std::string name = scene_name(doc, "windows_map");
  const auto [base, species, axis, options] = read_map_physics(doc);
  const bool figure = doc.has("observe.figure");
  const bool closed = doc.has("observe.closed_form_error");
  const bool closed_png = closed && doc.boolean("observe.closed_form_error.png");
  std::optional<std::filesystem::path> gnuplot;
  if (figure) gnuplot = require_gnuplot(doc, "observe.figure");
  if (closed_png) gnuplot = require_gnuplot(doc, "observe.closed_form_error");
  const std::filesystem::path output_dir = scene_output_dir(doc, name);
  const FolderLock lock(output_dir, "output.dir", "--out");  // one run per folder, before any output

  std::vector<ps::SpeciesSpec> spec;
  for (const auto& s : species) spec.push_back({s.name, s.restitution});
  const double total = double(axis.values.size() * species.size());
  Progress progress("windows-map " + name, total, "window searches", ProgressOptions{.quiet = flags.quiet});
  const auto t0 = Clock::now();
  const ps::WindowMap map =
      ps::window_map(base, spec, axis.axis, axis.values, options, [&](double f) { progress.update(f * total); });
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  progress.finish();

  Metadata metadata = run_metadata(invocation, doc.file().string());
  for (auto& m : doc.effective_values()) {
    if (m.key == "name") m.value = name;
    if (m.key == "output.dir") m.value = output_dir.string();
    metadata.push_back(std::move(m));
  }
  const auto rows = closed_form_rows(map);
  OutputBatch batch(output_dir);
  batch.track_as("windows-map " + name);
  write_map_csv(batch.stage("windows_map.csv"), metadata, axis, map, species);
  if (closed) write_closed_csv(batch.stage("closed_forms.csv"), metadata, axis, rows);
  if (figure) {
    const FigureOptions fig = read_figure_options(doc, "observe.figure");
    render_figure(batch, *gnuplot, name,
                  map_figure_script(fig, doc.integer("observe.figure.gamma_grid"), doc.number("observe.figure.gamma_max"),
                                    name, axis, map, species, base),
                  fig.keep_script);
  }
  if (closed_png) {
    const FigureOptions fig = read_figure_options(doc, "observe.closed_form_error");
    render_figure(batch, *gnuplot, "closed_form_error", closed_figure_script(fig, name, rows, species), fig.keep_script);
  }
  const auto written = batch.commit();
  print_text(name, axis, base, map, species, seconds);
  if (closed) print_closed_summary(rows, species);
  print_written(written, batch);
}

}  // namespace

WindowsMapScene read_windows_map_scene(const SceneDocument& doc) {
  auto [base, species, axis, options] = read_map_physics(doc);
  return {base, std::move(species), axis.axis, std::move(axis.values), options};
}

void register_windows_map(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<MapFlags>();
  CLI::App* sub = app.add_subcommand(
      "windows-map",
      "The exact PS windows continued over f, H or g for each species (ps::window_map): a CSV row per axis value, "
      "[observe.figure] a PNG like the paper's Fig. 7, [observe.closed_form_error] the closed forms' relative "
      "difference from the exact ends against Gamma omega^2/g. Flags override the scene.");
  sub->add_option("scene", flags->scene,
                  "scene file (TOML), e.g. data/scenes/fig7_map.toml or closed_forms.toml; see --scene-keys");
  SceneFlags& keys = flags->keys;
  add_physics_flags(keys, *sub);
  add_gamma_range_flag(keys, *sub, "window", "the searched Gamma range");
  keys.value<std::string>(*sub, "--axis", "axis.name", "f, H, g or eps (eps: one species)");
  auto values = std::make_shared<std::vector<double>>();
  CLI::Option* values_opt =
      sub->add_option("--values", *values, "axis.values: the axis values (comma-separated; spacing = list)")
          ->delimiter(',');
  keys.bind(values_opt, [values](SceneDocument& doc, const std::string& flag) {
    doc.set("axis.values", *values, flag);
    doc.set("axis.spacing", std::string("list"), flag);
  });
  auto range = std::make_shared<std::vector<double>>();
  CLI::Option* range_opt =
      sub->add_option("--range", *range, "axis.from,axis.to,axis.count (log spacing unless --spacing linear)")
          ->delimiter(',');
  keys.bind(range_opt, [range](SceneDocument& doc, const std::string& flag) {
    if (range->size() != 3)
      throw InputError(fmt::format("{}: expected FROM,TO,COUNT, got {} value{}", flag, range->size(),
                                   range->size() == 1 ? "" : "s"));
    const double count = (*range)[2];
    if (!(count >= 1 && count <= kMaxAxisValues && count == std::floor(count)))
      throw InputError(fmt::format("{}: key 'axis.count' = {} is out of range: allowed an integer in [1, {}]", flag,
                                   format_number(count), format_number(kMaxAxisValues)));
    doc.set("axis.from", (*range)[0], flag);
    doc.set("axis.to", (*range)[1], flag);
    doc.set("axis.count", std::int64_t(count), flag);
    if (doc.string("axis.spacing") == "list") doc.set("axis.spacing", std::string("log"), flag);
  });
  CLI::Option* spacing_opt = keys.value<std::string>(*sub, "--spacing", "axis.spacing", "log, linear or list");
  // --values is a list: a range or a spacing beside it would be ignored.
  values_opt->excludes(range_opt)->excludes(spacing_opt);
  sub->add_option("--observe", flags->observe, "add outputs: figure, closed_form_error (comma-separated)")
      ->delimiter(',');
  keys.value<std::string>(*sub, "--out", "output.dir", "output directory (default out/<scene name>)");
  sub->add_flag("-q,--quiet", flags->quiet, "no progress line on stderr");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_map(*flags, invocation); });
}

}  // namespace syncseg::tools
