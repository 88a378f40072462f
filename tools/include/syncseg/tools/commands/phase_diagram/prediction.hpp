#pragma once
// `syncseg phase-diagram`'s prediction side, pure of I/O (for phase_diagram.cpp and its
// tests): where each species stands against its PS window at each level, the paper's rule
// and the strict rule for the expected verdict, the distance to the nearest predicted
// boundary, the verdict over seeds with its confidence interval (undecided rather than
// forced), the early stop replayed on a run's verdict history, τ1 from the multipliers,
// and how well a threshold on τ1/τ2 separates the verdicts.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/window_map.hpp"

namespace syncseg::tools {

/// The prediction's levels: the stable interval, the unique period-1 intervals, the unique
/// attractor (ps::unique_attractor_window, inside the unique intervals) and the closed forms
/// (Γ_min fold to Γ_max pitchfork).
enum class PredictionLevel : std::uint8_t { Stable, UniquePeriod1, Attractor, ClosedForm };
inline constexpr PredictionLevel kPredictionLevels[] = {PredictionLevel::Stable, PredictionLevel::UniquePeriod1,
                                                        PredictionLevel::Attractor, PredictionLevel::ClosedForm};
/// "stable", "unique", "attractor", "closed" (CSV column suffixes)
const char* level_code(PredictionLevel level) noexcept;
const char* level_text(PredictionLevel level) noexcept;

/// Γ intervals (open), ordered by Γ.
using GammaIntervals = std::vector<std::pair<double, double>>;

/// One species' window(s) at one level, as Γ intervals (open), ordered by Γ. The window map
/// holds no attractor level: for PredictionLevel::Attractor use attractor_intervals.
GammaIntervals level_intervals(const ps::SpeciesWindow& window, PredictionLevel level);
/// The unique-attractor level's intervals, ordered by Γ.
GammaIntervals attractor_intervals(const ps::AttractorWindow& window);

/// Where Γ stands against one species' window(s): inside one; above the top of the last
/// (past Γ_max: bifurcated); or elsewhere (below the window, between two unique intervals,
/// or no window at all).
enum class Standing : std::uint8_t { InPS, Above, Outside };
Standing standing(const ps::SpeciesWindow& window, PredictionLevel level, double gamma);
/// Where Γ stands against one species' intervals.
Standing standing_in(const GammaIntervals& intervals, double gamma);
/// The region from each species' standing (the first species is the prediction's first).
ps::Region region_of(const std::vector<Standing>& species);
/// The distance in Γ to the nearest end of any species' intervals (+infinity without any).
double boundary_distance_of(const std::vector<GammaIntervals>& species, double gamma);

/// The region (which species are in PS) at one level: ps::classify generalised to the levels.
ps::Region region_at(const ps::WindowMapPoint& point, PredictionLevel level, double gamma);

enum class Expected : std::uint8_t { Segregated, Mixed, Open };
const char* expected_text(Expected e) noexcept;

/// The paper's rule: segregated where every species is in PS (the dark region) and where
/// some are in PS and every other is past its window's top (the gray band Γ_max(B) < Γ <
/// Γ_max(A): B bifurcates but collisions with A drive it to one attractor); mixed elsewhere.
Expected paper_rule(const std::vector<Standing>& species);
/// The strict rule: segregated where every species is in PS, mixed where none is, open
/// (no claim) where only some are.
Expected strict_rule(const std::vector<Standing>& species);

/// The distance in Γ from `gamma` to the nearest window end of any species at that level
/// (+infinity without any).
double boundary_distance(const ps::WindowMapPoint& point, PredictionLevel level, double gamma);

/// Mean of per-seed values and its two-sided 95% Student-t interval (half_width NaN for
/// fewer than two values).
struct SeedInterval {
  double mean = 0.0, half_width = 0.0;
  std::size_t count = 0;
  double low() const noexcept { return mean - half_width; }
  double high() const noexcept { return mean + half_width; }
};
SeedInterval seed_interval(const std::vector<double>& values);

/// A point's verdict over its seeds: undecided when the runs' verdicts disagree, or when
/// (two or more runs) the 95% interval of S/S_relabelled holds the verdict's threshold;
/// else every run's verdict.
enum class PointVerdict : std::uint8_t { Segregated, Mixed, Undecided };
const char* verdict_text(PointVerdict v) noexcept;
PointVerdict point_verdict(const std::vector<bool>& run_segregated, const SeedInterval& ratio, double threshold);

/// The agreement of an expectation with a verdict: "yes", "no", or "" where either is open
/// or undecided.
std::string agreement(Expected expected, PointVerdict verdict);

/// Of a verdict history (sample times, verdicts), the time of the earliest sample from which
/// the verdict has not changed (NaN for an empty history).
double history_held_since(const std::vector<double>& time, const std::vector<std::uint8_t>& segregated);

/// run.early_stop_hold replayed on a full run's history: the first sample before `t_end`
/// at which the verdict has held `hold` (the sample run_task would stop at), if any.
std::optional<std::size_t> early_stop_sample(const std::vector<double>& time, const std::vector<std::uint8_t>& segregated,
                                             double hold, double t_end);

/// τ1 = T / ln(1/max|λ|) of the stable admissible period-1 orbits at one (f, Γ): the
/// slowest's if several, +infinity where there is none.
double multiplier_tau1(const ps::OrbitSet& orbits);

/// The threshold on x that best separates two classes, predicting `below` for x < threshold:
/// its accuracy over the finite values (NaN threshold and accuracy without any).
struct Separation {
  double threshold = 0.0, accuracy = 0.0;
  std::size_t count = 0;
};
Separation best_threshold(const std::vector<double>& x, const std::vector<bool>& below);

}  // namespace syncseg::tools
