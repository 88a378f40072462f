#include "syncseg/ps_analysis/phase_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"

namespace syncseg::ps {
namespace {

using core::kTwoPi;

// The shortest arc holding every phase: 2π minus the largest gap between neighbours.
double circular_spread(std::vector<double> phases) {
  if (phases.empty()) return core::kNaN;
  std::sort(phases.begin(), phases.end());
  double largest_gap = phases.front() + kTwoPi - phases.back();
  for (std::size_t i = 1; i < phases.size(); ++i) largest_gap = std::max(largest_gap, phases[i] - phases[i - 1]);
  return kTwoPi - largest_gap;
}

}  // namespace

void PhaseHistogramOptions::validate() const {
  core::require_non_negative("histogram.gamma_low", gamma_low);
  core::require_positive("histogram.gamma_high", gamma_high);
  if (!(gamma_high > gamma_low))
    throw core::ParameterError("histogram.gamma_high", gamma_high, "> histogram.gamma_low");
  if (gamma_steps < 2) throw core::ParameterError("histogram.gamma_steps", gamma_steps, ">= 2");
  if (beads < 1) throw core::ParameterError("histogram.beads", beads, ">= 1");
  if (transient_periods < 0) throw core::ParameterError("histogram.transient_periods", transient_periods, ">= 0");
  if (record_periods < 1) throw core::ParameterError("histogram.record_periods", record_periods, ">= 1");
  if (phase_bins < 2) throw core::ParameterError("histogram.phase_bins", phase_bins, ">= 2");
  core::require_positive("histogram.velocity_span", velocity_span);
}

PhaseHistogram phase_histogram(const OrbitParams& params, const PhaseHistogramOptions& options,
                               const std::function<void(double)>& progress) {
  params.validate();
  options.validate();
  PhaseHistogram out;
  std::mt19937_64 rng(options.seed);
  const auto bin_of = [&](double phase) {
    const int b = int(phase / kTwoPi * options.phase_bins);
    return std::clamp(b, 0, options.phase_bins - 1);
  };
  for (int k = 0; k < options.gamma_steps; ++k) {
    const double gamma =
        options.gamma_low + (options.gamma_high - options.gamma_low) * double(k) / double(options.gamma_steps - 1);
    const core::BounceEngine engine(params.at(gamma));
    const double v_scale = std::max(gamma * params.omega(), std::sqrt(params.gravity * params.room));
    std::vector<std::int64_t> bottom(std::size_t(options.phase_bins), 0), top(std::size_t(options.phase_bins), 0);
    std::vector<double> bottom_phases;
    int riding = 0;
    for (int b = 0; b < options.beads; ++b) {
      // Spread-out start at t = 0 (plates at their mid position): anywhere in the gap.
      const double z = params.room * core::uniform01(rng);
      const double v = options.velocity_span * v_scale * (2.0 * core::uniform01(rng) - 1.0);
      core::BeadState state = engine.flying(z, v);
      const core::RunSummary transient = engine.run(state, options.transient_periods);
      core::RunSummary rec;
      const auto events = engine.events(state, options.record_periods, &rec);
      if (transient.status == core::RunStatus::RidingForever || rec.status == core::RunStatus::RidingForever) ++riding;
      for (const auto& ev : events) {
        if (ev.kind != core::EventKind::Impact) continue;
        if (ev.plate == core::Plate::Bottom) {
          ++bottom[std::size_t(bin_of(ev.phase()))];
          bottom_phases.push_back(ev.phase());
        } else {
          ++top[std::size_t(bin_of(ev.phase()))];
        }
      }
    }
    out.gammas.push_back(gamma);
    out.bottom.push_back(std::move(bottom));
    out.top.push_back(std::move(top));
    out.riding_forever.push_back(riding);
    out.bottom_spread.push_back(circular_spread(std::move(bottom_phases)));
    if (progress) progress(double(k + 1) / double(options.gamma_steps));
  }
  return out;
}

}  // namespace syncseg::ps
