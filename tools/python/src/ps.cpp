// The PS analysis (ps_analysis/): window() at the three levels, orbit(), window_map() and
// closed_forms(). window() reads its keywords as `syncseg window` reads its scene keys (the
// same schema, the same validation), so a bad value raises ValueError with the CLI's message,
// the keyword standing where the CLI names its flag ("H: key 'gap.H' = -1 is out of range: ...").

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "syncseg/core/constants.hpp"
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
  double eps, H, f, g, gamma_low, gamma_high;
  std::int64_t grid;
  double max_gamma_step, parameter_tolerance;
  bool attractor;
  std::int64_t velocity_samples, phase_samples;
  double probe_step, resolution;
};

WindowResult find_window(const WindowArgs& a) {
  using tools::SceneDocument;
  SceneDocument doc = SceneDocument::empty();
  // Each keyword sets its scene key, as a flag of `syncseg window` does; messages name the keyword.
  doc.set("species.A.restitution", a.eps, "eps");
  doc.set("gap.H", a.H, "H");
  doc.set("drive.frequency", a.f, "f");
  doc.set("gravity", a.g, "g");
  doc.set("window.gamma_low", a.gamma_low, "gamma_low");
  doc.set("window.gamma_high", a.gamma_high, "gamma_high");
  doc.set("window.grid", a.grid, "grid");
  doc.set("window.max_gamma_step", a.max_gamma_step, "max_gamma_step");
  doc.set("window.parameter_tolerance", a.parameter_tolerance, "parameter_tolerance");
  doc.set("attractor.enabled", a.attractor, "attractor");
  doc.set("attractor.velocity_samples", a.velocity_samples, "velocity_samples");
  doc.set("attractor.phase_samples", a.phase_samples, "phase_samples");
  doc.set("attractor.probe_step", a.probe_step, "probe_step");
  doc.set("attractor.resolution", a.resolution, "resolution");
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
    r.attractor = r.windows.unique.empty()
                      ? ps::AttractorWindow{}
                      : ps::unique_attractor_window(r.params, r.windows, attractor.basin, attractor.probe_step,
                                                    attractor.resolution);
    check_signals();
  }
  return r;
}

ps::OrbitParams orbit_params(double eps, double H, double f, double g) {
  const ps::OrbitParams p{.restitution = eps, .room = H, .frequency = f, .gravity = g};
  p.validate();
  return p;
}

ps::MapAxis parse_axis(const std::string& axis) {
  for (auto a : {ps::MapAxis::Frequency, ps::MapAxis::Room, ps::MapAxis::Gravity, ps::MapAxis::Restitution})
    if (axis == ps::to_string(a)) return a;
  if (axis == "f") return ps::MapAxis::Frequency;
  if (axis == "g") return ps::MapAxis::Gravity;
  if (axis == "eps") return ps::MapAxis::Restitution;
  throw py::value_error(fmt::format("axis = '{}' is not an axis: allowed frequency (f), H, gravity (g), restitution (eps)",
                                    axis));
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
      [](double eps, double H, double f, double g, double gamma_low, double gamma_high, std::int64_t grid,
         double max_gamma_step, double parameter_tolerance, bool attractor, std::int64_t velocity_samples,
         std::int64_t phase_samples, double probe_step, double resolution) {
        return find_window({eps, H, f, g, gamma_low, gamma_high, grid, max_gamma_step, parameter_tolerance, attractor,
                            velocity_samples, phase_samples, probe_step, resolution});
      },
      "The PS windows in Gamma of one species, as `syncseg window` computes them: level 1 `stable` and level 2\n"
      "`unique` (each end a root of its boundary condition, with its mechanism, orbit, multipliers and error\n"
      "bound), level 3 `attractor` (a bisected basin check, when attractor=True: ~2 s at the paper's\n"
      "parameters; Ctrl-C is seen after it), and the closed forms.\n\n"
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
      [](double gamma, double eps, double H, double f, double g, int grid, double time_tolerance, double edge,
         bool polish) {
        const ps::OrbitParams p = orbit_params(eps, H, f, g);
        const ps::OrbitSolverOptions o{.grid = grid, .time_tolerance = time_tolerance, .edge = edge, .polish = polish};
        o.validate();
        py::gil_scoped_release release;
        return ps::all_orbits(p, gamma, o);
      },
      "Every period-1 orbit at amplitude gamma (bead diameters), admissible or not (ps::all_orbits).\n"
      "eps: bead-plate restitution in [0, 1); H: room (bead diameters); f: frequency (1/time unit); g: gravity;\n"
      "grid: T1 samples over a period; time_tolerance: bracket on T1 (periods); edge: T1 searched in\n"
      "[edge, 1 - edge] periods; polish: check each orbit with GSL's multiroot solver.",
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
      [](const std::vector<double>& values, const std::string& axis, const std::vector<double>& eps,
         const std::vector<std::string>& species, double H, double f, double g, double gamma_low, double gamma_high,
         int grid) {
        if (species.size() != eps.size())
          throw py::value_error(fmt::format("species = {} names, eps = {} values: allowed one name per eps",
                                            species.size(), eps.size()));
        const ps::OrbitParams base = orbit_params(ps::OrbitParams{}.restitution, H, f, g);
        std::vector<ps::SpeciesSpec> specs;
        for (std::size_t k = 0; k < eps.size(); ++k) specs.push_back({species[k], eps[k]});
        ps::WindowOptions o;
        o.gamma_low = gamma_low;
        o.gamma_high = gamma_high;
        o.grid = grid;
        o.validate();
        const ps::MapAxis a = parse_axis(axis);
        py::gil_scoped_release release;
        // An exception thrown by the progress callback abandons the map (Ctrl-C).
        return WindowMapResult{ps::window_map(base, specs, a, values, o, [](double) { check_signals(); })};
      },
      "The windows of each species (eps[k], named species[k]) at each of `values` on `axis`: frequency (f,\n"
      "1/time unit), H (bead diameters), gravity (g) or restitution (eps); the other parameters are H, f, g.\n"
      "Returns a WindowMap of (species x points) numpy arrays of Gamma (bead diameters), NaN where none.\n"
      "Interruptible by Ctrl-C between window searches.",
      py::arg("values"), py::arg("axis") = "frequency", py::arg("eps") = std::vector<double>{0.5, 0.8},
      py::arg("species") = std::vector<std::string>{"A", "B"}, py::arg("H") = p0.room, py::arg("f") = p0.frequency,
      py::arg("g") = p0.gravity, py::arg("gamma_low") = w0.gamma_low, py::arg("gamma_high") = w0.gamma_high,
      py::arg("grid") = w0.grid);

  m.def(
      "closed_forms", [](double eps, double H) { return ps::closed_form_window(eps, H); },
      "The paper's closed-form window of the g = 0 model: Gamma_min = H/(2 sqrt(1+sigma^2)) (the fold) and\n"
      "Gamma_max = H sqrt(16 sigma^2 + pi^4)/(2 sigma (pi^2 - 4)) (the pitchfork), 2 sigma = pi(1+eps)/(1-eps).\n"
      "eps in [0, 1); H > 0 (bead diameters); Gamma in bead diameters.",
      py::arg("eps") = p0.restitution,
      py::arg("H") = p0.room);
}

}  // namespace syncseg::python
