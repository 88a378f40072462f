#pragma once
// `syncseg report accuracy`: work-precision diagrams, one section per method family. Each
// section measures error against an independent reference and time per call (medians of
// repeats, steady_clock), writes <section>_work_precision.csv and a log-log PNG, and returns
// a few summary lines. The error computations are separate functions so tests can check
// them without the timings.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/plates.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/io/output.hpp"

namespace syncseg::tools {

struct AccuracyOptions {
  bool full = false;              ///< the expensive settings (more cases, denser censuses)
  double min_block_seconds = 0.01;  ///< each timed block lasts at least this long
  int repeats = 5;                ///< timed blocks per setting (their median is reported)
  std::uint64_t seed = 1;         ///< of every sampled case
  bool keep_script = false;       ///< keep the gnuplot scripts
  void validate() const;
};

struct SectionSummary {
  std::string section;
  std::vector<std::string> lines;
  double seconds = 0.0;               ///< this run's wall time
  double full_work_ratio = 1.0;       ///< the --full form's work over this run's (1 when this is --full)
};

/// The median of `values` (NaN when empty).
double median_of(std::vector<double> values);

/// Seconds per call of `call`: blocks of n calls, n chosen so a block lasts at least
/// options.min_block_seconds, timed options.repeats times with steady_clock; the median.
template <class Call>
double seconds_per_call(const AccuracyOptions& options, Call&& call) {
  using Clock = std::chrono::steady_clock;
  auto elapsed = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const auto t0 = Clock::now();
  call();
  const double once = std::max(elapsed(t0), 1e-9);
  const auto n = std::max<std::int64_t>(1, std::int64_t(std::ceil(options.min_block_seconds / once)));
  std::vector<double> per_call;
  for (int r = 0; r < options.repeats; ++r) {
    const auto start = Clock::now();
    for (std::int64_t k = 0; k < n; ++k) call();
    per_call.push_back(elapsed(start) / double(n));
  }
  return median_of(per_call);
}

/// One point of a work-precision diagram.
struct WorkPrecisionRow {
  std::string method;
  double setting = 0.0;       ///< the tolerance or step swept
  int repeats = 0;
  double seconds_per_call = 0.0;
  double median_error = 0.0;
  double max_error = 0.0;
  std::string reference;
};

/// <section>_work_precision.csv and .png (log-log, error against seconds per call, one line
/// per method, points labelled with the setting), staged in `batch`.
void write_work_precision(OutputBatch& batch, const std::string& section, const std::string& error_label,
                          const std::vector<WorkPrecisionRow>& rows, const AccuracyOptions& options);

// ---- core_contact -------------------------------------------------------------------

/// A sampled first-contact problem with its reference time (long-double scan + bisection,
/// bench/contact_reference.hpp: independent of the solver's code).
struct ContactCase {
  core::BeadPlateParams params;
  core::FlightStart start;
  long double reference_time = 0;
};

/// `count` flights from random starts between the plates at the paper's parameters (A, f = 50,
/// H = 0.5, Γ in the PS window), each with its reference; seeded.
std::vector<ContactCase> sample_contact_cases(int count, std::uint64_t seed);

struct ContactErrors {
  std::vector<double> errors;           ///< |time - reference| / T per case
  std::vector<double> reported;         ///< the solver's time_error / T per case
  int misses = 0;                       ///< cases where the solver found another contact (none expected)
  int unbounded = 0;                    ///< cases where the true error exceeds time_error
};

/// The solver at `tolerance` (periods) on every case, against the reference.
ContactErrors contact_errors(const std::vector<ContactCase>& cases, double tolerance);

SectionSummary run_core_contact(const AccuracyOptions& options, OutputBatch& batch);

// ---- core_engine --------------------------------------------------------------------

/// The one-bead engine's impact times against a long-double one-bead simulation (written
/// from the physics, no shared code), impact by impact from the same start at t = 0.
struct EngineErrors {
  std::vector<double> errors;  ///< |t_k - t_ref,k| in periods, k = 1..impacts
  int impacts = 0;             ///< compared
  bool chattered = false;      ///< stopped: the engine summed a chattering sequence (the reference does not)
  bool diverged = false;       ///< stopped: the two met different plates (chaotic separation)
};
struct ReferenceImpact {
  core::Plate plate = core::Plate::Bottom;
  long double periods = 0;  ///< absolute time, periods
};
/// The first `count` impacts of a bead flying from (z0, v0) at t = 0, in long double (fewer
/// if the reference finds no contact within 64 periods).
std::vector<ReferenceImpact> reference_impacts(const core::BeadPlateParams& params, double z0, double v0, int count);
EngineErrors engine_errors(const core::BeadPlateParams& params, double z0, double v0,
                           const std::vector<ReferenceImpact>& reference, const core::ContactOptions& contact);

SectionSummary run_core_engine(const AccuracyOptions& options, OutputBatch& batch);

// ---- ps_orbit, ps_window, ps_jacobian (accuracy_ps.cpp) ------------------------------

/// The stable orbit at Γ from all_orbits against its 50-digit root.
struct OrbitErrors {
  bool found = false;      ///< a stable orbit and a converged reference
  double phi1 = 0.0;       ///< |φ1 - ref|, rad
  double V = 0.0;          ///< |V - ref| / |ref|
  double multipliers = 0.0;  ///< max |λ - ref| over the pair
};
OrbitErrors orbit_errors(const ps::OrbitParams& params, double gamma, const ps::OrbitSolverOptions& options);

/// The window's stable ends and the unique level's high end against their 50-digit roots
/// (g > 0) or the closed forms (g = 0, Fold and Pitchfork ends only).
struct WindowEndError {
  ps::BoundaryKind kind = ps::BoundaryKind::None;
  double gamma = 0.0, reference = 0.0, error = 0.0, reported = 0.0;
};
struct WindowErrors {
  std::vector<WindowEndError> ends;
};
WindowErrors window_errors(const ps::OrbitParams& params, const ps::WindowOptions& options);

/// D at the stable orbit against the 50-digit D: analytic, and central differences at each
/// relative step (h |V| in V, h in φ); errors max |ΔD| / max |D_ref|.
struct JacobianErrors {
  bool found = false;
  double analytic = 0.0;
  std::vector<double> finite_difference;
};
JacobianErrors jacobian_errors(const ps::OrbitParams& params, double gamma, const std::vector<double>& steps);

SectionSummary run_ps_orbit(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_ps_window(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_ps_jacobian(const AccuracyOptions& options, OutputBatch& batch);

// ---- attractor ----------------------------------------------------------------------

/// Which starts a census draws.
enum class StartDistribution : std::uint8_t {
  Impacts,  ///< bottom impacts, V uniform in [-2 v_scale, 0), φ uniform (ps::sample_basin's range)
  Gap       ///< heights uniform in (0, H), speeds uniform in [-30, 30] (`syncseg bounce`'s)
};
const char* to_string(StartDistribution d) noexcept;

/// At one Γ: how many of `count` starts of `distribution` do not end on the primary orbit,
/// classified by ps::classify_motion after `transient` periods (run in one piece).
struct CensusPoint {
  double gamma = 0.0;
  StartDistribution distribution = StartDistribution::Impacts;
  int starts = 0;
  int off_primary = 0;          ///< ending elsewhere (riding, other orbit, undetermined)
  int fragile = 0;              ///< of those, ending on the primary after a rounding-size nudge
  bool unique_period_one = true;  ///< the primary is the only stable admissible period-1 orbit
};

/// ε = 0.5, H = 0.5, f = 50, g = 980 (species A of the paper).
CensusPoint census_point(double gamma, StartDistribution distribution, int count, std::uint64_t seed,
                         bool test_fragility);

SectionSummary run_attractor(const AccuracyOptions& options, OutputBatch& batch);

}  // namespace syncseg::tools
