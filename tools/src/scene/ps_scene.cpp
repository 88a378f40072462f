#include "syncseg/tools/scene/ps_scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/gnuplot.hpp"

namespace syncseg::tools {
namespace {

// ps's parameter names → the attractor table's keys.
const std::map<std::string, std::string>& attractor_keys() {
  static const std::map<std::string, std::string> keys = {
      {"basin.velocity_samples", "attractor.velocity_samples"},
      {"basin.phase_samples", "attractor.phase_samples"},
      {"basin.velocity_span", "attractor.velocity_span"},
      {"basin.min_transient_periods", "attractor.min_transient_periods"},
      {"basin.max_transient_periods", "attractor.max_transient_periods"},
      {"basin.record_periods", "attractor.record_periods"},
      {"basin.max_period", "attractor.max_period"},
      {"basin.match_tolerance", "attractor.match_tolerance"},
      {"basin.probe_step", "attractor.probe_step"},
      {"basin.resolution", "attractor.resolution"},
  };
  return keys;
}

std::string complex_text(std::complex<double> z) {
  return fmt::format("{:.10g}{}{:.3g}i", z.real(), z.imag() >= 0.0 ? "+" : "-", std::abs(z.imag()));
}

}  // namespace

// ---- schema pieces -------------------------------------------------------------------

std::vector<KeySpec> ps_root_keys(const std::string& what) {
  const ps::OrbitParams defaults;
  return {
      string_key("name", "", Range::any(), "scene name: default output dir out/<name>; \"\" for the file name"),
      string_key("description", "", Range::any(), "free text, copied to output headers (" + what + ")"),
      number_key("gravity", defaults.gravity, Range::at_least(0), "bead diameters per time unit^2",
                 "g (980: time unit = s for 1 cm beads)", true),
  };
}

TableSpec ps_drive_table(bool amplitude, double default_amplitude) {
  const ps::OrbitParams defaults;
  TableSpec drive = table_spec("drive", "the plates' sinusoidal drive, displacement Gamma sin(2 pi f t)", {});
  if (amplitude)
    drive.keys.push_back(number_key("amplitude", default_amplitude, Range::at_least(0), "bead diameters", "Gamma", true));
  drive.keys.push_back(number_key("frequency", defaults.frequency, Range::greater_than(0), "1/time unit", "f", true));
  return drive;
}

TableSpec ps_gap_table() {
  const ps::OrbitParams defaults;
  return table_spec("gap", "the space between the plates",
                    {number_key("H", defaults.room, Range::greater_than(0), "bead diameters",
                                "H = h - 1: the travel of a bead centre (plate spacing minus a diameter)", true)});
}

TableSpec ps_species_table(std::vector<std::string> default_entries) {
  const ps::OrbitParams defaults;
  auto entry = std::make_shared<TableSpec>();
  entry->help = "one species of beads, named by the table (e.g. [species.A])";
  // ps's own bound (OrbitParams::validate): closer to 1 the family loses its digits.
  entry->keys = {number_key("restitution", defaults.restitution, Range::between(0, 1.0 - 1e-11), "",
                            "bead-plate restitution coefficient epsilon (paper: A 0.5, B 0.8); the period-1 "
                            "orbits are isolated only for epsilon < 1, and resolved in double precision up to "
                            "1 - 1e-11",
                            true)};
  TableSpec species = table_spec("species", "the bead species", {});
  species.entry = entry;
  species.default_entries = std::move(default_entries);
  return species;
}

TableSpec ps_window_table() {
  const ps::WindowOptions w;
  return table_spec(
      "window", "the window search (ps::WindowOptions): the family of period-1 orbits is scanned, ends root-found",
      {
          number_key("gamma_low", w.gamma_low, Range::greater_than(0), "bead diameters", "searched Gamma range: low end", true),
          number_key("gamma_high", w.gamma_high, Range::greater_than(0), "bead diameters",
                     "searched Gamma range: high end (> gamma_low)", true),
          integer_key("grid", w.grid, Range::between(64, 1e7), "", "samples of the family parameter T1"),
          number_key("max_gamma_step", w.max_gamma_step, Range::between(1e-5, 0.5), "",
                     "samples are refined until Gamma moves less than this, relative to the Gamma there (the work "
                     "grows as 1/max_gamma_step: 1e-5 takes about 8 s a window)", true),
          number_key("parameter_tolerance", w.parameter_tolerance, Range::between(1e-17, 1e-6), "periods",
                     "final bracket on the family parameter at each window end", true),
      });
}

TableSpec ps_attractor_table(bool enabled_by_default) {
  const ps::BasinOptions b;
  return table_spec(
      "attractor",
      "the unique-attractor level: bisection of a basin check (every initial condition of a stratified (V, phi) "
      "sample ends on the primary orbit) inside each unique period-1 interval",
      {
          boolean_key("enabled", enabled_by_default, "compute the unique-attractor level (the slow part)"),
          integer_key("velocity_samples", 8, Range::between(1, 1000), "",
                      "basin sample rows in V (ps default 12; 8 x 8 keeps the paper scene near a second)"),
          integer_key("phase_samples", 8, Range::between(1, 1000), "", "basin sample columns in phi (ps default 16)"),
          number_key("velocity_span", b.velocity_span, Range::greater_than(0), "",
                     "V in [-span max(Gamma omega, sqrt(g H)), 0)", true),
          number_key("probe_step", 2.5e-3, Range::greater_than(0), "bead diameters",
                     "Gamma spacing of the basin-check probes in each unique interval (holes narrower may be missed)"),
          number_key("resolution", 5e-4, Range::greater_than(0), "bead diameters",
                     "bisection resolution on each attractor-level end (absolute, in Gamma)"),
          integer_key("min_transient_periods", b.min_transient_periods, Range::between(1, 1e7), "periods",
                      "shortest transient before classifying"),
          integer_key("max_transient_periods", b.max_transient_periods, Range::between(1, 1e8), "periods",
                      "longest transient (near an end the transient diverges)"),
          integer_key("record_periods", b.record_periods, Range::between(2, 1e6), "periods",
                      "periods inspected after the transient"),
          integer_key("max_period", b.max_period, Range::between(1, 1e5), "",
                      "longest period-n orbit recognised (<= record_periods / 2)"),
          number_key("match_tolerance", b.match_tolerance, Range::between(1e-14, 0.1), "",
                     "relative tolerance on (V, phi) to call two impacts equal", true),
          integer_key("seed", std::int64_t(b.seed), Range::at_least(0), "", "jitter of the stratified grid"),
      });
}

TableSpec ps_output_table(bool csv_switch) {
  TableSpec output = table_spec("output", "where to write", {string_key("dir", "", Range::any(),
                                                                       "output directory, created; \"\" for out/<name>")});
  if (csv_switch) output.keys.push_back(boolean_key("csv", false, "also write the CSV (--csv)"));
  return output;
}

// ---- reading -------------------------------------------------------------------------

ps::OrbitParams read_orbit_params(const SceneDocument& doc) {
  ps::OrbitParams p;
  p.frequency = doc.number("drive.frequency");
  p.room = doc.number("gap.H");
  p.gravity = doc.number("gravity");
  doc.validate_with([&] { p.validate(); });
  return p;
}

ps::OrbitParams with_restitution(ps::OrbitParams params, double restitution) {
  params.restitution = restitution;
  return params;
}

std::vector<PsSpecies> read_ps_species(const SceneDocument& doc, const ps::OrbitParams& base) {
  std::vector<PsSpecies> out;
  for (const auto& name : doc.entries("species")) {
    const std::string key = "species." + name + ".restitution";
    PsSpecies s{name, doc.number(key)};
    doc.validate_with([&] { with_restitution(base, s.restitution).validate(); }, {{"restitution", key}});
    out.push_back(s);
  }
  return out;
}

ps::WindowOptions read_window_options(const SceneDocument& doc, double room, const std::string& room_key) {
  ps::WindowOptions w;
  w.gamma_low = doc.number("window.gamma_low");
  w.gamma_high = doc.number("window.gamma_high");
  w.grid = int(doc.integer("window.grid"));
  w.max_gamma_step = doc.number("window.max_gamma_step");
  w.parameter_tolerance = doc.number("window.parameter_tolerance");
  doc.validate_with([&] { w.validate(); });
  // The search solves for orbits up to twice gamma_high (windows.cpp); each is checked by core
  // at its Γ, which would fail mid-run (gap.H = 1e-300 was an internal error).
  const double reach = core::kMaxAmplitudeOverRoom * room / 2.0;
  if (w.gamma_high > reach)
    doc.fail_out_of_range("window.gamma_high", format_number(w.gamma_high),
                          fmt::format("<= 2^31 x {} = {:.6g} (the search reaches 2 x gamma_high, and beyond 2^32 x H "
                                      "double precision cannot resolve a bead's place in the gap)",
                                      room_key, reach));
  return w;
}

AttractorRequest read_attractor_request(const SceneDocument& doc) {
  AttractorRequest a;
  a.enabled = doc.boolean("attractor.enabled");
  ps::BasinOptions& b = a.basin;
  b.velocity_samples = int(doc.integer("attractor.velocity_samples"));
  b.phase_samples = int(doc.integer("attractor.phase_samples"));
  b.velocity_span = doc.number("attractor.velocity_span");
  b.min_transient_periods = int(doc.integer("attractor.min_transient_periods"));
  b.max_transient_periods = int(doc.integer("attractor.max_transient_periods"));
  b.record_periods = int(doc.integer("attractor.record_periods"));
  b.max_period = int(doc.integer("attractor.max_period"));
  b.match_tolerance = doc.number("attractor.match_tolerance");
  b.seed = std::uint64_t(doc.integer("attractor.seed"));
  a.probe_step = doc.number("attractor.probe_step");
  a.resolution = doc.number("attractor.resolution");
  doc.validate_with([&] { b.validate(); }, attractor_keys());
  // The windows lie below window.gamma_high, and the bisection narrows an end to one ulp of
  // Γ at best: a finer resolution could never be met (1e-17 ran for ever).
  const double high = doc.number("window.gamma_high");
  // The unique windows lie within the searched range: at most its width to probe.
  const double widest = high - doc.number("window.gamma_low");
  if (a.enabled && widest / a.probe_step > ps::kMaxAttractorProbes)
    doc.fail_out_of_range("attractor.probe_step", format_number(a.probe_step),
                          fmt::format(">= {:.3g} (window.gamma_high - window.gamma_low = {} over at most {:.0e} "
                                      "probes, each a basin check)",
                                      widest / ps::kMaxAttractorProbes, format_number(widest),
                                      ps::kMaxAttractorProbes));
  const double finest = std::nextafter(high, std::numeric_limits<double>::infinity()) - high;
  if (a.resolution < finest)
    doc.fail_out_of_range("attractor.resolution", format_number(a.resolution),
                          fmt::format(">= {} (one ulp of window.gamma_high = {}: finer is not resolved in double "
                                      "precision)",
                                      format_number(finest), format_number(high)));
  return a;
}

// ---- figures -------------------------------------------------------------------------

std::vector<KeySpec> figure_keys(std::int64_t width, std::int64_t height) {
  return {
      integer_key("width", width, Range::between(200, 10000), "pixels", "image width"),
      integer_key("height", height, Range::between(150, 10000), "pixels", "image height"),
      boolean_key("keep_script", false, "also keep the gnuplot script <name>.gp (data inline)"),
      string_key("title", "", Range::any(), "plot title; \"\" for one made from the parameters"),
  };
}

FigureOptions read_figure_options(const SceneDocument& doc, const std::string& table) {
  FigureOptions f;
  f.width = doc.integer(table + ".width");
  f.height = doc.integer(table + ".height");
  f.keep_script = doc.boolean(table + ".keep_script");
  f.title = doc.string(table + ".title");
  return f;
}

std::filesystem::path require_gnuplot(const SceneDocument& doc, const std::string& table) {
  const auto gnuplot = find_on_path("gnuplot");
  if (!gnuplot)
    doc.fail(table, fmt::format("[{}] needs gnuplot, which is not on PATH (install gnuplot-nox, or drop the figure)",
                                table));
  return *gnuplot;
}

std::string figure_preamble(const FigureOptions& figure, const std::string& default_output, const std::string& title) {
  std::string s;
  s += "# Redraw with: gnuplot this-script (or gnuplot -e \"outfile='x.png'\" this-script)\n";
  s += fmt::format("if (!exists(\"outfile\")) outfile = {}\n", gnuplot_string(default_output));
  s += fmt::format("set terminal pngcairo noenhanced size {},{} font 'Sans,11'\n", figure.width, figure.height);
  s += "set encoding utf8\nset output outfile\n";
  s += fmt::format("set title {}\n", gnuplot_string(figure.title.empty() ? title : figure.title));
  return s;
}

// ---- flags ---------------------------------------------------------------------------

void add_physics_flags(SceneFlags& keys, CLI::App& sub, bool with_frequency) {
  auto eps = std::make_shared<std::vector<double>>();
  CLI::Option* eps_opt = sub.add_option("--eps", *eps,
                                        "species.<name>.restitution, one value per species of the scene in order "
                                        "(comma-separated); without species in the scene they make species A, B, ...")
                             ->delimiter(',');
  keys.bind(eps_opt, [eps](SceneDocument& doc, const std::string& flag) {
    if (!doc.has("species")) {
      // No species in the scene: the values name species A, B, C, ...
      if (eps->size() > 26) throw InputError(fmt::format("{}: {} values: at most 26 species", flag, eps->size()));
      for (std::size_t i = 0; i < eps->size(); ++i)
        doc.set(fmt::format("species.{}.restitution", char('A' + i)), (*eps)[i], flag);
      return;
    }
    const auto species = doc.entries("species");
    if (species.size() != eps->size())
      throw InputError(fmt::format("{}: {} value{} for the scene's {} species ({}): give one per species, in order",
                                   flag, eps->size(), eps->size() == 1 ? "" : "s", species.size(), join(species)));
    for (std::size_t i = 0; i < eps->size(); ++i) doc.set("species." + species[i] + ".restitution", (*eps)[i], flag);
  });
  keys.value<double>(sub, "--H", "gap.H", "room for a bead centre (bead diameters)");
  if (with_frequency) keys.value<double>(sub, "-f,--f,--frequency", "drive.frequency", "f (1/time unit)");
  keys.value<double>(sub, "--g", "gravity", "g (980: time in s for 1 cm beads)");
}

void add_gamma_range_flag(SceneFlags& keys, CLI::App& sub, const std::string& table, const std::string& help) {
  auto range = std::make_shared<std::vector<double>>();
  const std::string low = table + ".gamma_low", high = table + ".gamma_high";
  CLI::Option* opt = sub.add_option("--gamma-range", *range, low + "," + high + ": " + help)->delimiter(',');
  keys.bind(opt, [range, low, high](SceneDocument& doc, const std::string& flag) {
    if (range->size() != 2)
      throw InputError(fmt::format("{}: expected two numbers LOW,HIGH, got {}", flag, range->size()));
    doc.set(low, (*range)[0], flag);
    doc.set(high, (*range)[1], flag);
  });
}

// ---- reports -------------------------------------------------------------------------

const char* kind_code(ps::BoundaryKind kind) noexcept {
  switch (kind) {
    case ps::BoundaryKind::None: return "none";
    case ps::BoundaryKind::Fold: return "fold";
    case ps::BoundaryKind::Pitchfork: return "pitchfork";
    case ps::BoundaryKind::PeriodDoubling: return "period_doubling";
    case ps::BoundaryKind::Grazing: return "grazing";
    case ps::BoundaryKind::GrazingImpact: return "grazing_impact";
    case ps::BoundaryKind::OtherBranchFold: return "other_branch_fold";
    case ps::BoundaryKind::RangeEnd: return "range_end";
  }
  return "?";
}

double peak_acceleration_over_g(const ps::OrbitParams& params, double gamma) {
  const double w = params.omega();
  return params.gravity > 0.0 ? gamma * w * w / params.gravity : std::numeric_limits<double>::infinity();
}

Json orbit_json(const ps::Orbit& o) {
  return Json{{"gamma", o.gamma},
      {"phi1", o.phi1},
      {"phi2", o.phi2},
      {"V", o.V},
      {"V_top", o.V_top},
      {"T1", o.T1},
      {"T2", o.T2},
      {"w1", o.w1},
      {"w2", o.w2}};
}

Json multipliers_json(const ps::Multipliers& m, double period) {
  Json lambda = Json::array();
  for (const auto& l : m.lambda) lambda.push_back(Json{{"re", l.real()}, {"im", l.imag()}});
  Json modulus = Json::array();
  for (const auto& l : m.lambda) modulus.push_back(std::abs(l));
  return Json{{"lambda", std::move(lambda)},
      {"modulus", std::move(modulus)},
      {"max_modulus", m.max_modulus},
      {"trace", m.trace},
      {"det", m.det},
      {"condition", Json::array({m.condition[0], m.condition[1]})},
      {"margin", m.margin},
      {"unit_distance", m.unit_distance},
      {"ill_conditioned", m.ill_conditioned()},
      {"stable", m.stable()},
      {"recovery_time", ps::recovery_time(m, period)}};
}

std::string orbit_label(const ps::WindowEnd& end, bool high_end) {
  if (!end.other_orbit) return "orbit";
  const char* how = "";
  switch (end.kind) {
    case ps::BoundaryKind::Fold:
    case ps::BoundaryKind::OtherBranchFold: how = " in its fold"; break;
    case ps::BoundaryKind::Pitchfork: how = " in the pitchfork"; break;
    case ps::BoundaryKind::PeriodDoubling: how = " in its period doubling"; break;
    case ps::BoundaryKind::Grazing: how = " as it grazes a plate"; break;
    case ps::BoundaryKind::GrazingImpact: how = " as an impact's approach speed falls to zero"; break;
    case ps::BoundaryKind::None:
    case ps::BoundaryKind::RangeEnd: break;
  }
  return fmt::format("the other stable orbit, which {} here{}", high_end ? "appears" : "disappears", how);
}

Json window_end_json(const ps::WindowEnd& end, const ps::OrbitParams& params, bool high_end) {
  return Json{{"gamma", end.gamma},
      {"error", end.error},
      {"kind", kind_code(end.kind)},
      {"mechanism", ps::to_string(end.kind)},
      {"gamma_omega2_over_g", peak_acceleration_over_g(params, end.gamma)},
      // At a unique-level end where a second stable orbit appears or disappears (in a fold,
      // a grazing, ...), the orbit is that other one.
      {"orbit_branch", end.other_orbit ? "other" : "primary"},
      {"orbit_label", orbit_label(end, high_end)},
      {"orbit", orbit_json(end.orbit)},
      {"multipliers", multipliers_json(end.multipliers, params.period())}};
}

Json interval_json(const ps::GammaInterval& interval, const ps::OrbitParams& params) {
  return Json{{"low", window_end_json(interval.low, params, false)},
      {"high", window_end_json(interval.high, params, true)},
      {"width", interval.width()}};
}

std::string orbit_text(const ps::Orbit& o, double period) {
  return fmt::format("φ1 = {:.10g}, φ2 = {:.10g} rad; V = {:.10g}, V_top = {:.10g}; T1 = {:.10g} ({:.4f} T), "
                     "T2 = {:.10g} ({:.4f} T)",
                     o.phi1, o.phi2, o.V, o.V_top, o.T1, o.T1 / period, o.T2, o.T2 / period);
}

std::string multipliers_text(const ps::Multipliers& m, double period) {
  const double tau = ps::recovery_time(m, period);
  const std::string ill =
      m.ill_conditioned()
          ? fmt::format("; ILL-CONDITIONED: a multiplier within {:.2g} of ±1 (orbit condition number {:.2g}: "
                        "the orbit and its stability verdict carry that many times the rounding)",
                        m.unit_distance, 1.0 / m.unit_distance)
          : std::string();
  return fmt::format("λ = {}, {}; |λ|max = {:.10g}; condition numbers {:.3g}, {:.3g}; τ1 = {}{}",
                     complex_text(m.lambda[0]), complex_text(m.lambda[1]), m.max_modulus, m.condition[0],
                     m.condition[1],
                     std::isfinite(tau) ? fmt::format("{:.4g} ({:.3g} T)", tau, tau / period)
                                        : std::string("none (|λ|max >= 1: a perturbation does not decay)"),
                     ill);
}

std::string gamma_text(double gamma, double error) { return fmt::format("{:.12g} ± {:.2g}", gamma, error); }

}  // namespace syncseg::tools
