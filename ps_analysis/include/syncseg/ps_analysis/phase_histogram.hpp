#pragma once
// The paper's Fig. 3 from core's engine: for each Γ, many beads from spread-out initial
// conditions, the histogram of both plates' phases at the instants of the beads' impacts
// (after a transient). A single phase per plate means PS.

#include <cstdint>
#include <functional>
#include <vector>

#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps {

struct PhaseHistogramOptions {
  double gamma_low = 0.0;       ///< Γ range (inclusive), >= 0
  double gamma_high = 0.3;
  int gamma_steps = 121;        ///< values of Γ; >= 2
  int beads = 20;               ///< initial conditions per Γ
  int transient_periods = 200;  ///< discarded before recording
  int record_periods = 50;      ///< recorded
  int phase_bins = 90;          ///< bins over [0, 2π)
  double velocity_span = 2.0;   ///< initial v uniform in ± span·max(Γω, √(gH))
  std::uint64_t seed = 1;       ///< initial (z, v) of the beads (core/random.hpp: the same on any platform)
  void validate() const;
};

struct PhaseHistogram {
  std::vector<double> gammas;
  std::vector<std::vector<std::int64_t>> bottom;  ///< [Γ index][phase bin]
  std::vector<std::vector<std::int64_t>> top;
  std::vector<int> riding_forever;                ///< beads that ended riding, per Γ
  /// Circular spread of the bottom phases per Γ (0 for one phase); NaN when none.
  std::vector<double> bottom_spread;
};

PhaseHistogram phase_histogram(const OrbitParams& params, const PhaseHistogramOptions& options,
                               const std::function<void(double)>& progress = {});

}  // namespace syncseg::ps
