// The Fig. 3 histogram from core's engine: one phase per plate inside the window, a spread
// outside it, counts that add up to the impacts the physics predicts, validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/phase_histogram.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// Inside the window every bead is on the primary orbit after 200 periods (|λ| <= 0.6
// there: 0.6^200 ~ 1e-44), so the bottom phases agree to round-off.
constexpr double kOnePhase = 1e-6;

std::int64_t sum(const std::vector<std::int64_t>& v) { return std::accumulate(v.begin(), v.end(), std::int64_t(0)); }
int nonzero_bins(const std::vector<std::int64_t>& v) {
  int n = 0;
  for (const auto c : v) n += c > 0 ? 1 : 0;
  return n;
}
int bin_of(double phase, int bins) {
  const double reduced = phase - test::kTwoPi * std::floor(phase / test::kTwoPi);
  return int(reduced / test::kTwoPi * bins);
}

}  // namespace

TEST_CASE("phase histogram: one phase inside the window, a spread outside, counts add up", "[phase_histogram]") {
  const OrbitParams p;  // species A, f = 50
  PhaseHistogramOptions o;
  o.gamma_low = 0.1;
  o.gamma_high = 0.3;
  o.gamma_steps = 3;  // Γ = 0.1, 0.2 (inside the unique window 0.0525..0.2329), 0.3 (outside)
  o.beads = 10;
  o.transient_periods = 200;
  o.record_periods = 50;
  o.phase_bins = 90;
  std::vector<double> progress;
  const PhaseHistogram h = phase_histogram(p, o, [&](double x) { progress.push_back(x); });
  REQUIRE(h.gammas.size() == 3);
  CHECK(h.gammas[0] == 0.1);
  CHECK(h.gammas[1] == Approx(0.2).epsilon(1e-15));
  CHECK(h.gammas[2] == 0.3);
  REQUIRE(h.bottom.size() == 3);
  REQUIRE(h.top.size() == 3);
  REQUIRE(h.bottom_spread.size() == 3);
  REQUIRE(h.riding_forever.size() == 3);
  REQUIRE(progress.size() == 3);
  CHECK(progress.back() == 1.0);

  for (int k = 0; k < 2; ++k) {
    const double gamma = h.gammas[k];
    INFO("Gamma " << gamma << ": bottom spread " << h.bottom_spread[k]);
    CHECK(h.bottom_spread[k] < kOnePhase);
    CHECK(h.riding_forever[k] == 0);
    // One bottom and one top impact per period and bead: R ± 1 each (the record window
    // need not start at an impact).
    const std::int64_t R = o.record_periods, beads = o.beads;
    CHECK(sum(h.bottom[k]) >= beads * (R - 1));
    CHECK(sum(h.bottom[k]) <= beads * (R + 1));
    CHECK(sum(h.top[k]) >= beads * (R - 1));
    CHECK(sum(h.top[k]) <= beads * (R + 1));
    // All in the bins of the primary orbit's two phases (from the orbit solver).
    const OrbitSet set = all_orbits(p, gamma);
    REQUIRE(set.stable_count() == 1);
    const OrbitInfo* primary = nullptr;
    for (const auto& x : set.orbits)
      if (x.admissible() && x.stable()) primary = &x;
    REQUIRE(primary);
    CHECK(nonzero_bins(h.bottom[k]) == 1);
    CHECK(nonzero_bins(h.top[k]) == 1);
    CHECK(h.bottom[k][std::size_t(bin_of(primary->orbit.phi1, o.phase_bins))] == sum(h.bottom[k]));
    CHECK(h.top[k][std::size_t(bin_of(primary->orbit.phi2, o.phase_bins))] == sum(h.top[k]));
  }
  // Γ = 0.3, past the period doubling: the bottom phases spread over a wide arc.
  INFO("Gamma 0.3: bottom spread " << h.bottom_spread[2]);
  CHECK(h.bottom_spread[2] > 0.1);
  CHECK(nonzero_bins(h.bottom[2]) > 1);
  CHECK(sum(h.bottom[2]) > 0);
}

TEST_CASE("phase histogram: plates at rest, every bead rides for ever and records nothing", "[phase_histogram]") {
  PhaseHistogramOptions o;
  o.gamma_low = 0.0;
  o.gamma_high = 0.01;  // (only Γ = 0 is checked)
  o.gamma_steps = 2;
  o.beads = 4;
  o.transient_periods = 100;
  o.record_periods = 10;
  const PhaseHistogram h = phase_histogram(OrbitParams{}, o);
  REQUIRE(h.gammas.size() == 2);
  // Γ = 0: a bouncing bead on still plates loses its energy, chatters and rides for ever.
  CHECK(h.riding_forever[0] == o.beads);
  CHECK(sum(h.bottom[0]) == 0);
  CHECK(sum(h.top[0]) == 0);
  CHECK(std::isnan(h.bottom_spread[0]));
}

TEST_CASE("phase histogram is deterministic for a seed", "[phase_histogram]") {
  PhaseHistogramOptions o;
  o.gamma_low = 0.25;
  o.gamma_high = 0.3;
  o.gamma_steps = 2;
  o.beads = 3;
  o.transient_periods = 20;
  o.record_periods = 10;
  const PhaseHistogram a = phase_histogram(OrbitParams{}, o), b = phase_histogram(OrbitParams{}, o);
  CHECK(a.bottom == b.bottom);
  CHECK(a.top == b.top);
}

TEST_CASE("PhaseHistogramOptions::validate names the bad key", "[phase_histogram][errors]") {
  auto key_of = [](const PhaseHistogramOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const core::ParameterError& e) {
      return e.name();
    }
    return "(no throw)";
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PhaseHistogramOptions o;
  CHECK(key_of(o) == "(no throw)");
  o.gamma_low = -0.1;
  CHECK(key_of(o) == "histogram.gamma_low");
  o = {};
  o.gamma_low = nan;
  CHECK(key_of(o) == "histogram.gamma_low");
  o = {};
  o.gamma_high = 0.0;
  CHECK(key_of(o) == "histogram.gamma_high");
  o = {};
  o.gamma_low = 0.3;
  o.gamma_high = 0.2;
  CHECK(key_of(o) == "histogram.gamma_high");
  o = {};
  o.gamma_steps = 1;
  CHECK(key_of(o) == "histogram.gamma_steps");
  o = {};
  o.beads = 0;
  CHECK(key_of(o) == "histogram.beads");
  o = {};
  o.transient_periods = -1;
  CHECK(key_of(o) == "histogram.transient_periods");
  o = {};
  o.record_periods = 0;
  CHECK(key_of(o) == "histogram.record_periods");
  o = {};
  o.phase_bins = 1;
  CHECK(key_of(o) == "histogram.phase_bins");
  o = {};
  o.velocity_span = 0.0;
  CHECK(key_of(o) == "histogram.velocity_span");
  // phase_histogram validates both argument sets.
  o = {};
  o.beads = 0;
  CHECK_THROWS_AS(phase_histogram(OrbitParams{}, o), core::ParameterError);
  OrbitParams bad;
  bad.room = 0.0;
  CHECK_THROWS_AS(phase_histogram(bad, PhaseHistogramOptions{}), core::ParameterError);
}
