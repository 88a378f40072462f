// phase-diagram's expected run cost (cost_model.hpp) against the events of the 240 committed
// paper-size runs (data/reference/fig7_paper/phase_diagram_runs.csv), and the order it gives.
// The model sets only the order; these tests hold it to the data it was fitted on, so that a
// refit (or a simulator whose costs move) that no longer ranks the runs fails here.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <string>
#include <vector>

#include "csv_table.hpp"
#include "syncseg/tools/commands/phase_diagram/cost_model.hpp"
#include "syncseg/tools/jobs/distributed.hpp"

using namespace syncseg::tools;

namespace {

constexpr double kPaperGravity = 980.0;  // data/scenes/fig7_paper.toml's g

struct MeasuredRun {
  double frequency, amplitude, events;
};

std::vector<MeasuredRun> committed_runs() {
  std::vector<MeasuredRun> runs;
  for (const auto& row : syncseg_test::csv_table(std::string(SYNCSEG_SOURCE_DIR) +
                                                 "/data/reference/fig7_paper/phase_diagram_runs.csv"))
    runs.push_back({std::stod(row.at("f")), std::stod(row.at("gamma")), std::stod(row.at("events"))});
  return runs;
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = double(k);
  return r;
}

double rank_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const auto rx = ranks(x), ry = ranks(y);
  const double n = double(x.size()), mean = (n - 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (rx[k] - mean) * (ry[k] - mean);
    sxx += (rx[k] - mean) * (rx[k] - mean);
    syy += (ry[k] - mean) * (ry[k] - mean);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Greedy list scheduling in the given order onto `workers`: the time the last one finishes.
double makespan(const std::vector<std::size_t>& order, const std::vector<double>& cost, int workers) {
  std::priority_queue<double, std::vector<double>, std::greater<>> free_at;
  for (int w = 0; w < workers; ++w) free_at.push(0.0);
  double last = 0.0;
  for (const std::size_t i : order) {
    const double end = free_at.top() + cost[i];
    free_at.pop();
    free_at.push(end);
    last = std::max(last, end);
  }
  return last;
}

}  // namespace

TEST_CASE("the expected cost ranks the paper-size runs by their events", "[tools][cost]") {
  const auto runs = committed_runs();
  REQUIRE(runs.size() == 240);
  std::vector<double> expected, events, log_ratio;
  for (const auto& r : runs) {
    expected.push_back(expected_run_cost(r.frequency, r.amplitude, kPaperGravity));
    events.push_back(r.events);
    log_ratio.push_back(std::log(r.events / expected.back()));
  }
  // Measured at the fit: rank correlation 0.960 (the former model f^0.22 (1+Γω²/g)^0.32:
  // 0.873); 90 % of the runs within 1.5x of the model's scale, 96 % within 2x (63 %, 81 %).
  constexpr double kMinRankCorrelation = 0.93;
  constexpr double kMinShareWithin1_5 = 0.85, kMinShareWithin2 = 0.93;
  CHECK(rank_correlation(expected, events) >= kMinRankCorrelation);
  auto sorted = log_ratio;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double scale = sorted[sorted.size() / 2];  // the model is a cost up to a factor
  const auto share_within = [&](double factor) {
    return double(std::count_if(log_ratio.begin(), log_ratio.end(),
                                [&](double x) { return std::abs(x - scale) < std::log(factor); })) /
           double(log_ratio.size());
  };
  CHECK(share_within(1.5) >= kMinShareWithin1_5);
  CHECK(share_within(2.0) >= kMinShareWithin2);
}

TEST_CASE("longest expected first finishes the paper-size sweep near the lower bound", "[tools][cost]") {
  const auto runs = committed_runs();
  std::vector<double> expected, events;
  for (const auto& r : runs) {
    expected.push_back(expected_run_cost(r.frequency, r.amplitude, kPaperGravity));
    events.push_back(r.events);
  }
  // Events as the runs' true cost: no order finishes before max(total / workers, longest).
  // Measured: 1.005x the bound at 16 workers by the model's order; a random order 1.21x.
  constexpr double kMaxOverBound = 1.03;
  const double total = std::accumulate(events.begin(), events.end(), 0.0);
  const double longest = *std::max_element(events.begin(), events.end());
  for (const int workers : {2, 16, 64}) {
    INFO("workers " << workers);
    const double bound = std::max(total / workers, longest);
    CHECK(makespan(longest_first(expected), events, workers) <= kMaxOverBound * bound);
  }
}

TEST_CASE("the expected cost is positive and finite, and follows the layer's regimes", "[tools][cost]") {
  // f = 50: Γω²/g = 1.11 at Γ = 0.011 (the chattering peak), 0.5 at Γ = 0.005, 10 at Γ = 0.1.
  const double chattering = expected_run_cost(50, 0.011, kPaperGravity);
  const double resting = expected_run_cost(50, 0.005, kPaperGravity);
  const double flying = expected_run_cost(50, 0.1, kPaperGravity);
  CHECK(chattering > flying);
  CHECK(resting < chattering);
  CHECK(expected_run_cost(200, 0.35, kPaperGravity) > flying);  // grows with Γω² in flight
  for (const double g : {0.0, 1e-12, 980.0, 1e6})
    for (const double f : {1e-3, 50.0, 1e5})
      for (const double a : {1e-6, 0.1, 10.0}) {
        const double c = expected_run_cost(f, a, g);
        INFO("g " << g << " f " << f << " Γ " << a);
        CHECK((std::isfinite(c) && c > 0.0));
      }
  // g = 0: no resting or chattering, still growing with Γω².
  CHECK(expected_run_cost(50, 0.2, 0.0) > expected_run_cost(50, 0.1, 0.0));
}
