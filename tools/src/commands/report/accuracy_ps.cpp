// report accuracy, sections ps_orbit, ps_window and ps_jacobian: the orbit solver, the window
// search and the analytic Jacobian D against ps_analysis/precise_reference (50 digits,
// written from the physics, not from the double route), the closed forms at g = 0, the
// brute-force window route and central finite differences of core's return map.

#include <chrono>
#include <cmath>
#include <complex>
#include <optional>

#include <fmt/format.h>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/phase_histogram.hpp"
#include "syncseg/ps_analysis/precise_reference.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_ps.hpp"

namespace syncseg::tools {
namespace {

constexpr const char* kPrecise = "ps_analysis precise_reference: 50-digit Newton on the orbit equations (cpp_bin_float_50)";

ps::OrbitParams species_params(double restitution, double gravity = 980.0) {
  ps::OrbitParams p;  // the paper's H = 0.5, f = 50
  p.restitution = restitution;
  p.gravity = gravity;
  return p;
}

// The primary (stable admissible) orbit of a set, or nullptr.
const ps::OrbitInfo* stable_orbit(const ps::OrbitSet& set) {
  const ps::OrbitInfo* found = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable()) found = &o;
  return found;
}

// The distance between two multiplier pairs, matched in the order that is closer.
double multiplier_distance(const ps::Multipliers& a, const ps::Multipliers& b) {
  const double same = std::max(std::abs(a.lambda[0] - b.lambda[0]), std::abs(a.lambda[1] - b.lambda[1]));
  const double swapped = std::max(std::abs(a.lambda[0] - b.lambda[1]), std::abs(a.lambda[1] - b.lambda[0]));
  return std::min(same, swapped);
}

struct OrbitCase {
  ps::OrbitParams params;
  double gamma;
};

// Stable orbits of both species inside their windows (A: 0.0525-0.233, B: 0.0178-0.191).
std::vector<OrbitCase> orbit_cases(bool full) {
  std::vector<OrbitCase> out = {{species_params(0.5), 0.07}, {species_params(0.5), 0.15}, {species_params(0.8), 0.05},
                                {species_params(0.8), 0.15}};
  if (full)
    for (const double g : {0.06, 0.1, 0.2, 0.23}) out.push_back({species_params(0.5), g});
  return out;
}

}  // namespace

OrbitErrors orbit_errors(const ps::OrbitParams& params, double gamma, const ps::OrbitSolverOptions& options) {
  OrbitErrors out;
  const ps::OrbitSet set = ps::all_orbits(params, gamma, options);
  // The stable orbit, admissible or not: a loose unpolished solve can be far enough off for
  // core's contact solver to disagree with its impacts, and that error is what is measured.
  const ps::OrbitInfo* o = nullptr;
  for (const auto& candidate : set.orbits)
    if (candidate.multipliers.stable() && candidate.admissibility.approach_bottom > 0.0 &&
        candidate.admissibility.approach_top > 0.0)
      o = &candidate;
  if (!o) return out;
  const ps::PreciseOrbit ref = ps::precise_orbit(params, gamma, o->orbit);
  out.found = ref.converged;
  out.phi1 = std::abs(std::remainder(o->orbit.phi1 - ref.phi1, 2.0 * M_PI));
  out.V = std::abs(o->orbit.V - ref.V) / std::abs(ref.V);
  out.multipliers = multiplier_distance(o->multipliers, ref.multipliers);
  return out;
}

SectionSummary run_ps_orbit(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "ps_orbit";
  const auto cases = orbit_cases(options.full);
  const std::vector<double> tolerances = {1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 1e-15};
  std::vector<WorkPrecisionRow> rows;
  for (const bool polish : {true, false}) {
    const std::string tag = polish ? " (GSL polish on)" : " (polish off)";
    for (const double tol : tolerances) {
      ps::OrbitSolverOptions solver;
      solver.time_tolerance = tol;
      solver.polish = polish;
      std::vector<double> phi, v, lam;
      for (const auto& c : cases) {
        const OrbitErrors e = orbit_errors(c.params, c.gamma, solver);
        if (!e.found) continue;
        phi.push_back(e.phi1);
        v.push_back(e.V);
        lam.push_back(e.multipliers);
      }
      const double t = median_seconds_per_call([&] {
        for (const auto& c : cases) (void)ps::all_orbits(c.params, c.gamma, solver);
      }) / double(cases.size());
      rows.push_back(error_row("phi1 [rad]" + tag, tol, kTimingRepeats, t, median_of(phi), max_of(phi), kPrecise));
      rows.push_back(error_row("V [relative]" + tag, tol, kTimingRepeats, t, median_of(v), max_of(v), kPrecise));
      rows.push_back(
          error_row("multipliers [abs]" + tag, tol, kTimingRepeats, t, median_of(lam), max_of(lam), kPrecise));
      if (polish)
        summary.lines.push_back(fmt::format("time_tolerance {:.0e}: {:.3g} ms per Gamma; max error phi1 {:.1e} rad, "
                                            "V {:.1e} rel, lambda {:.1e}",
                                            tol, t * 1e3, max_of(phi), max_of(v), max_of(lam)));
    }
  }
  summary.lines.push_back(fmt::format("{} orbits (A and B inside their windows), each against its 50-digit root",
                                      cases.size()));
  const std::string error_label = "error of the stable orbit (see method)";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per Gamma, all_orbits (median)");
  finish_summary(summary, options, section_start, 2.0);
  return summary;
}

// ---- ps_window ------------------------------------------------------------------------

WindowErrors window_errors(const ps::OrbitParams& params, const ps::WindowOptions& options) {
  WindowErrors out;
  const ps::WindowReport r = ps::find_windows(params, options);
  if (!r.stable || r.unique.empty()) return out;
  const ps::WindowEnd* ends[] = {&r.stable->low, &r.stable->high, &r.unique.back().high};
  for (const ps::WindowEnd* end : ends) {
    WindowEndError e;
    e.kind = end->kind;
    e.gamma = end->gamma;
    e.reported = end->error;
    if (params.gravity == 0.0) {
      // The closed forms are exact at g = 0: Γ_min the fold, Γ_max the pitchfork.
      const ps::ClosedFormWindow closed = ps::closed_form_window(params.restitution, params.room);
      if (end->kind == ps::BoundaryKind::Fold) e.reference = closed.gamma_min;
      else if (end->kind == ps::BoundaryKind::Pitchfork) e.reference = closed.gamma_max;
      else continue;
    } else {
      const ps::PreciseWindowEnd ref = ps::precise_window_end(params, end->kind, end->orbit);
      if (!ref.converged) continue;
      e.reference = ref.gamma;
    }
    e.error = std::abs(e.gamma - e.reference);
    out.ends.push_back(e);
  }
  return out;
}

SectionSummary run_ps_window(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "ps_window";
  const std::vector<double> tolerances = {1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 1e-15};
  std::vector<WorkPrecisionRow> rows;
  struct Setup {
    const char* name;
    ps::OrbitParams params;
    const char* reference;
  };
  const Setup setups[] = {
      {"find_windows, A (g = 980)", species_params(0.5), kPrecise},
      {"find_windows, B (g = 980)", species_params(0.8), kPrecise},
      {"find_windows, A (g = 0)", species_params(0.5, 0.0), "the closed forms Gamma_min, Gamma_max (exact at g = 0)"}};
  for (const auto& setup : setups) {
    for (const double tol : tolerances) {
      ps::WindowOptions w;
      w.parameter_tolerance = tol;
      const WindowErrors e = window_errors(setup.params, w);
      std::vector<double> errors;
      for (const auto& end : e.ends) errors.push_back(end.error);
      const double t = median_seconds_per_call([&] { (void)ps::find_windows(setup.params, w); });
      rows.push_back(error_row(setup.name, tol, kTimingRepeats, t, median_of(errors), max_of(errors), setup.reference));
      if (tol == tolerances.back() || tol == tolerances.front())
        summary.lines.push_back(fmt::format("{}, parameter_tolerance {:.0e}: {:.3g} ms, max |Gamma - reference| {:.1e} "
                                            "over {} ends",
                                            setup.name, tol, t * 1e3, max_of(errors), e.ends.size()));
    }
  }

  // The brute-force route: Γ scanned with core's engine across A's unique high end (the
  // other branch's fold, 0.2329); the last Γ where every bead locks is the estimate.
  const ps::OrbitParams a = species_params(0.5);
  const WindowErrors exact = window_errors(a, ps::WindowOptions{});
  double target = std::numeric_limits<double>::quiet_NaN();
  for (const auto& end : exact.ends)
    if (end.kind == ps::BoundaryKind::OtherBranchFold) target = end.reference;
  std::vector<double> spacings = {4e-3, 2e-3, 1e-3, 5e-4};
  if (options.full) spacings.insert(spacings.end(), {2.5e-4, 1e-4});
  for (const double spacing : spacings) {
    ps::PhaseHistogramOptions h;
    h.gamma_low = 0.22 + 0.37 * spacing;  // a grid not aligned with the end (aligned grids would all share one error)
    h.gamma_steps = int(std::llround(0.02 / spacing)) + 1;
    h.gamma_high = h.gamma_low + spacing * double(h.gamma_steps - 1);
    h.beads = 8;
    h.transient_periods = 300;
    h.record_periods = 20;
    h.phase_bins = 16;
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const ps::PhaseHistogram hist = ps::phase_histogram(a, h);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    constexpr double kLockedSpread = 1e-6;  // rad: every bead on one orbit (a split shows as O(1))
    std::optional<double> last;
    for (std::size_t k = 0; k < hist.gammas.size(); ++k)
      if (std::isfinite(hist.bottom_spread[k]) && hist.bottom_spread[k] < kLockedSpread && hist.riding_forever[k] == 0)
        last = hist.gammas[k];
    const double error = last ? std::abs(*last - target) : std::numeric_limits<double>::quiet_NaN();
    rows.push_back(error_row("brute force (engine scan, 8 beads), A's unique high end", spacing, 1, seconds, error,
                             error, "precise_window_end (other branch's fold), 50 digits"));
    summary.lines.push_back(fmt::format("brute force, spacing {:.1e}: {:.2f} s (one run), last locked Gamma {}, "
                                        "|error| {:.1e} against {:.6f}",
                                        spacing, seconds, last ? fmt::format("{:.5f}", *last) : "none", error, target));
  }
  const std::string error_label = "|Gamma_end - reference|";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per find_windows call (median; brute force: one run)");
  finish_summary(summary, options, section_start, 4.0);  // the brute force's two finest grids
  return summary;
}

// ---- ps_jacobian ----------------------------------------------------------------------

JacobianErrors jacobian_errors(const ps::OrbitParams& params, double gamma, const std::vector<double>& steps) {
  JacobianErrors out;
  const ps::OrbitSet set = ps::all_orbits(params, gamma);
  const ps::OrbitInfo* o = stable_orbit(set);
  if (!o) return out;
  const ps::PreciseOrbit ref = ps::precise_orbit(params, gamma, o->orbit);
  const double scale = ref.D.cwiseAbs().maxCoeff();
  out.analytic = (ps::orbit_jacobian(params, o->orbit) - ref.D).cwiseAbs().maxCoeff() / scale;
  const core::BounceEngine engine(params.at(gamma));
  for (const double h : steps) {
    const ps::FiniteDifferenceJacobian fd =
        ps::finite_difference_jacobian(engine, o->orbit.V, o->orbit.phi1, h * std::abs(o->orbit.V), h);
    out.finite_difference.push_back(fd.ok ? (fd.D - ref.D).cwiseAbs().maxCoeff() / scale
                                          : std::numeric_limits<double>::quiet_NaN());
  }
  out.found = ref.converged;
  return out;
}

SectionSummary run_ps_jacobian(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "ps_jacobian";
  const std::vector<double> steps = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  const auto cases = orbit_cases(options.full);
  std::vector<std::vector<double>> fd(steps.size());
  std::vector<double> analytic;
  for (const auto& c : cases) {
    const JacobianErrors e = jacobian_errors(c.params, c.gamma, steps);
    if (!e.found) continue;
    analytic.push_back(e.analytic);
    for (std::size_t k = 0; k < steps.size(); ++k) fd[k].push_back(e.finite_difference[k]);
  }
  // Timings at the first case: one analytic D, and one finite-difference D (8 return maps).
  const OrbitCase& c0 = cases.front();
  const ps::OrbitInfo* o = stable_orbit(ps::all_orbits(c0.params, c0.gamma));
  std::vector<WorkPrecisionRow> rows;
  if (o) {
    const ps::Orbit orbit = o->orbit;
    const core::BounceEngine engine(c0.params.at(c0.gamma));
    double sink = 0.0;
    const double t_analytic = median_seconds_per_call([&] { sink += ps::orbit_jacobian(c0.params, orbit)(0, 0); });
    rows.push_back(error_row("analytic D (orbit_jacobian)", 0.0, kTimingRepeats, t_analytic, median_of(analytic),
                             max_of(analytic), kPrecise));
    rows.back().setting = "analytic";  // no step
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const double h = steps[k];
      const double t = median_seconds_per_call([&] {
        sink += ps::finite_difference_jacobian(engine, orbit.V, orbit.phi1, h * std::abs(orbit.V), h).D(0, 0);
      });
      rows.push_back(error_row("central differences of core's return map", h, kTimingRepeats, t, median_of(fd[k]),
                               max_of(fd[k]), kPrecise));
      summary.lines.push_back(fmt::format("step {:.0e}: max relative error {:.1e}", h, max_of(fd[k])));
    }
    if (sink == 0.125) fmt::print("");  // keeps the calls from being optimized away
  }
  summary.lines.push_back(fmt::format("analytic D: max relative error {:.1e} over {} orbits", max_of(analytic),
                                      analytic.size()));
  const std::string error_label = "max |D - D_ref| / max |D_ref|";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per D (median)");
  finish_summary(summary, options, section_start, 2.0);
  return summary;
}

}  // namespace syncseg::tools
