// phase-diagram's prediction side (tools/commands/phase_diagram/prediction.hpp) on chosen
// windows, ratios and histories: the standing of Γ against a window at each level, the
// paper's rule and the strict rule, the boundary distance, the seeds' interval (against the
// Student t closed forms for one and two degrees of freedom) and the undecided rule, the
// early stop replayed on a history, τ1 from multipliers, and the best τ1/τ2 threshold.

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "syncseg/tools/commands/phase_diagram/prediction.hpp"

using namespace syncseg;
using namespace syncseg::tools;

namespace {

ps::WindowEnd end_at(double gamma) {
  ps::WindowEnd e;
  e.gamma = gamma;
  return e;
}

// A species with a stable interval, unique intervals and closed forms, all chosen.
ps::SpeciesWindow window(std::pair<double, double> stable, std::vector<std::pair<double, double>> unique,
                         std::pair<double, double> closed) {
  ps::SpeciesWindow w;
  w.stable = ps::GammaInterval{end_at(stable.first), end_at(stable.second)};
  for (const auto& [low, high] : unique) w.unique.push_back({end_at(low), end_at(high)});
  w.closed.gamma_min = closed.first;
  w.closed.gamma_max = closed.second;
  return w;
}

// Two species as in the paper's Fig. 7: A's window reaches higher than B's.
ps::WindowMapPoint two_species() {
  ps::WindowMapPoint p;
  p.species.push_back(window({0.05, 0.30}, {{0.05, 0.20}, {0.22, 0.30}}, {0.04, 0.28}));
  p.species.push_back(window({0.02, 0.19}, {{0.02, 0.19}}, {0.02, 0.18}));
  return p;
}

std::vector<Standing> standings(const ps::WindowMapPoint& p, PredictionLevel level, double gamma) {
  std::vector<Standing> out;
  for (const auto& w : p.species) out.push_back(standing(w, level, gamma));
  return out;
}

}  // namespace

TEST_CASE("prediction: where Gamma stands against a window at each level", "[tools][prediction]") {
  const ps::SpeciesWindow a = two_species().species[0];
  CHECK(standing(a, PredictionLevel::Stable, 0.1) == Standing::InPS);
  CHECK(standing(a, PredictionLevel::UniquePeriod1, 0.1) == Standing::InPS);
  CHECK(standing(a, PredictionLevel::ClosedForm, 0.1) == Standing::InPS);
  // In the gap between the unique intervals: neither in PS nor past the window.
  CHECK(standing(a, PredictionLevel::UniquePeriod1, 0.21) == Standing::Outside);
  CHECK(standing(a, PredictionLevel::Stable, 0.21) == Standing::InPS);
  // Past the top (the end itself is not inside: the intervals are open).
  CHECK(standing(a, PredictionLevel::UniquePeriod1, 0.30) == Standing::Above);
  CHECK(standing(a, PredictionLevel::ClosedForm, 0.29) == Standing::Above);
  CHECK(standing(a, PredictionLevel::Stable, 0.29) == Standing::InPS);
  CHECK(standing(a, PredictionLevel::Stable, 0.01) == Standing::Outside);
  ps::SpeciesWindow none;
  CHECK(standing(none, PredictionLevel::Stable, 0.1) == Standing::Outside);
  CHECK(standing(none, PredictionLevel::ClosedForm, 0.1) == Standing::Outside);
}

TEST_CASE("prediction: the paper's rule counts the gray band segregated, the strict rule leaves it open",
          "[tools][prediction]") {
  using S = Standing;
  CHECK(paper_rule({S::InPS, S::InPS}) == Expected::Segregated);
  CHECK(strict_rule({S::InPS, S::InPS}) == Expected::Segregated);
  CHECK(paper_rule({S::InPS, S::Above}) == Expected::Segregated);  // the gray band
  CHECK(paper_rule({S::Above, S::InPS}) == Expected::Segregated);
  CHECK(strict_rule({S::InPS, S::Above}) == Expected::Open);
  CHECK(paper_rule({S::InPS, S::Outside}) == Expected::Mixed);  // B below its window: no claim of PS for it
  CHECK(strict_rule({S::InPS, S::Outside}) == Expected::Open);
  CHECK(paper_rule({S::Above, S::Above}) == Expected::Mixed);
  CHECK(strict_rule({S::Above, S::Above}) == Expected::Mixed);
  CHECK(paper_rule({S::Outside, S::Outside}) == Expected::Mixed);

  // Through a map point: Γ = 0.25 has A in PS, B past its window (0.19) at the unique level.
  const ps::WindowMapPoint p = two_species();
  CHECK(region_at(p, PredictionLevel::UniquePeriod1, 0.25) == ps::Region::FirstOnly);
  CHECK(paper_rule(standings(p, PredictionLevel::UniquePeriod1, 0.25)) == Expected::Segregated);
  CHECK(strict_rule(standings(p, PredictionLevel::UniquePeriod1, 0.25)) == Expected::Open);
  // Γ = 0.21: B past its window but A in the unique gap: mixed by the paper's rule there,
  // segregated at the stable level (A stable up to 0.3).
  CHECK(paper_rule(standings(p, PredictionLevel::UniquePeriod1, 0.21)) == Expected::Mixed);
  CHECK(paper_rule(standings(p, PredictionLevel::Stable, 0.21)) == Expected::Segregated);
  CHECK(region_at(p, PredictionLevel::Stable, 0.1) == ps::Region::AllPS);
  CHECK(region_at(p, PredictionLevel::ClosedForm, 0.35) == ps::Region::None);
  CHECK(region_at(p, PredictionLevel::ClosedForm, 0.03) == ps::Region::OtherOnly);
}

TEST_CASE("prediction: the distance to the nearest window end of any species", "[tools][prediction]") {
  const ps::WindowMapPoint p = two_species();
  constexpr double kRounding = 1e-15;  // differences of decimal window ends
  CHECK(boundary_distance(p, PredictionLevel::UniquePeriod1, 0.195) == Approx(0.005).margin(kRounding));  // B's 0.19
  CHECK(boundary_distance(p, PredictionLevel::UniquePeriod1, 0.21) == Approx(0.01).margin(kRounding));    // A's gap
  CHECK(boundary_distance(p, PredictionLevel::Stable, 0.21) == Approx(0.02).margin(kRounding));           // B's 0.19
  CHECK(boundary_distance(p, PredictionLevel::ClosedForm, 0.5) == Approx(0.22).margin(kRounding));        // A's 0.28
  ps::WindowMapPoint empty;
  empty.species.resize(2);
  CHECK(std::isinf(boundary_distance(empty, PredictionLevel::Stable, 0.1)));
}

TEST_CASE("prediction: the seeds' 95 percent interval is Student's, by its closed forms at 1 and 2 degrees of freedom",
          "[tools][prediction]") {
  constexpr double kQuantile = 1e-12;  // boost's quantile against the closed forms
  // One degree of freedom (Cauchy): t = tan(pi (p - 1/2)); two: t = (2p - 1) / sqrt(2 p (1 - p)).
  constexpr double p = 0.975;
  const double t1 = std::tan(std::numbers::pi * (p - 0.5)), t2 = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
  const SeedInterval two = seed_interval({1.0, 3.0});  // mean 2, sample sd sqrt(2), se 1
  CHECK(two.mean == Approx(2.0));
  CHECK(two.half_width == Approx(t1 * 1.0).epsilon(kQuantile));
  const SeedInterval three = seed_interval({1.8, 2.0, 2.2});  // sd 0.2, se 0.2 / sqrt(3)
  CHECK(three.mean == Approx(2.0));
  CHECK(three.half_width == Approx(t2 * 0.2 / std::sqrt(3.0)).epsilon(kQuantile));
  CHECK(std::isnan(seed_interval({2.5}).half_width));
  CHECK(seed_interval({2.5}).mean == 2.5);
}

TEST_CASE("prediction: a point is undecided where its seeds disagree or the interval holds the threshold",
          "[tools][prediction]") {
  constexpr double kThreshold = 2.0;
  const SeedInterval clear_above = seed_interval({2.9, 3.0, 3.1}), clear_below = seed_interval({1.1, 1.2, 1.3});
  const SeedInterval straddling = seed_interval({1.9, 2.3, 2.7});  // interval about 2.3 +- 1
  REQUIRE(straddling.low() < kThreshold);
  CHECK(point_verdict({true, true, true}, clear_above, kThreshold) == PointVerdict::Segregated);
  CHECK(point_verdict({false, false, false}, clear_below, kThreshold) == PointVerdict::Mixed);
  CHECK(point_verdict({true, true, true}, straddling, kThreshold) == PointVerdict::Undecided);
  CHECK(point_verdict({true, false, true}, clear_above, kThreshold) == PointVerdict::Undecided);
  // One run: no interval, its verdict stands.
  CHECK(point_verdict({true}, seed_interval({2.1}), kThreshold) == PointVerdict::Segregated);
  CHECK(agreement(Expected::Segregated, PointVerdict::Segregated) == "yes");
  CHECK(agreement(Expected::Mixed, PointVerdict::Segregated) == "no");
  CHECK(agreement(Expected::Mixed, PointVerdict::Undecided).empty());
  CHECK(agreement(Expected::Open, PointVerdict::Mixed).empty());
}

TEST_CASE("prediction: the time a verdict has held, and the early stop replayed on a history", "[tools][prediction]") {
  const std::vector<double> time = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<std::uint8_t> segregated = {0, 1, 1, 0, 0, 0, 0};
  constexpr double kEnd = 6.0;
  CHECK(history_held_since(time, segregated) == 3.0);
  CHECK(std::isnan(history_held_since({}, {})));
  CHECK(early_stop_sample(time, segregated, 0.0, kEnd) == std::optional<std::size_t>(0));
  CHECK(early_stop_sample(time, segregated, 1.0, kEnd) == std::optional<std::size_t>(2));  // 1 held from 1 to 2
  CHECK(early_stop_sample(time, segregated, 1.5, kEnd) == std::optional<std::size_t>(5));  // 0 held from 3 to 5
  // The last sample is t_end itself: a run that got there is not stopped early.
  CHECK_FALSE(early_stop_sample(time, segregated, 3.0, kEnd).has_value());
}

TEST_CASE("prediction: tau1 from the multipliers of the stable admissible orbits", "[tools][prediction]") {
  constexpr double kPeriod = 0.02;
  auto orbit = [&](double modulus, bool admissible) {
    ps::OrbitInfo o;
    o.multipliers.lambda[0] = std::polar(modulus, 0.3);
    o.multipliers.lambda[1] = std::polar(modulus, -0.3);
    o.multipliers.max_modulus = modulus;
    o.recovery_time = ps::recovery_time(o.multipliers, kPeriod);
    o.admissibility.approach_bottom = o.admissibility.approach_top = o.admissibility.clearance = admissible ? 1.0 : -1.0;
    o.admissibility.solver_agrees = true;
    return o;
  };
  ps::OrbitSet set;
  CHECK(std::isinf(multiplier_tau1(set)));
  set.orbits = {orbit(std::exp(-2.0), true), orbit(1.5, true), orbit(std::exp(-0.1), false)};
  // Only the first counts: T / ln(1 / e^-2) = T / 2.
  CHECK(multiplier_tau1(set) == Approx(kPeriod / 2.0));
  set.orbits.push_back(orbit(std::exp(-0.5), true));  // the slower of two stable orbits
  CHECK(multiplier_tau1(set) == Approx(kPeriod / 0.5));
}

TEST_CASE("prediction: the best tau1/tau2 threshold and its accuracy", "[tools][prediction]") {
  const Separation clean = best_threshold({1, 2, 3, 4}, {true, true, false, false});
  CHECK(clean.accuracy == 1.0);
  CHECK(clean.threshold == 2.5);
  CHECK(clean.count == 4);
  const Separation noisy = best_threshold({1, 2, 3, 4, INFINITY}, {true, false, true, false, true});
  CHECK(noisy.count == 4);  // the infinite ratio left out
  CHECK(noisy.accuracy == 0.75);
  // Every point on the "not below" side is best: the threshold at the least value.
  const Separation none_below = best_threshold({1, 2}, {false, false});
  CHECK(none_below.accuracy == 1.0);
  CHECK(none_below.threshold == 1.0);
  CHECK(std::isnan(best_threshold({}, {}).accuracy));
}

TEST_CASE("prediction: the unique-attractor level, from chosen attractor intervals", "[tools][prediction]") {
  // A: two attractor intervals with a hole (given out of order); B: none.
  ps::AttractorWindow a, b;
  a.intervals.push_back({0.15, 0.25, 5e-4, "", ""});
  a.intervals.push_back({0.06, 0.10, 5e-4, "", ""});
  const GammaIntervals ia = attractor_intervals(a), ib = attractor_intervals(b);
  REQUIRE(ia.size() == 2);
  CHECK(ia.front().first == 0.06);  // ordered by Γ
  CHECK(ib.empty());
  CHECK(standing_in(ia, 0.08) == Standing::InPS);
  CHECK(standing_in(ia, 0.12) == Standing::Outside);  // the hole is not the gray band
  CHECK(standing_in(ia, 0.30) == Standing::Above);
  CHECK(standing_in(ib, 0.08) == Standing::Outside);
  CHECK(region_of({standing_in(ia, 0.08), standing_in(ib, 0.08)}) == ps::Region::FirstOnly);
  CHECK(region_of({standing_in(ib, 0.08), standing_in(ia, 0.08)}) == ps::Region::OtherOnly);
  CHECK(region_of({standing_in(ia, 0.08), standing_in(ia, 0.2)}) == ps::Region::AllPS);
  CHECK(region_of({standing_in(ia, 0.12), standing_in(ib, 0.12)}) == ps::Region::None);
  constexpr double kRounding = 1e-15;  // one subtraction of values ~0.1
  CHECK(boundary_distance_of({ia, ib}, 0.12) == Approx(0.02).margin(kRounding));  // to A's 0.10
  CHECK(boundary_distance_of({ib}, 0.12) == std::numeric_limits<double>::infinity());
  // The map's levels are the same functions of their intervals.
  const ps::WindowMapPoint p = two_species();
  for (const double gamma : {0.03, 0.1, 0.21, 0.25, 0.35})
    for (const PredictionLevel level : {PredictionLevel::Stable, PredictionLevel::UniquePeriod1,
                                        PredictionLevel::ClosedForm}) {
      std::vector<GammaIntervals> intervals;
      std::vector<Standing> s;
      for (const auto& w : p.species) {
        intervals.push_back(level_intervals(w, level));
        s.push_back(standing_in(intervals.back(), gamma));
      }
      CHECK(region_of(s) == region_at(p, level, gamma));
      CHECK(boundary_distance_of(intervals, gamma) == boundary_distance(p, level, gamma));
    }
}
