#pragma once
// The x-y projected order parameter, its correlation length, the mobility against the
// local order parameter, and the segregated/mixed verdict (the paper's Fig. 6).
//
// Order parameter field: the box is divided into G × G square tiles of side `tile`;
// in each, ψ = (n_A - n_B)/(n_A + n_B) (first species against all others). Its
// occupancy-weighted mean square S = Σ n ψ² / Σ n is the segregation statistic: near
// 1/n̄ for a random mixture (counting noise), near 1 when fully segregated.
// Characteristic length L(t) = 2π/k1, k1 the first moment of the circularly averaged
// structure factor of ψ over 0 < k <= k_max; L(t) is fitted by a power law.
// Verdict: S compared with S for the same positions with the species labels randomly
// permuted (`relabellings` times): segregated if S exceeds every relabelled value (so
// p < 1/(M+1)) and S/mean(S_relabelled) > `threshold`.

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

struct SegregationOptions {
  double tile = 3.0;           ///< tile side, bead diameters (>= 1, <= box/2)
  double interval = 1.0;       ///< time between samples
  double start = 0.0;          ///< first sample time
  /// The run's end, if known: a sample time start + k·interval within a rounding of it is
  /// taken as `end` itself (7 · 0.1 is 0.7000000000000001, past t_end = 0.7).
  double end = std::numeric_limits<double>::infinity();
  int relabellings = 199;      ///< M random relabellings for the verdict
  double threshold = 2.0;      ///< S / mean(S_relabelled) above which a state is segregated
  /// Mobility (mean horizontal kinetic energy) against local ψ, in `mobility_bins` bins,
  /// accumulated over two windows of sample times: [early_from, early_to) and [late_from, inf).
  int mobility_bins = 10;
  double early_from = 0.0, early_to = 15.0, late_from = 50.0;
  std::uint64_t seed = 7;
  void validate(double box) const;
};

struct SegregationSample {
  double time = 0.0;
  double statistic = 0.0;          ///< S
  double relabelled_mean = 0.0;    ///< mean S over relabellings
  double relabelled_max = 0.0;
  double length = 0.0;             ///< L(t) = 2π/k1
};

struct PowerLawFit {
  double exponent = 0.0, exponent_error = 0.0;  ///< L ∝ t^exponent, with its standard error
  double prefactor = 0.0;
  int points = 0;
};

/// log L = log a + b log t by least squares over the points (t, L) with t > 0 and finite
/// L > 0, with the standard error of b; fewer than three such points (or all at one t)
/// give no fit (exponent 0).
PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& points);

struct Verdict {
  bool segregated = false;
  double ratio = 0.0;        ///< S / mean(S_relabelled)
  double p_value = 1.0;      ///< (1 + #relabelled >= S) / (M + 1)
  double confidence = 0.0;   ///< 1 - p_value
  std::string report() const;
};

/// The verdict a sample gives (as SegregationObserver::verdict() for the last one): S above
/// every relabelled value and S / mean(S_relabelled) > threshold.
bool is_segregated(const SegregationSample& s, double threshold) noexcept;

class SegregationObserver : public Observer {
 public:
  SegregationObserver(const SystemParams& params, SegregationOptions options);

  double next_sample() const override { return next_; }
  /// The k-th sample time: start + k·interval, or `end` within a rounding of it.
  double scheduled(std::size_t k) const noexcept;
  void on_sample(const Simulation& sim) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const std::vector<SegregationSample>& samples() const noexcept { return samples_; }
  /// The latest field ψ (G × G, row-major, NaN for empty tiles).
  const std::vector<double>& field() const noexcept { return field_; }
  int tiles() const noexcept { return tiles_; }
  /// Power law fitted to L(t) over samples with time >= from.
  PowerLawFit fit_length(double from) const;
  /// Verdict from the last sample.
  Verdict verdict() const;
  /// Mobility against local ψ: bin centres, and per bin the mean horizontal kinetic energy
  /// (NaN where empty) and the number of bead samples, early or late window.
  std::vector<double> mobility_centres() const;
  std::vector<double> mobility(bool late) const;
  const std::vector<std::int64_t>& mobility_counts(bool late) const noexcept { return late ? mob_late_n_ : mob_early_n_; }

  /// S for given tile counts (exposed for tests).
  static double statistic(const std::vector<int>& first, const std::vector<int>& total);

 private:
  double correlation_length(const std::vector<double>& psi) const;

  SystemParams params_;
  SegregationOptions options_;
  int tiles_ = 1;
  double next_ = 0.0;
  std::vector<SegregationSample> samples_;
  std::vector<double> field_;
  std::vector<double> last_relabelled_;  // S of each relabelling at the last sample
  std::vector<double> mob_early_, mob_late_;  // sums of horizontal kinetic energy
  std::vector<std::int64_t> mob_early_n_, mob_late_n_;
};

}  // namespace syncseg::edmd
