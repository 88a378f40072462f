#pragma once
// The third window level, unique attractor: every initial condition ends on the primary
// period-1 orbit. Initial conditions are sampled in the (V, φ) plane of bottom impacts
// (a stratified, seeded grid: incoming velocity V in [V_low, 0) relative to the orbit's
// scale, phase φ in [0, 2π)), each run through core's engine for long enough that the
// primary orbit's slowest transient, max|λ|^n, has decayed below the match tolerance;
// then the final motion is classified.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"
#include "syncseg/ps_analysis/windows.hpp"

namespace syncseg::ps {

enum class Attractor : std::uint8_t {
  Primary,         ///< the primary period-1 orbit
  OtherPeriodOne,  ///< a different period-1 orbit (one bottom, one top impact per period)
  PeriodN,         ///< a longer-period orbit (n = 2..max_period)
  Riding,          ///< a cycle with chattering / riding on a plate
  Undetermined     ///< none of these within the run (chaotic, or too slow to tell)
};

const char* to_string(Attractor a) noexcept;

struct BasinOptions {
  int velocity_samples = 12;        ///< grid rows in V
  int phase_samples = 16;           ///< grid columns in φ
  double velocity_span = 2.0;       ///< V in [-span·Γω_scale, 0), Γω_scale = max(Γω, √(gH))
  int min_transient_periods = 200;  ///< at least this long before classifying
  int max_transient_periods = 5000; ///< at most (near a boundary the transient diverges)
  int record_periods = 16;          ///< periods inspected after the transient
  int max_period = 8;               ///< longest period-n orbit recognised
  double match_tolerance = 1e-6;    ///< relative tolerance on (V, φ) to call two impacts equal
  std::uint64_t seed = 1;           ///< jitter of the stratified grid (core/random.hpp: the same on any platform)
  void validate() const;
};

struct BasinResult {
  double gamma = 0.0;
  int samples = 0;
  std::map<Attractor, int> counts;
  int transient_periods = 0;   ///< used for every sample
  double primary_fraction() const;
  bool unique() const { return samples > 0 && primary_fraction() == 1.0; }
  std::string report() const;
};

/// The transient run before classifying, in periods: long enough for the primary orbit's
/// slowest linear transient, |λ|max^n, to fall below the match tolerance (x 3 for the
/// nonlinear approach), within [min_transient_periods, max_transient_periods].
int basin_transient_periods(double primary_max_modulus, const BasinOptions& options);

/// Where the bead in `state` ends: run it `transient_periods`, then classify the next
/// `record_periods` (state is advanced). What sample_basin does for each of its starts;
/// public for censuses with other distributions of initial conditions.
Attractor classify_motion(const core::BounceEngine& engine, core::BeadState& state, const Orbit& primary,
                          int transient_periods, const BasinOptions& options);

/// Sample the basin at Γ, given the primary orbit there (from the window scan).
BasinResult sample_basin(const OrbitParams& params, const Orbit& primary, double primary_max_modulus,
                         const BasinOptions& options = {});

struct AttractorInterval {
  double low = 0.0, high = 0.0;
  double resolution = 0.0;      ///< bisection resolution on each end
  std::string low_reason, high_reason;  ///< what is found just outside each end
};

struct AttractorWindow {
  std::vector<AttractorInterval> intervals;
  int basin_checks = 0;
  double probe_step = 0.0;  ///< holes (and unique islands between holes) narrower than this may be missed
  std::string report() const;
};

/// The most probes unique_attractor_window makes: a million basin checks is hours of work,
/// more is a typo (a probe_step of 1e-300 overflowed the probe count's int and ran 2 probes).
inline constexpr double kMaxAttractorProbes = 1e6;

/// Level 3: within each unique-period-1 interval, where the basin check passes. The
/// interval is probed every `probe_step` in Γ (the attractor set can have holes: riding or
/// longer-period attractors appear in narrow Γ ranges, so the probe must be fine), then every
/// pass/fail change is bisected to `resolution` (absolute, in Γ). Holes narrower than the
/// probe step can be missed; the report says so. `progress` (may be empty) is called with the
/// fraction of the probes done (the bisections after them are a few checks each); it must not
/// throw. `stop` (may be null), set from another thread, abandons the scan before its next basin
/// check with AttractorScanStopped: the way to stop it promptly (a Ctrl-C), since a check can
/// take a fraction of a second and the bisections report no progress.
/// ParameterError("attractor.probe_step") when the intervals would take more than
/// kMaxAttractorProbes probes.
AttractorWindow unique_attractor_window(const OrbitParams& params, const WindowReport& windows,
                                        const BasinOptions& basin = {}, double probe_step = 2e-3,
                                        double resolution = 2.5e-4,
                                        const std::function<void(double)>& progress = {},
                                        const std::atomic<bool>* stop = nullptr);

/// unique_attractor_window was stopped by its `stop` flag: there is no partial result.
class AttractorScanStopped : public std::runtime_error {
 public:
  explicit AttractorScanStopped(int basin_checks);
  int basin_checks;  ///< the checks done before the stop was seen
};

}  // namespace syncseg::ps
