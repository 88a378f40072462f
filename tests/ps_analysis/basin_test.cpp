// The basin check (level 3): the primary orbit's basin at chosen Γ, riding cycles near the
// fold, a second period-1 orbit and a period-2 orbit, the transient rule, validation.
// Each classification is confirmed independently with core's engine.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// Distinct attractors here differ by > 0.1 rad in the bottom phase; a settled one repeats
// to ~1e-12 (|λ| <= 0.9 over >= 500 periods).
constexpr double kSettled = 1e-6;

OrbitParams species_a() { return OrbitParams{}; }  // ε = 0.5, H = 0.5, f = 50, g = 980

// The stable admissible orbit of `set` whose T1 is closest to `T1`.
const OrbitInfo* stable_near(const OrbitSet& set, double T1) {
  const OrbitInfo* best = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable() && (!best || std::abs(o.orbit.T1 - T1) < std::abs(best->orbit.T1 - T1)))
      best = &o;
  return best;
}

// Bottom-impact phases of a bead run through core's engine from a bottom impact at
// `phase` with approach speed `approach`, after `transient` periods, over `record`.
struct Run {
  std::vector<double> bottom_phases;
  int rides = 0;  // accumulations and lift-offs recorded
};
Run run_from_impact(const OrbitParams& p, double gamma, double phase, double approach, int transient, int record) {
  const core::BounceEngine engine(p.at(gamma));
  const auto& plates = engine.plates();
  const core::Instant t0 = core::Instant::from_phase(phase);
  const double u = plates.velocity(t0.phase());
  core::BeadState st =
      engine.flying(plates.contact_height(core::Plate::Bottom, t0.phase()), u + p.restitution * approach, t0);
  engine.run(st, transient);
  Run r;
  for (const auto& e : engine.events(st, record)) {
    if (e.kind != core::EventKind::Impact) ++r.rides;
    else if (e.plate == core::Plate::Bottom) r.bottom_phases.push_back(e.phase());
  }
  return r;
}

}  // namespace

TEST_CASE("basin at Gamma = 0.1 (species A): every sample ends on the primary orbit", "[basin]") {
  const OrbitParams p = species_a();
  const OrbitSet set = all_orbits(p, 0.1);
  REQUIRE(set.stable_count() == 1);
  const OrbitInfo* primary = stable_near(set, 0.0);
  REQUIRE(primary);
  const BasinOptions options;
  const BasinResult r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus, options);
  INFO(r.report());
  CHECK(r.samples == options.velocity_samples * options.phase_samples);
  CHECK(r.primary_fraction() == 1.0);
  CHECK(r.unique());
  CHECK(r.counts.at(Attractor::Primary) == r.samples);
  CHECK(r.gamma == 0.1);
  // |λ| = ε² = 0.25 (complex pair): 3 ln(1e-6)/ln(0.25) ≈ 30 < the 200-period minimum.
  CHECK(r.transient_periods == options.min_transient_periods);
}

TEST_CASE("the transient follows max|lambda|: 3 ln(tol)/ln(max|lambda|), within the bounds", "[basin]") {
  // Species A at Γ = 0.24 has two stable orbits; the one about to period-double has real
  // multipliers, the larger ≈ 0.867: 3 ln(1e-6)/ln(0.867) ≈ 290 periods.
  const OrbitParams p = species_a();
  const OrbitSet set = all_orbits(p, 0.24);
  const OrbitInfo* slow = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable() && (!slow || o.multipliers.max_modulus > slow->multipliers.max_modulus)) slow = &o;
  REQUIRE(slow);
  const double m = slow->multipliers.max_modulus;
  REQUIRE(m > 0.8);
  BasinOptions o;
  o.velocity_samples = 1;
  o.phase_samples = 2;
  const BasinResult r = sample_basin(p, slow->orbit, m, o);
  CHECK(r.transient_periods == int(3.0 * std::log(o.match_tolerance) / std::log(m)));
  CHECK(r.transient_periods > o.min_transient_periods);
  o.max_transient_periods = 250;
  CHECK(sample_basin(p, slow->orbit, m, o).transient_periods == 250);
  // An unstable "primary" gives no rule: the minimum is used.
  CHECK(sample_basin(p, slow->orbit, 1.5, o).transient_periods == o.min_transient_periods);
}

TEST_CASE("near the fold (Gamma = 0.055) samples end riding although the primary orbit is stable", "[basin]") {
  const OrbitParams p = species_a();
  const double gamma = 0.055;
  const OrbitSet set = all_orbits(p, gamma);
  REQUIRE(set.stable_count() == 1);
  const OrbitInfo* primary = stable_near(set, 0.0);
  REQUIRE(primary);
  BasinOptions o;
  o.velocity_samples = 6;
  o.phase_samples = 8;
  const BasinResult r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus, o);
  INFO(r.report());
  REQUIRE(r.counts.count(Attractor::Riding));
  CHECK(r.counts.at(Attractor::Riding) > 0);
  CHECK_FALSE(r.unique());
  CHECK(r.report().find("riding") != std::string::npos);
  // Independently: a gentle bottom impact, run 2000 periods in core's engine, keeps riding
  // (accumulations recur), while a bead started on the orbit stays there.
  const Run riding = run_from_impact(p, gamma, 1.0, 1.0, 2000, 100);
  CHECK(riding.rides > 0);
  const test::Repeat rep = test::engine_repeat(p, gamma, primary->orbit.V, primary->orbit.phi1);
  CHECK(rep.ok);
  CHECK(rep.dphi <= 1e-10);
}

TEST_CASE("Gamma = 0.24: a second stable period-1 orbit is classified as OtherPeriodOne", "[basin]") {
  const OrbitParams p = species_a();
  const double gamma = 0.24;
  const WindowReport w = find_windows(p);
  REQUIRE(w.stable);
  const OrbitSet set = all_orbits(p, gamma);
  REQUIRE(set.stable_count() == 2);
  // The primary is the branch that period-doubles at the stable window's end.
  const OrbitInfo* primary = stable_near(set, w.stable->high.orbit.T1);
  REQUIRE(primary);
  const OrbitInfo* other = nullptr;
  for (const auto& o : set.orbits)
    if (o.admissible() && o.stable() && &o != primary) other = &o;
  REQUIRE(other);
  BasinOptions o;
  o.velocity_samples = 6;
  o.phase_samples = 8;
  const BasinResult r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus, o);
  INFO(r.report());
  REQUIRE(r.counts.count(Attractor::OtherPeriodOne));
  CHECK(r.counts.at(Attractor::OtherPeriodOne) > 0);
  CHECK(r.counts.count(Attractor::Primary));
  // The engine holds a bead on the other orbit too: it is an attractor, not a transient.
  const double u_other = gamma * p.omega() * std::cos(other->orbit.phi1);
  const Run stay = run_from_impact(p, gamma, other->orbit.phi1, u_other - other->orbit.V, 500, 10);
  REQUIRE(stay.bottom_phases.size() >= 9);
  for (const double ph : stay.bottom_phases) CHECK(test::circular_distance(ph, other->orbit.phi1) <= kSettled);
  CHECK(test::circular_distance(other->orbit.phi1, primary->orbit.phi1) > 0.1);
}

TEST_CASE("Gamma = 0.25, past the period doubling: samples end on a period-2 orbit", "[basin]") {
  const OrbitParams p = species_a();
  const double gamma = 0.25;
  const WindowReport w = find_windows(p);
  REQUIRE(w.stable);
  REQUIRE(gamma > w.stable->high.gamma);
  const OrbitSet set = all_orbits(p, gamma);
  // The primary branch, continued past its end: admissible, unstable, λ < -1.
  const OrbitInfo* primary = nullptr;
  for (const auto& o : set.orbits)
    if (!primary || std::abs(o.orbit.T1 - w.stable->high.orbit.T1) < std::abs(primary->orbit.T1 - w.stable->high.orbit.T1))
      primary = &o;
  REQUIRE(primary);
  REQUIRE(primary->admissible());
  REQUIRE_FALSE(primary->stable());
  CHECK(std::min(primary->multipliers.lambda[0].real(), primary->multipliers.lambda[1].real()) < -1.0);
  BasinOptions o;
  o.velocity_samples = 6;
  o.phase_samples = 8;
  const BasinResult r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus, o);
  INFO(r.report());
  REQUIRE(r.counts.count(Attractor::PeriodN));
  CHECK(r.counts.at(Attractor::PeriodN) > 0);
  CHECK(r.primary_fraction() == 0.0);
  // Independently: perturb the primary orbit and let the engine run; the bottom phases
  // alternate between two values (period 2), the signature of the λ = -1 bifurcation.
  const double u1 = gamma * p.omega() * std::cos(primary->orbit.phi1);
  const Run run = run_from_impact(p, gamma, primary->orbit.phi1 + 1e-3, u1 - primary->orbit.V, 1000, 20);
  REQUIRE(run.rides == 0);
  REQUIRE(run.bottom_phases.size() >= 19);
  const auto& ph = run.bottom_phases;
  for (std::size_t k = 0; k + 2 < ph.size(); ++k) CHECK(test::circular_distance(ph[k], ph[k + 2]) <= kSettled);
  CHECK(test::circular_distance(ph[0], ph[1]) > 1e-3);
}

TEST_CASE("riding cycles also take Gamma values well inside the unique period-1 window", "[basin]") {
  // Not one interval: near Γ ≈ 0.078 (species A, f = 50) a riding cycle coexists with the
  // stable primary orbit again, above Γ ≈ 0.067 where level 3 is reported to begin.
  const OrbitParams p = species_a();
  const double gamma = 0.078;
  const OrbitSet set = all_orbits(p, gamma);
  REQUIRE(set.stable_count() == 1);
  const OrbitInfo* primary = stable_near(set, 0.0);
  REQUIRE(primary);
  const BasinResult r = sample_basin(p, primary->orbit, primary->multipliers.max_modulus);
  INFO(r.report());
  REQUIRE(r.counts.count(Attractor::Riding));
  CHECK(r.counts.at(Attractor::Riding) > 0);
  CHECK(r.primary_fraction() > 0.5);
  // Independently, a gentle impact keeps riding for 2000 periods in core's engine.
  bool any_rides = false;
  for (const double phase : {0.5, 1.5, 2.5, 3.5, 4.5, 5.5})
    any_rides = any_rides || run_from_impact(p, gamma, phase, 2.0, 2000, 100).rides > 0;
  CHECK(any_rides);
}

TEST_CASE("BasinResult and Attractor names", "[basin]") {
  BasinResult r;
  CHECK(r.primary_fraction() == 0.0);
  CHECK_FALSE(r.unique());
  r.samples = 8;
  r.counts[Attractor::Primary] = 6;
  r.counts[Attractor::PeriodN] = 2;
  CHECK(r.primary_fraction() == 0.75);
  CHECK_FALSE(r.unique());
  CHECK(r.report().find("longer-period orbit: 2") != std::string::npos);
  r.counts.erase(Attractor::PeriodN);
  r.counts[Attractor::Primary] = 8;
  CHECK(r.unique());
  for (const auto a : {Attractor::Primary, Attractor::OtherPeriodOne, Attractor::PeriodN, Attractor::Riding,
                       Attractor::Undetermined})
    CHECK(std::string(to_string(a)) != "?");
  AttractorWindow w;
  CHECK(w.report().find("none found") != std::string::npos);
}

TEST_CASE("BasinOptions::validate and unique_attractor_window reject bad options naming the key",
          "[basin][errors]") {
  auto key_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const core::ParameterError& e) {
      return e.name();
    }
    return "(no throw)";
  };
  struct Bad {
    std::string key;
    BasinOptions o;
  };
  auto with = [](auto change) {
    BasinOptions o;
    change(o);
    return o;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"basin.velocity_samples", with([](BasinOptions& o) { o.velocity_samples = 0; })},
      {"basin.phase_samples", with([](BasinOptions& o) { o.phase_samples = 0; })},
      {"basin.velocity_span", with([](BasinOptions& o) { o.velocity_span = 0.0; })},
      {"basin.velocity_span", with([&](BasinOptions& o) { o.velocity_span = nan; })},
      {"basin.min_transient_periods", with([](BasinOptions& o) { o.min_transient_periods = 0; })},
      {"basin.max_transient_periods", with([](BasinOptions& o) { o.max_transient_periods = 100; })},
      {"basin.record_periods", with([](BasinOptions& o) { o.record_periods = 1; })},
      {"basin.max_period", with([](BasinOptions& o) { o.max_period = 0; })},
      {"basin.max_period", with([](BasinOptions& o) { o.max_period = 9; })},  // > record_periods/2
      {"basin.match_tolerance", with([](BasinOptions& o) { o.match_tolerance = 0.0; })},
      {"basin.match_tolerance", with([](BasinOptions& o) { o.match_tolerance = 0.5; })},
  };
  const OrbitParams p = species_a();
  const Orbit orbit = complete_orbit(p, 0.1, -0.9, 0.53 * p.period());
  for (const auto& b : bad) {
    CHECK(key_of([&] { b.o.validate(); }) == b.key);
    CHECK(key_of([&] { sample_basin(p, orbit, 0.25, b.o); }) == b.key);
  }
  CHECK(key_of([&] { BasinOptions{}.validate(); }) == "(no throw)");
  const WindowReport empty;  // no unique interval: nothing to check
  CHECK(key_of([&] { unique_attractor_window(p, empty, {}, 0.0); }) == "attractor.probe_step");
  CHECK(key_of([&] { unique_attractor_window(p, empty, {}, 2e-3, 0.0); }) == "attractor.resolution");
  const AttractorWindow none = unique_attractor_window(p, empty);
  CHECK(none.intervals.empty());
  CHECK(none.basin_checks == 0);
}

TEST_CASE("the attractor scan reports its progress: once per probe, rising to 1, without changing the result") {
  const OrbitParams p = species_a();
  const WindowReport r = find_windows(p);
  REQUIRE_FALSE(r.unique.empty());
  BasinOptions coarse;  // few samples: this checks the bookkeeping, not the basin
  coarse.velocity_samples = 3;
  coarse.phase_samples = 4;
  const double probe_step = 0.05, resolution = 0.01;
  std::vector<double> fractions;
  const AttractorWindow with = unique_attractor_window(p, r, coarse, probe_step, resolution,
                                                       [&](double f) { fractions.push_back(f); });
  const AttractorWindow without = unique_attractor_window(p, r, coarse, probe_step, resolution);
  int probes = 0;
  for (const auto& u : r.unique) probes += std::max(2, int(std::ceil((u.high.gamma - u.low.gamma) / probe_step)));
  REQUIRE(int(fractions.size()) == probes);
  for (std::size_t k = 1; k < fractions.size(); ++k) CHECK(fractions[k] > fractions[k - 1]);
  CHECK(fractions.back() == 1.0);
  CHECK(with.basin_checks == without.basin_checks);
  REQUIRE(with.intervals.size() == without.intervals.size());
  for (std::size_t k = 0; k < with.intervals.size(); ++k) {
    CHECK(with.intervals[k].low == without.intervals[k].low);
    CHECK(with.intervals[k].high == without.intervals[k].high);
  }
}

TEST_CASE("the attractor scan stops at its next basin check once its stop flag is raised") {
  const OrbitParams p = species_a();
  const WindowReport r = find_windows(p);
  REQUIRE_FALSE(r.unique.empty());
  BasinOptions coarse;  // few samples: this checks where the scan stops, not the basin
  coarse.velocity_samples = 3;
  coarse.phase_samples = 4;
  const double probe_step = 0.05, resolution = 0.01;
  std::atomic<bool> stop{true};
  SECTION("raised before the call: no basin check is made") {
    try {
      unique_attractor_window(p, r, coarse, probe_step, resolution, {}, &stop);
      FAIL("the scan ran to its end with its stop flag raised");
    } catch (const AttractorScanStopped& e) {
      CHECK(e.basin_checks == 0);
    }
  }
  SECTION("raised after the second probe: exactly two checks are made") {
    stop = false;
    const int stop_after = 2;
    int probes = 0;
    try {
      unique_attractor_window(p, r, coarse, probe_step, resolution,
                              [&](double) { if (++probes == stop_after) stop = true; }, &stop);
      FAIL("the scan ran to its end with its stop flag raised");
    } catch (const AttractorScanStopped& e) {
      CHECK(e.basin_checks == stop_after);
      CHECK(probes == stop_after);
    }
  }
  SECTION("never raised: the result is the one without a flag") {
    stop = false;
    const AttractorWindow with = unique_attractor_window(p, r, coarse, probe_step, resolution, {}, &stop);
    const AttractorWindow without = unique_attractor_window(p, r, coarse, probe_step, resolution);
    CHECK(with.basin_checks == without.basin_checks);
    REQUIRE(with.intervals.size() == without.intervals.size());
    for (std::size_t k = 0; k < with.intervals.size(); ++k) {
      CHECK(with.intervals[k].low == without.intervals[k].low);
      CHECK(with.intervals[k].high == without.intervals[k].high);
    }
  }
}
