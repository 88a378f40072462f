// The dilute-limit ensemble (K independent one-bead runs), its observers and circular
// statistics.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "syncseg/core/circular.hpp"
#include "syncseg/core/contact.hpp"
#include "syncseg/core/ensemble.hpp"

using namespace syncseg::core;
namespace core = syncseg::core;

namespace {

EnsembleSpec paper_spec(std::int64_t beads, std::int64_t transient, std::int64_t periods) {
  EnsembleSpec spec;  // core's defaults: Γ = 0.1, f = 50, H = 0.5, g = 980
  spec.species = {{"A", 0.5, beads}};
  spec.transient_periods = transient;
  spec.recorded_periods = periods;
  return spec;
}

struct CountSamples : EnsembleObserver {
  std::int64_t per_period;
  std::int64_t count = 0;
  double first_t = -1, last_t = -1;
  bool on_grid = true;
  explicit CountSamples(std::int64_t n) : per_period(n) {}
  std::int64_t samples_per_period() const override { return per_period; }
  void on_sample(const BeadTag& bead, const core::Instant& t, double) override {
    if (bead.index == 0) {
      if (first_t < 0) first_t = t.periods();
      last_t = t.periods();
    }
    const double k = t.periods() * double(per_period);
    on_grid = on_grid && std::abs(k - std::round(k)) < 1e-9;
    ++count;
  }
};

}  // namespace

TEST_CASE("initial conditions are seeded, reproducible and strictly inside the gap") {
  const auto a = initial_conditions(7, 100, 0.5, 30.0);
  const auto b = initial_conditions(7, 100, 0.5, 30.0);
  const auto c = initial_conditions(8, 100, 0.5, 30.0);
  REQUIRE(a.size() == 100);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].z == b[i].z);
    CHECK(a[i].v == b[i].v);
    CHECK(a[i].z > 0.0);
    CHECK(a[i].z < 0.5);
    CHECK(std::abs(a[i].v) <= 30.0);
  }
  CHECK(a[0].z != c[0].z);
}

TEST_CASE("paper parameters: beads A from spread-out starts synchronize (Fig. 1)") {
  const EnsembleSpec spec = paper_spec(6, 0, 40);
  SpeciesTally tally(spec);
  PhaseSpreadByPeriod spread(spec);
  const EnsembleResult result = run_ensemble(spec, {&tally, &spread});
  REQUIRE(result.first_failure() == nullptr);
  REQUIRE(result.beads.size() == 6);
  const auto& first = spread.sums().front();
  const auto& last = spread.sums().back();
  CHECK(first.spread() > 0.1);             // spread out at the start ...
  CHECK(last.count() == 6);                // ... one bottom impact per bead per period at the end (n = 1)
  CHECK(last.spread() < 1e-6);             // ... and all at one phase
  CHECK(tally.species()[0].last_period_bottom.spread() < 1e-6);
}

TEST_CASE("altitude samples cover the recorded window on the k T / n grid, both ends included") {
  const EnsembleSpec spec = paper_spec(2, 3, 4);
  CountSamples samples(10);
  const EnsembleResult result = run_ensemble(spec, {&samples});
  REQUIRE(result.first_failure() == nullptr);
  CHECK(samples.count == 2 * (10 * 4 + 1));
  CHECK(samples.first_t == Approx(3.0));
  CHECK(samples.last_t == Approx(7.0));
  CHECK(samples.on_grid);
}

TEST_CASE("progress is reported up to every bead-period") {
  const EnsembleSpec spec = paper_spec(3, 0, 5);
  double last = 0;
  run_ensemble(spec, {}, [&](double done) { last = done; });
  CHECK(last == 15.0);
}

TEST_CASE("circular spread: zero for equal phases, the standard deviation for narrow ones, wrap-safe") {
  CircularSum same;
  for (int i = 0; i < 5; ++i) same.add(1.0);
  CHECK(same.spread() == 0.0);
  CHECK(same.resultant() == Approx(1.0));

  // Phases ±d around 2π - d/2: straddling the 0/2π seam.
  const double d = 1e-9;
  CircularSum narrow;
  narrow.add(2.0 * std::numbers::pi - d);
  narrow.add(d);
  CHECK(narrow.spread() == Approx(d).epsilon(1e-6));  // population std of {-d, +d}
  CHECK(std::abs(std::remainder(narrow.mean_phase(), 2.0 * std::numbers::pi)) < 1e-12);

  CircularSum opposite;
  opposite.add(0.0);
  opposite.add(std::numbers::pi);
  CHECK(std::isinf(opposite.spread()));

  CHECK(std::isnan(CircularSum{}.spread()));
}
