#include "syncseg/tools/commands/phase_diagram/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <boost/math/distributions/students_t.hpp>

#include "syncseg/core/constants.hpp"

namespace syncseg::tools {

const char* level_code(PredictionLevel level) noexcept {
  switch (level) {
    case PredictionLevel::Stable: return "stable";
    case PredictionLevel::UniquePeriod1: return "unique";
    case PredictionLevel::Attractor: return "attractor";
    case PredictionLevel::ClosedForm: return "closed";
  }
  return "?";
}

const char* level_text(PredictionLevel level) noexcept {
  switch (level) {
    case PredictionLevel::Stable: return "stable";
    case PredictionLevel::UniquePeriod1: return "unique period-1";
    case PredictionLevel::Attractor: return "unique attractor";
    case PredictionLevel::ClosedForm: return "closed forms";
  }
  return "?";
}

GammaIntervals level_intervals(const ps::SpeciesWindow& window, PredictionLevel level) {
  GammaIntervals out;
  switch (level) {
    case PredictionLevel::Stable:
      if (window.stable) out.emplace_back(window.stable->low.gamma, window.stable->high.gamma);
      break;
    case PredictionLevel::UniquePeriod1:
      for (const auto& u : window.unique) out.emplace_back(u.low.gamma, u.high.gamma);
      break;
    case PredictionLevel::ClosedForm:
      if (window.closed.gamma_max > window.closed.gamma_min)
        out.emplace_back(window.closed.gamma_min, window.closed.gamma_max);
      break;
    case PredictionLevel::Attractor: break;  // not in the map: attractor_intervals
  }
  std::sort(out.begin(), out.end());
  return out;
}

GammaIntervals attractor_intervals(const ps::AttractorWindow& window) {
  GammaIntervals out;
  for (const auto& iv : window.intervals) out.emplace_back(iv.low, iv.high);
  std::sort(out.begin(), out.end());
  return out;
}

Standing standing(const ps::SpeciesWindow& window, PredictionLevel level, double gamma) {
  return standing_in(level_intervals(window, level), gamma);
}

Standing standing_in(const GammaIntervals& intervals, double gamma) {
  for (const auto& [low, high] : intervals)
    if (gamma > low && gamma < high) return Standing::InPS;
  if (!intervals.empty() && gamma >= intervals.back().second) return Standing::Above;
  return Standing::Outside;
}

ps::Region region_at(const ps::WindowMapPoint& point, PredictionLevel level, double gamma) {
  std::vector<Standing> species;
  for (const auto& w : point.species) species.push_back(standing(w, level, gamma));
  return region_of(species);
}

ps::Region region_of(const std::vector<Standing>& species) {
  if (species.empty()) return ps::Region::None;
  const bool first = species.front() == Standing::InPS;
  bool all = first, any_other = false;
  for (std::size_t i = 1; i < species.size(); ++i) {
    const bool in = species[i] == Standing::InPS;
    all = all && in;
    any_other = any_other || in;
  }
  if (all) return ps::Region::AllPS;
  if (first) return ps::Region::FirstOnly;
  return any_other ? ps::Region::OtherOnly : ps::Region::None;
}

const char* expected_text(Expected e) noexcept {
  switch (e) {
    case Expected::Segregated: return "segregated";
    case Expected::Mixed: return "mixed";
    case Expected::Open: return "open";
  }
  return "?";
}

Expected paper_rule(const std::vector<Standing>& species) {
  const bool some_in = std::any_of(species.begin(), species.end(), [](Standing s) { return s == Standing::InPS; });
  const bool rest_above = std::all_of(species.begin(), species.end(), [](Standing s) { return s != Standing::Outside; });
  return some_in && rest_above ? Expected::Segregated : Expected::Mixed;
}

Expected strict_rule(const std::vector<Standing>& species) {
  const auto in = std::count(species.begin(), species.end(), Standing::InPS);
  if (!species.empty() && in == std::ptrdiff_t(species.size())) return Expected::Segregated;
  return in == 0 ? Expected::Mixed : Expected::Open;
}

double boundary_distance(const ps::WindowMapPoint& point, PredictionLevel level, double gamma) {
  std::vector<GammaIntervals> species;
  for (const auto& w : point.species) species.push_back(level_intervals(w, level));
  return boundary_distance_of(species, gamma);
}

double boundary_distance_of(const std::vector<GammaIntervals>& species, double gamma) {
  double best = core::kInf;
  for (const auto& intervals : species)
    for (const auto& [low, high] : intervals)
      best = std::min({best, std::abs(gamma - low), std::abs(gamma - high)});
  return best;
}

SeedInterval seed_interval(const std::vector<double>& values) {
  SeedInterval out;
  out.count = values.size();
  if (values.empty()) {
    out.mean = out.half_width = core::kNaN;
    return out;
  }
  const double n = double(values.size());
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) {
    out.half_width = core::kNaN;
    return out;
  }
  double squares = 0.0;
  for (const double v : values) squares += (v - out.mean) * (v - out.mean);
  const double standard_error = std::sqrt(squares / (n - 1.0) / n);
  const boost::math::students_t t(n - 1.0);
  out.half_width = boost::math::quantile(boost::math::complement(t, 0.025)) * standard_error;
  return out;
}

const char* verdict_text(PointVerdict v) noexcept {
  switch (v) {
    case PointVerdict::Segregated: return "segregated";
    case PointVerdict::Mixed: return "mixed";
    case PointVerdict::Undecided: return "undecided";
  }
  return "?";
}

PointVerdict point_verdict(const std::vector<bool>& run_segregated, const SeedInterval& ratio, double threshold) {
  if (run_segregated.empty()) return PointVerdict::Undecided;
  const auto segregated = std::count(run_segregated.begin(), run_segregated.end(), true);
  if (segregated != 0 && segregated != std::ptrdiff_t(run_segregated.size())) return PointVerdict::Undecided;
  if (std::isfinite(ratio.half_width) && ratio.low() <= threshold && threshold <= ratio.high())
    return PointVerdict::Undecided;
  return segregated != 0 ? PointVerdict::Segregated : PointVerdict::Mixed;
}

std::string agreement(Expected expected, PointVerdict verdict) {
  if (expected == Expected::Open || verdict == PointVerdict::Undecided) return "";
  return (expected == Expected::Segregated) == (verdict == PointVerdict::Segregated) ? "yes" : "no";
}

namespace {
// The index of the earliest sample of the last stretch of equal verdicts up to `end` (inclusive).
std::size_t stretch_start(const std::vector<std::uint8_t>& segregated, std::size_t end) {
  std::size_t since = end;
  while (since > 0 && segregated[since - 1] == segregated[end]) --since;
  return since;
}
}  // namespace

double history_held_since(const std::vector<double>& time, const std::vector<std::uint8_t>& segregated) {
  if (time.empty() || segregated.size() != time.size()) return core::kNaN;
  return time[stretch_start(segregated, time.size() - 1)];
}

std::optional<std::size_t> early_stop_sample(const std::vector<double>& time, const std::vector<std::uint8_t>& segregated,
                                             double hold, double t_end) {
  if (segregated.size() != time.size()) return std::nullopt;
  std::size_t since = 0;
  for (std::size_t k = 0; k < time.size() && time[k] < t_end; ++k) {
    if (k > 0 && segregated[k] != segregated[k - 1]) since = k;
    if (time[k] - time[since] >= hold) return k;
  }
  return std::nullopt;
}

double multiplier_tau1(const ps::OrbitSet& orbits) {
  double slowest = -1.0;
  for (const auto& o : orbits.orbits)
    if (o.admissible() && o.stable()) slowest = std::max(slowest, o.recovery_time);
  return slowest < 0.0 ? core::kInf : slowest;
}

Separation best_threshold(const std::vector<double>& x, const std::vector<bool>& below) {
  std::vector<std::pair<double, bool>> v;
  for (std::size_t i = 0; i < x.size() && i < below.size(); ++i)
    if (std::isfinite(x[i])) v.emplace_back(x[i], below[i]);
  Separation out;
  out.count = v.size();
  if (v.empty()) {
    out.threshold = out.accuracy = core::kNaN;
    return out;
  }
  std::sort(v.begin(), v.end());
  // From a threshold at the least value (every point predicted "not below"), each step past
  // a value moves that point to "below".
  std::ptrdiff_t correct = std::count_if(v.begin(), v.end(), [](const auto& p) { return !p.second; });
  std::ptrdiff_t best = correct;
  out.threshold = v.front().first;  // x < threshold for none
  for (std::size_t i = 0; i < v.size(); ++i) {
    correct += v[i].second ? 1 : -1;
    // Only between distinct values (equal values fall on the same side).
    if (i + 1 < v.size() && v[i + 1].first == v[i].first) continue;
    if (correct > best) {
      best = correct;
      out.threshold = i + 1 < v.size() ? 0.5 * (v[i].first + v[i + 1].first) : std::nextafter(v[i].first, core::kInf);
    }
  }
  out.accuracy = double(best) / double(v.size());
  return out;
}

}  // namespace syncseg::tools
