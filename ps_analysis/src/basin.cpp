#include "syncseg/ps_analysis/basin.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

namespace syncseg::ps {
namespace {

using core::kTwoPi;

double circular_distance(double a, double b) { return std::abs(std::remainder(a - b, kTwoPi)); }

// The velocity scale of the (V, φ) grid and of velocity matches: max(Γω, √(gH)).
double basin_velocity_scale(const core::BeadPlateParams& p, double gamma) {
  return std::max(gamma * p.drive.omega(), std::sqrt(p.gravity * p.room));
}

struct Impact {
  double t;      // periods
  double phase;  // reduced
  double v;      // incoming velocity
};

}  // namespace

const char* to_string(Attractor a) noexcept {
  switch (a) {
    case Attractor::Primary: return "primary period-1 orbit";
    case Attractor::OtherPeriodOne: return "another period-1 orbit";
    case Attractor::PeriodN: return "longer-period orbit";
    case Attractor::Riding: return "chattering/riding cycle";
    case Attractor::Undetermined: return "undetermined (chaotic or slow)";
  }
  return "?";
}

void BasinOptions::validate() const {
  if (velocity_samples < 1) throw core::ParameterError("basin.velocity_samples", velocity_samples, ">= 1");
  if (phase_samples < 1) throw core::ParameterError("basin.phase_samples", phase_samples, ">= 1");
  core::require_positive("basin.velocity_span", velocity_span);
  if (min_transient_periods < 1) throw core::ParameterError("basin.min_transient_periods", min_transient_periods, ">= 1");
  if (max_transient_periods < min_transient_periods)
    throw core::ParameterError("basin.max_transient_periods", max_transient_periods, ">= basin.min_transient_periods");
  if (record_periods < 2) throw core::ParameterError("basin.record_periods", record_periods, ">= 2");
  if (max_period < 1 || max_period > record_periods / 2)
    throw core::ParameterError("basin.max_period", max_period, "[1, record_periods/2]");
  core::require_in_closed("basin.match_tolerance", match_tolerance, 1e-14, 1e-1);
}

double BasinResult::primary_fraction() const {
  if (samples == 0) return 0.0;
  const auto it = counts.find(Attractor::Primary);
  return it == counts.end() ? 0.0 : double(it->second) / double(samples);
}

std::string BasinResult::report() const {
  std::ostringstream out;
  out.precision(6);
  out << "Gamma = " << gamma << ": " << samples << " initial conditions, transient " << transient_periods
      << " periods; primary fraction " << primary_fraction();
  for (const auto& [a, n] : counts)
    if (a != Attractor::Primary) out << "; " << to_string(a) << ": " << n;
  return out.str();
}

int basin_transient_periods(double primary_max_modulus, const BasinOptions& options) {
  // Long enough for the slowest linear transient to fall below the tolerance (x 3 for the
  // nonlinear approach), within the configured bounds.
  double needed = options.min_transient_periods;
  if (primary_max_modulus > 0.0 && primary_max_modulus < 1.0)
    needed = std::max(needed, 3.0 * std::log(options.match_tolerance) / std::log(primary_max_modulus));
  return int(std::min(needed, double(options.max_transient_periods)));
}

Attractor classify_motion(const core::BounceEngine& engine, core::BeadState& state, const Orbit& primary,
                          int transient_periods, const BasinOptions& options) {
  const double v_scale = basin_velocity_scale(engine.params(), primary.gamma);
  const double tol = options.match_tolerance;
  const double primary_phase = std::remainder(primary.phi1, kTwoPi);
  const core::RunSummary transient = engine.run(state, transient_periods);
  Attractor verdict = Attractor::Undetermined;
  if (transient.status == core::RunStatus::RidingForever) {
    verdict = Attractor::Riding;
  } else if (transient.status == core::RunStatus::Completed) {
    core::RunSummary rec;
    const auto events = engine.events(state, options.record_periods, &rec);
    std::vector<Impact> bottom;
    int top = 0;
    bool riding = rec.status == core::RunStatus::RidingForever;
    for (const auto& ev : events) {
      if (ev.kind != core::EventKind::Impact) riding = true;
      else if (ev.plate == core::Plate::Bottom) bottom.push_back({ev.time.periods(), ev.phase(), ev.v_before});
      else ++top;
    }
    auto same = [&](const Impact& a, const Impact& b) {
      return circular_distance(a.phase, b.phase) < tol && std::abs(a.v - b.v) < tol * v_scale;
    };
    if (riding) {
      verdict = Attractor::Riding;
    } else if (!bottom.empty()) {
      // The shortest n such that the bottom-impact sequence repeats after n impacts
      // spanning a whole number of periods.
      int period = 0;
      for (int n = 1; n <= options.max_period && period == 0; ++n) {
        if (int(bottom.size()) < 2 * n) break;
        bool repeats = true;
        for (std::size_t k = 0; k + n < bottom.size() && repeats; ++k)
          repeats = same(bottom[k], bottom[k + n]);
        if (repeats) period = n;
      }
      const bool one_each = int(bottom.size()) >= options.record_periods - 1 && int(bottom.size()) <= options.record_periods + 1 &&
                            std::abs(top - int(bottom.size())) <= 1;
      if (period == 1 && one_each) {
        const bool is_primary = circular_distance(bottom.back().phase, primary_phase) < tol &&
                                std::abs(bottom.back().v - primary.V) < tol * v_scale;
        verdict = is_primary ? Attractor::Primary : Attractor::OtherPeriodOne;
      } else if (period >= 1) {
        verdict = Attractor::PeriodN;
      }
    }
  }
  return verdict;
}

BasinResult sample_basin(const OrbitParams& params, const Orbit& primary, double primary_max_modulus,
                         const BasinOptions& options) {
  options.validate();
  const core::BounceEngine engine(params.at(primary.gamma));
  const auto& plates = engine.plates();
  const double v_scale = basin_velocity_scale(engine.params(), primary.gamma);

  BasinResult result;
  result.gamma = primary.gamma;
  result.transient_periods = basin_transient_periods(primary_max_modulus, options);

  std::mt19937_64 rng(options.seed);

  for (int i = 0; i < options.velocity_samples; ++i)
    for (int j = 0; j < options.phase_samples; ++j) {
      // The phase the engine will see: the instant's own, not the one asked for (they differ
      // by a rounding, which could put the start a hair below the plate).
      const core::Instant start = core::Instant::from_phase(kTwoPi * (j + core::uniform01(rng)) / options.phase_samples);
      const double phase = start.phase();
      const double v_rel = options.velocity_span * v_scale * (i + core::uniform01(rng)) / options.velocity_samples;
      const double u = plates.velocity(phase);
      const double incoming = u - std::max(v_rel, 1e-9 * v_scale);
      const double leaving = (1.0 + params.restitution) * u - params.restitution * incoming;
      core::BeadState state =
          engine.flying(plates.contact_height(core::Plate::Bottom, phase), leaving, start);
      const Attractor verdict = classify_motion(engine, state, primary, result.transient_periods, options);
      ++result.counts[verdict];
      ++result.samples;
    }
  return result;
}

std::string AttractorWindow::report() const {
  std::ostringstream out;
  out.precision(6);
  if (intervals.empty()) out << "  unique attractor: none found\n";
  out << "  (probed every " << probe_step
      << " in Gamma: holes narrower than that may be missed, and so may unique islands between holes)\n";
  for (const auto& iv : intervals)
    out << "  unique attractor: " << iv.low << " < Gamma < " << iv.high << " (+-" << iv.resolution
        << "); below: " << iv.low_reason << "; above: " << iv.high_reason << "\n";
  out << "  (" << basin_checks << " basin checks)\n";
  return out.str();
}

AttractorScanStopped::AttractorScanStopped(int checks)
    : std::runtime_error("the unique-attractor scan was stopped after " + std::to_string(checks) + " basin checks"),
      basin_checks(checks) {}

AttractorWindow unique_attractor_window(const OrbitParams& params, const WindowReport& windows,
                                        const BasinOptions& basin, double probe_step, double resolution,
                                        const std::function<void(double)>& progress,
                                        const std::atomic<bool>* stop) {
  basin.validate();
  core::require_positive("attractor.probe_step", probe_step);
  core::require_positive("attractor.resolution", resolution);
  // The bisection can narrow an end to one ulp of Γ, no further: a finer resolution would
  // never be met (1e-17 at Γ ~ 0.2 looped for ever).
  double top = 0.0;
  for (const auto& u : windows.unique) top = std::max(top, std::abs(u.high.gamma));
  const double finest = std::nextafter(top, core::kInf) - top;
  if (resolution < finest) {
    std::ostringstream allowed;
    allowed.precision(3);
    allowed << ">= " << finest << " (one ulp of the window's largest Gamma, " << top
            << ": the finest double precision resolves)";
    throw core::ParameterError("attractor.resolution", resolution, allowed.str());
  }
  AttractorWindow out;
  out.probe_step = probe_step;

  // The basin check at Γ: the unique stable admissible orbit there is the primary one.
  auto check = [&](double gamma, std::string& why) {
    if (stop && stop->load(std::memory_order_relaxed)) throw AttractorScanStopped(out.basin_checks);
    ++out.basin_checks;
    const OrbitSet set = all_orbits(params, gamma);
    const OrbitInfo* primary = nullptr;
    for (const auto& o : set.orbits)
      if (o.admissible() && o.stable()) primary = &o;
    if (!primary || set.stable_count() != 1) {
      why = "no unique stable period-1 orbit";
      return false;
    }
    const BasinResult r = sample_basin(params, primary->orbit, primary->multipliers.max_modulus, basin);
    if (r.unique()) return true;
    why.clear();
    for (const auto& [a, n] : r.counts)
      if (a != Attractor::Primary)
        why += std::string(why.empty() ? "" : ", ") + to_string(a) + " (" + std::to_string(n) + "/" +
               std::to_string(r.samples) + ")";
    return false;
  };
  auto bisect = [&](double good, double bad, std::string& reason) {
    while (std::abs(bad - good) > resolution) {
      const double mid = 0.5 * (good + bad);
      if (mid == good || mid == bad) break;  // adjacent doubles: nothing left between them
      std::string r;
      if (check(mid, r)) good = mid;
      else {
        bad = mid;
        reason = r;
      }
    }
    return 0.5 * (good + bad);
  };

  // Counted in double: the int count is taken only once the total is known to be bounded.
  const auto probes_in = [&](const GammaInterval& u) {
    return std::max(2.0, std::ceil((u.high.gamma - u.low.gamma) / probe_step));
  };
  double probes_total = 0.0, probes_done = 0.0, widths = 0.0;
  for (const auto& u : windows.unique) {
    probes_total += probes_in(u);
    widths += u.high.gamma - u.low.gamma;
  }
  if (probes_total > kMaxAttractorProbes) {
    std::ostringstream allowed;
    allowed.precision(3);
    allowed << ">= " << widths / kMaxAttractorProbes << " (the unique windows' width " << widths << " over at most "
            << kMaxAttractorProbes << " probes)";
    throw core::ParameterError("attractor.probe_step", probe_step, allowed.str());
  }

  for (const auto& u : windows.unique) {
    // Probes strictly inside the interval (its ends are where level 2 itself fails).
    const int n = int(probes_in(u));
    std::vector<double> g;
    std::vector<bool> pass;
    std::vector<std::string> why;
    for (int k = 0; k < n; ++k) {
      const double x = u.low.gamma + (u.high.gamma - u.low.gamma) * (k + 0.5) / n;
      std::string reason;
      g.push_back(x);
      pass.push_back(check(x, reason));
      why.push_back(reason);
      if (progress) progress(++probes_done / probes_total);
    }
    for (int k = 0; k < n; ++k) {
      if (!pass[k] || (k > 0 && pass[k - 1])) continue;
      AttractorInterval iv;
      iv.resolution = resolution;
      if (k == 0) {
        iv.low_reason = "level-2 boundary: " + std::string(to_string(u.low.kind));
        iv.low = bisect(g[0], u.low.gamma, iv.low_reason);
      } else {
        iv.low_reason = why[k - 1];
        iv.low = bisect(g[k], g[k - 1], iv.low_reason);
      }
      int m = k;
      while (m + 1 < n && pass[m + 1]) ++m;
      if (m + 1 == n) {
        iv.high_reason = "level-2 boundary: " + std::string(to_string(u.high.kind));
        iv.high = bisect(g[m], u.high.gamma, iv.high_reason);
      } else {
        iv.high_reason = why[m + 1];
        iv.high = bisect(g[m], g[m + 1], iv.high_reason);
      }
      out.intervals.push_back(iv);
    }
  }
  return out;
}

}  // namespace syncseg::ps
