// The PS analysis (ps_analysis/): window() at the three levels, orbit(), window_map() and
// closed_forms(). Each reads its keywords as its subcommand reads its scene keys (window:
// `syncseg window`'s schema, orbit: `orbit`'s, window_map and closed_forms: `windows-map`'s;
// the same validation), so a bad value raises ValueError with the CLI's message, the keyword
// standing where the CLI names its flag ("H: key 'gap.H' = -1 is out of range: ...").

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/window_map.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"
#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::python {
namespace {

using core::kNaN;

/// One species' windows, as `syncseg window` reports them.
struct WindowResult {
  std::string species;
  ps::OrbitParams params;
  ps::WindowReport windows;
  std::optional<ps::AttractorWindow> attractor;  ///< level 3 (when asked for)
  ps::ClosedFormWindow closed;

  /// The largest error bound at the ends of the reported windows (the CLI's "achieved error").
  double error() const {
    double e = 0.0;
    if (windows.stable) e = std::max({e, windows.stable->low.error, windows.stable->high.error});
    for (const auto& u : windows.unique) e = std::max({e, u.low.error, u.high.error});
    return e;
  }
  std::string report() const {
    std::string text = fmt::format("species {}: ", species) + windows.report();
    if (attractor) text += "\n" + attractor->report();
    text += fmt::format("\nclosed forms (the g = 0 limit): Gamma_min = {:.12g}, Gamma_max = {:.12g}", closed.gamma_min,
                        closed.gamma_max);
    return text;
  }
};

struct WindowArgs {
  py::object eps, H, f, g, gamma_low, gamma_high, grid, max_gamma_step, parameter_tolerance;
  bool attractor;
  py::object velocity_samples, phase_samples, probe_step, resolution;
};

using Type = Keyword::Type;

/// The keywords every ps function shares with its subcommand's --eps (one species, A), --H, --f, --g.
void set_physics(tools::SceneDocument& doc, py::handle eps, py::handle H, py::handle f, py::handle g) {
  set_keywords(doc, {{"species.A.restitution", "eps", eps}, {"gap.H", "H", H}, {"drive.frequency", "f", f},
                     {"gravity", "g", g}});
}

WindowResult find_window(const WindowArgs& a) {
  using tools::SceneDocument;
  SceneDocument doc = SceneDocument::empty();
  // Each keyword sets its scene key, as a flag of `syncseg window` does; messages name the keyword.
  set_physics(doc, a.eps, a.H, a.f, a.g);
  set_keywords(doc, {{"window.gamma_low", "gamma_low", a.gamma_low},
                     {"window.gamma_high", "gamma_high", a.gamma_high},
                     {"window.grid", "grid", a.grid, Type::Integer},
                     {"window.max_gamma_step", "max_gamma_step", a.max_gamma_step},
                     {"window.parameter_tolerance", "parameter_tolerance", a.parameter_tolerance},
                     {"attractor.velocity_samples", "velocity_samples", a.velocity_samples, Type::Integer},
                     {"attractor.phase_samples", "phase_samples", a.phase_samples, Type::Integer},
                     {"attractor.probe_step", "probe_step", a.probe_step},
                     {"attractor.resolution", "resolution", a.resolution}});
  doc.set("attractor.enabled", a.attractor, "attractor");
  doc.check(tools::window_scene_schema());
  const ps::OrbitParams base = tools::read_orbit_params(doc);
  const auto species = tools::read_ps_species(doc, base);
  const ps::WindowOptions options = tools::read_window_options(doc, base.room);
  const tools::AttractorRequest attractor = tools::read_attractor_request(doc);

  py::gil_scoped_release release;
  WindowResult r;
  r.species = species.front().name;
  r.params = tools::with_restitution(base, species.front().restitution);
  r.closed = ps::closed_form_window(r.params.restitution, r.params.room);
  r.windows = ps::find_windows(r.params, options);
  check_signals();
  if (attractor.enabled) {
    if (r.windows.unique.empty()) r.attractor = ps::AttractorWindow{};
    else  // a basin check at a time: the scan stops between two of them on Ctrl-C
      run_stoppable([&](const std::atomic<bool>& stop) {
        r.attractor = ps::unique_attractor_window(r.params, r.windows, attractor.basin, attractor.probe_step,
                                                  attractor.resolution, {}, &stop);
      });
  }
  return r;
}

/// The axis as `syncseg windows-map` names it (axis.name: f, H, g, eps); ps's own names
/// (frequency, gravity, restitution) are accepted too. Anything else is left for the schema to refuse.
std::string cli_axis_name(const std::string& axis) {
  if (axis == ps::to_string(ps::MapAxis::Frequency)) return "f";
  if (axis == ps::to_string(ps::MapAxis::Gravity)) return "g";
  if (axis == ps::to_string(ps::MapAxis::Restitution)) return "eps";
  return axis;
}

/// closed_forms' eps and H through `syncseg windows-map`'s schema, for its messages.
void check_closed_forms_keywords(py::handle eps, py::handle H) {
  tools::SceneDocument doc = tools::SceneDocument::empty();
  set_keywords(doc, {{"species.A.restitution", "eps", eps}, {"gap.H", "H", H}});
  doc.check(tools::windows_map_scene_schema());
  (void)tools::read_ps_species(doc, tools::read_orbit_params(doc));
}

/// ps::window_map's result, with each quantity as a (species x points) array.
struct WindowMapResult {
  ps::WindowMap map;

  template <class F>
  py::array_t<double> table(F&& value) const {
    const std::size_t n = map.points.size(), s = n ? map.points.front().species.size() : 0;
    std::vector<double> v(n * s, kNaN);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < s; ++j) v[j * n + k] = value(map.points[k].species[j]);
    return to_array(v, s, n);
  }
  std::string report() const {
    const std::size_t s = map.points.empty() ? 0 : map.points.front().species.size();
    return fmt::format("window map over {}: {} points x {} species, max error {:.2g} in Gamma", ps::to_string(map.axis),
                       map.points.size(), s, map.max_error);
  }
};

std::string end_repr(const ps::WindowEnd& e) { return e.describe(); }

}  // namespace

void register_ps(py::module_& m) {
  py::class_<ps::Orbit>(m, "Orbit", "A period-1 orbit: bottom impact at phase phi1 (rad), ascent T1, descent T2 (time units).")
      .def_readonly("gamma", &ps::Orbit::gamma, "drive amplitude Gamma (bead diameters)")
      .def_readonly("phi1", &ps::Orbit::phi1, "bottom-impact plate phase, rad in (-pi, pi]")
      .def_readonly("T1", &ps::Orbit::T1, "ascent time (time units)")
      .def_readonly("T2", &ps::Orbit::T2, "descent time T - T1 (time units)")
      .def_readonly("phi2", &ps::Orbit::phi2, "top-impact phase phi1 + omega T1, rad (not reduced)")
      .def_readonly("V", &ps::Orbit::V, "incoming velocity at the bottom impact (bead diameters / time unit)")
      .def_readonly("V_top", &ps::Orbit::V_top, "incoming velocity at the top impact")
      .def_readonly("w1", &ps::Orbit::w1, "velocity leaving the bottom plate")
      .def_readonly("w2", &ps::Orbit::w2, "velocity leaving the top plate")
      .def("report", &ps::Orbit::report)
      .def("__repr__", &ps::Orbit::report);

  py::class_<ps::Multipliers>(m, "Multipliers", "The multipliers of the one-period map's Jacobian D at an orbit.")
      .def_property_readonly("lambdas", [](const ps::Multipliers& x) { return std::vector{x.lambda[0], x.lambda[1]}; },
                             "the two multipliers (complex)")
      .def_readonly("trace", &ps::Multipliers::trace)
      .def_readonly("det", &ps::Multipliers::det)
      .def_readonly("max_modulus", &ps::Multipliers::max_modulus, "max |lambda| (< 1: stable)")
      .def_property_readonly("condition", [](const ps::Multipliers& x) { return std::vector{x.condition[0], x.condition[1]}; },
                             "eigenvalue condition numbers")
      .def_readonly("margin", &ps::Multipliers::margin, "stability margin 1 + det - |trace|")
      .def_property_readonly("stable", &ps::Multipliers::stable)
      .def("report", &ps::Multipliers::report)
      .def("__repr__", &ps::Multipliers::report);

  py::class_<ps::WindowEnd>(m, "WindowEnd", "One end of a window: Gamma, its error bound, the mechanism, the orbit there.")
      .def_readonly("gamma", &ps::WindowEnd::gamma, "Gamma at the end (bead diameters)")
      .def_readonly("error", &ps::WindowEnd::error, "bound on the error in Gamma")
      .def_property_readonly("kind", [](const ps::WindowEnd& e) { return std::string(tools::kind_code(e.kind)); },
                             "mechanism: fold, pitchfork, period_doubling, grazing, grazing_impact, other_branch_fold, "
                             "range_end, none")
      .def_readonly("other_orbit", &ps::WindowEnd::other_orbit, "the orbit is the other stable orbit's, not the primary's")
      .def_readonly("orbit", &ps::WindowEnd::orbit)
      .def_readonly("multipliers", &ps::WindowEnd::multipliers)
      .def("describe", &ps::WindowEnd::describe)
      .def("__repr__", &end_repr);

  py::class_<ps::GammaInterval>(m, "GammaInterval", "A window in Gamma: its low and high ends.")
      .def_readonly("low", &ps::GammaInterval::low)
      .def_readonly("high", &ps::GammaInterval::high)
      .def_property_readonly("width", &ps::GammaInterval::width)
      .def("__repr__", [](const ps::GammaInterval& i) {
        return fmt::format("GammaInterval({:.12g} < Gamma < {:.12g})", i.low.gamma, i.high.gamma);
      });

  py::class_<ps::AttractorInterval>(m, "AttractorInterval", "A unique-attractor interval (a bisected basin check).")
      .def_readonly("low", &ps::AttractorInterval::low)
      .def_readonly("high", &ps::AttractorInterval::high)
      .def_readonly("resolution", &ps::AttractorInterval::resolution, "bisection resolution on each end (Gamma)")
      .def_readonly("low_reason", &ps::AttractorInterval::low_reason, "what is found just below")
      .def_readonly("high_reason", &ps::AttractorInterval::high_reason, "what is found just above");

  py::class_<ps::ClosedFormWindow>(m, "ClosedFormWindow", "The paper's closed-form window (the g = 0 limit).")
      .def_readonly("sigma", &ps::ClosedFormWindow::sigma, "sigma = pi (1 + eps) / (2 (1 - eps))")
      .def_readonly("gamma_min", &ps::ClosedFormWindow::gamma_min, "the fold, H / (2 sqrt(1 + sigma^2))")
      .def_readonly("gamma_max", &ps::ClosedFormWindow::gamma_max, "the symmetry-breaking pitchfork")
      .def("__repr__", [](const ps::ClosedFormWindow& c) {
        return fmt::format("ClosedFormWindow(sigma={:.12g}, gamma_min={:.12g}, gamma_max={:.12g})", c.sigma, c.gamma_min,
                           c.gamma_max);
      });

  py::class_<WindowResult>(m, "WindowResult", "The PS windows of one species at three levels (as `syncseg window`).")
      .def_readonly("species", &WindowResult::species)
      .def_property_readonly("eps", [](const WindowResult& r) { return r.params.restitution; })
      .def_property_readonly("stable", [](const WindowResult& r) { return r.windows.stable; },
                             "level 1: the primary orbit's stable interval (None: no window)")
      .def_property_readonly("unique", [](const WindowResult& r) { return r.windows.unique; },
                             "level 2: the unique period-1 intervals")
      .def_property_readonly("other_stable",
                             [](const WindowResult& r) { return r.windows.other_stable(); },
                             "the stable pieces of the period-1 family beyond the primary orbit's, which no "
                             "level counts (e.g. the family restabilised past a period-doubling gap)")
      .def_property_readonly("attractor",
                             [](const WindowResult& r) -> py::object {
                               if (!r.attractor) return py::none();
                               return py::cast(r.attractor->intervals);
                             },
                             "level 3: the unique-attractor intervals (None: not computed)")
      .def_property_readonly("basin_checks", [](const WindowResult& r) { return r.attractor ? r.attractor->basin_checks : 0; })
      .def_readonly("closed", &WindowResult::closed, "the closed forms")
      .def_property_readonly("error", &WindowResult::error, "largest error bound at the reported ends (Gamma)")
      .def_property_readonly("max_error", [](const WindowResult& r) { return r.windows.max_error; },
                             "largest error bound over every stable piece")
      .def_property_readonly("orbit_evaluations", [](const WindowResult& r) { return r.windows.orbit_evaluations; })
      .def("report", &WindowResult::report)
      .def("__repr__", &WindowResult::report);

  const ps::OrbitParams p0;
  const ps::WindowOptions w0;
  const tools::AttractorRequest a0 = [] {
    tools::SceneDocument doc = tools::SceneDocument::empty();
    doc.check(tools::window_scene_schema());
    return tools::read_attractor_request(doc);
  }();
  m.def(
      "window",
      [](py::object eps, py::object H, py::object f, py::object g, py::object gamma_low, py::object gamma_high,
         py::object grid, py::object max_gamma_step, py::object parameter_tolerance, bool attractor,
         py::object velocity_samples, py::object phase_samples, py::object probe_step, py::object resolution) {
        return find_window({eps, H, f, g, gamma_low, gamma_high, grid, max_gamma_step, parameter_tolerance, attractor,
                            velocity_samples, phase_samples, probe_step, resolution});
      },
      "The PS windows in Gamma of one species, as `syncseg window` computes them: level 1 `stable` and level 2\n"
      "`unique` (each end a root of its boundary condition, with its mechanism, orbit, multipliers and error\n"
      "bound), level 3 `attractor` (a bisected basin check, when attractor=True: ~2 s at the paper's\n"
      "parameters; Ctrl-C stops it between two basin checks), and the closed forms.\n\n"
      "eps: bead-plate restitution in [0, 1); H: room h - 1 (bead diameters); f: drive frequency (1/time\n"
      "unit); g: gravity (bead diameters / time unit^2); gamma_low, gamma_high: the searched Gamma range\n"
      "(bead diameters); grid, max_gamma_step, parameter_tolerance (periods): the scan (ps::WindowOptions);\n"
      "velocity_samples x phase_samples: the basin check's initial conditions; probe_step, resolution: the\n"
      "attractor level's probe spacing and bisection resolution (bead diameters).\n"
      "Raises ValueError with `syncseg window`'s message, the keyword standing for the flag.",
      py::arg("eps") = p0.restitution, py::arg("H") = p0.room, py::arg("f") = p0.frequency, py::arg("g") = p0.gravity,
      py::arg("gamma_low") = w0.gamma_low, py::arg("gamma_high") = w0.gamma_high, py::arg("grid") = w0.grid,
      py::arg("max_gamma_step") = w0.max_gamma_step, py::arg("parameter_tolerance") = w0.parameter_tolerance,
      py::arg("attractor") = true, py::arg("velocity_samples") = a0.basin.velocity_samples,
      py::arg("phase_samples") = a0.basin.phase_samples, py::arg("probe_step") = a0.probe_step,
      py::arg("resolution") = a0.resolution);

  py::class_<ps::OrbitInfo>(m, "OrbitInfo", "A period-1 orbit with its stability and admissibility.")
      .def_readonly("orbit", &ps::OrbitInfo::orbit)
      .def_readonly("multipliers", &ps::OrbitInfo::multipliers)
      .def_property_readonly("stable", &ps::OrbitInfo::stable)
      .def_property_readonly("admissible", &ps::OrbitInfo::admissible)
      .def_readonly("residual", &ps::OrbitInfo::residual, "scaled residual of the orbit equations")
      .def_readonly("recovery_time", &ps::OrbitInfo::recovery_time, "tau1 = T / ln(1/max|lambda|) (time units)")
      .def_readonly("symmetric_line", &ps::OrbitInfo::symmetric_line);

  py::class_<ps::OrbitSet>(m, "OrbitSet", "Every period-1 orbit at one Gamma.")
      .def_readonly("gamma", &ps::OrbitSet::gamma)
      .def_readonly("orbits", &ps::OrbitSet::orbits)
      .def_readonly("max_residual", &ps::OrbitSet::max_residual)
      .def_property_readonly("admissible_count", &ps::OrbitSet::admissible_count)
      .def_property_readonly("stable_count", &ps::OrbitSet::stable_count)
      .def("report", &ps::OrbitSet::report)
      .def("__repr__", &ps::OrbitSet::report);

  const ps::OrbitSolverOptions o0;
  m.def(
      "orbit",
      [](py::object gamma, py::object eps, py::object H, py::object f, py::object g, py::object grid,
         py::object time_tolerance, py::object edge, bool polish) {
        // The keywords set `syncseg orbit`'s scene keys, as its flags do: its checks, its messages.
        tools::SceneDocument doc = tools::SceneDocument::empty();
        set_physics(doc, eps, H, f, g);
        set_keywords(doc, {{"drive.amplitude", "gamma", gamma},
                           {"solver.grid", "grid", grid, Type::Integer},
                           {"solver.time_tolerance", "time_tolerance", time_tolerance},
                           {"solver.edge", "edge", edge}});
        doc.set("solver.polish", polish, "polish");
        doc.check(tools::orbit_scene_schema());
        const tools::OrbitScene scene = tools::read_orbit_scene(doc);
        const ps::OrbitParams p = tools::with_restitution(scene.base, scene.species.front().restitution);
        py::gil_scoped_release release;
        return ps::all_orbits(p, scene.gamma, scene.options);
      },
      "Every period-1 orbit at amplitude gamma (bead diameters), admissible or not (ps::all_orbits).\n"
      "eps: bead-plate restitution in [0, 1); H: room (bead diameters); f: frequency (1/time unit); g: gravity;\n"
      "grid: T1 samples over a period; time_tolerance: bracket on T1 (periods); edge: T1 searched in\n"
      "[edge, 1 - edge] periods; polish: check each orbit with GSL's multiroot solver.\n"
      "Raises ValueError with `syncseg orbit`'s message, the keyword standing for the flag.",
      py::arg("gamma"), py::arg("eps") = p0.restitution, py::arg("H") = p0.room, py::arg("f") = p0.frequency,
      py::arg("g") = p0.gravity, py::arg("grid") = o0.grid, py::arg("time_tolerance") = o0.time_tolerance,
      py::arg("edge") = o0.edge, py::arg("polish") = o0.polish);

  py::class_<WindowMapResult>(m, "WindowMap", "The windows over one axis: (species x points) arrays, NaN where none.")
      .def_property_readonly("axis", [](const WindowMapResult& r) { return std::string(ps::to_string(r.map.axis)); })
      .def_property_readonly("values", [](const WindowMapResult& r) {
        std::vector<double> v;
        for (const auto& p : r.map.points) v.push_back(p.axis_value);
        return to_array(v);
      })
      .def_property_readonly("species", [](const WindowMapResult& r) {
        std::vector<std::string> names;
        if (!r.map.points.empty())
          for (const auto& s : r.map.points.front().species) names.push_back(s.species.name);
        return names;
      })
      .def_property_readonly("stable_low", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.stable ? s.stable->low.gamma : kNaN; });
      })
      .def_property_readonly("stable_high", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.stable ? s.stable->high.gamma : kNaN; });
      })
      .def_property_readonly("unique_low", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.unique.empty() ? kNaN : s.unique.front().low.gamma; });
      }, "the first unique period-1 interval's low end")
      .def_property_readonly("unique_high", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.unique.empty() ? kNaN : s.unique.back().high.gamma; });
      }, "the last unique period-1 interval's high end")
      .def_property_readonly("closed_min", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.closed.gamma_min; });
      })
      .def_property_readonly("closed_max", [](const WindowMapResult& r) {
        return r.table([](const ps::SpeciesWindow& s) { return s.closed.gamma_max; });
      })
      .def_property_readonly("max_error", [](const WindowMapResult& r) { return r.map.max_error; })
      .def("report", &WindowMapResult::report)
      .def("__repr__", &WindowMapResult::report);

  m.def(
      "window_map",
      [](py::object values, const std::string& axis, py::object eps, const std::vector<std::string>& species,
         py::object H, py::object f, py::object g, py::object gamma_low, py::object gamma_high, py::object grid) {
        // The keywords set `syncseg windows-map`'s scene keys, as its flags do (values: --values).
        const std::size_t eps_count = py::len(eps);
        if (species.size() != eps_count)
          throw py::value_error(fmt::format("species = {} names, eps = {} values: allowed one name per eps",
                                            species.size(), eps_count));
        tools::SceneDocument doc = tools::SceneDocument::empty();
        std::size_t k = 0;
        for (py::handle e : eps) doc.set("species." + species[k++] + ".restitution", number_keyword(e, "eps"), "eps");
        set_keywords(doc, {{"axis.values", "values", values, Type::Numbers},
                           {"gap.H", "H", H},
                           {"drive.frequency", "f", f},
                           {"gravity", "g", g},
                           {"window.gamma_low", "gamma_low", gamma_low},
                           {"window.gamma_high", "gamma_high", gamma_high},
                           {"window.grid", "grid", grid, Type::Integer}});
        doc.set("axis.spacing", std::string("list"), "values");
        doc.set("axis.name", cli_axis_name(axis), "axis");
        doc.check(tools::windows_map_scene_schema());
        const tools::WindowsMapScene scene = tools::read_windows_map_scene(doc);
        std::vector<ps::SpeciesSpec> specs;
        for (const auto& s : scene.species) specs.push_back({s.name, s.restitution});
        // The values in the caller's order, repeats kept (the scene's are sorted): one point each.
        const std::vector<double> points = values.cast<std::vector<double>>();
        py::gil_scoped_release release;
        // An exception thrown by the progress callback abandons the map (Ctrl-C).
        return WindowMapResult{
            ps::window_map(scene.base, specs, scene.axis, points, scene.options, [](double) { check_signals(); })};
      },
      "The windows of each species (eps[k], named species[k]) at each of `values` on `axis`: frequency (f,\n"
      "1/time unit), H (bead diameters), gravity (g) or restitution (eps); the other parameters are H, f, g.\n"
      "Returns a WindowMap of (species x points) numpy arrays of Gamma (bead diameters), NaN where none.\n"
      "Interruptible by Ctrl-C between window searches. Raises ValueError with `syncseg windows-map`'s\n"
      "message, the keyword standing for the flag (values: --values).",
      py::arg("values"), py::arg("axis") = "frequency", py::arg("eps") = std::vector<double>{0.5, 0.8},
      py::arg("species") = std::vector<std::string>{"A", "B"}, py::arg("H") = p0.room, py::arg("f") = p0.frequency,
      py::arg("g") = p0.gravity, py::arg("gamma_low") = w0.gamma_low, py::arg("gamma_high") = w0.gamma_high,
      py::arg("grid") = w0.grid);

  m.def(
      "closed_forms",
      [](py::handle eps, py::handle H) {
        // Core's check first: the call stays a microsecond (`syncseg bench python`); a value it
        // refuses goes through `syncseg windows-map`'s schema for the CLI's message.
        try {
          return ps::closed_form_window(number_keyword(eps, "eps"), number_keyword(H, "H"));
        } catch (const core::ParameterError&) {
          check_closed_forms_keywords(eps, H);
          throw;  // the schema took it: core's own message
        }
      },
      "The paper's closed-form window of the g = 0 model: Gamma_min = H/(2 sqrt(1+sigma^2)) (the fold) and\n"
      "Gamma_max = H sqrt(16 sigma^2 + pi^4)/(2 sigma (pi^2 - 4)) (the pitchfork), 2 sigma = pi(1+eps)/(1-eps).\n"
      "eps in [0, 1); H > 0 (bead diameters); Gamma in bead diameters. Raises ValueError with\n"
      "`syncseg windows-map`'s message.",
      py::arg("eps") = p0.restitution,
      py::arg("H") = p0.room);
}

}  // namespace syncseg::python
