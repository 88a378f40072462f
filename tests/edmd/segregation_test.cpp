// SegregationObserver: the statistic S on constructed tile counts, the verdict on a
// constructed segregated configuration and on a random one, the order-parameter field,
// the correlation length of stripes (closed form), the mobility, sampling times, the
// power-law fit and checkpointing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <utility>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::kRound;

namespace {

// Relabel the beads of `sim` by position: species[i] = label(x, y). The simulator has no
// setter (species are fixed at placement), so this rewrites the species table inside a
// checkpoint and loads it back; the layout is Simulation::save's (header, counters, then
// beads, counters, ids, species as size-prefixed arrays) and is checked on the way.
void relabel(Simulation& sim, const std::function<std::uint8_t(double, double)>& label) {
  std::stringstream out;
  sim.save(out);
  std::string bytes = out.str();
  const std::uint64_t n = sim.size();
  std::size_t at = edmd::test::kCheckpointHeader;
  auto skip_array = [&](std::size_t element) {
    std::uint64_t size = 0;
    REQUIRE(at + 8 <= bytes.size());
    std::memcpy(&size, bytes.data() + at, 8);
    REQUIRE(size == n);  // else the checkpoint layout changed: update this helper
    at += 8 + element * n;
  };
  skip_array(sizeof(Bead));
  skip_array(sizeof(std::uint32_t));  // collision counters
  skip_array(sizeof(std::uint32_t));  // ids
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + at, 8);
  REQUIRE(size == n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto b = sim.bead(i);
    bytes[at + 8 + i] = char(label(b.x, b.y));
  }
  std::stringstream in(bytes);
  sim.load(in);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto b = sim.bead(i);
    REQUIRE(b.species == label(b.x, b.y));
  }
}

SegregationOptions options(int relabellings = 199) {
  SegregationOptions o;
  o.tile = 3.0;
  o.interval = 1.0;
  o.relabellings = relabellings;
  return o;
}

}  // namespace

TEST_CASE("segregation: S on constructed tile counts", "[segregation]") {
  using S = SegregationObserver;
  // Fully segregated tiles: ψ = ±1 everywhere.
  CHECK(S::statistic({5, 7, 3}, {5, 7, 3}) == 1.0);
  CHECK(S::statistic({0, 0}, {4, 9}) == 1.0);
  CHECK(S::statistic({6, 0, 2, 0}, {6, 4, 2, 8}) == 1.0);
  // Perfectly alternating beads: every tile half A, half B, ψ = 0.
  CHECK(S::statistic({2, 3, 1}, {4, 6, 2}) == 0.0);
  // ψ = (3 - 1)/4 = 1/2 in one tile: S = 1/4.
  CHECK(S::statistic({3}, {4}) == 0.25);
  // Occupancy-weighted: (2·1² + 6·0²) / 8.
  CHECK(S::statistic({2, 3}, {2, 6}) == 0.25);
  // Empty tiles do not count; nothing at all gives 0.
  CHECK(S::statistic({2, 0, 3}, {2, 0, 6}) == 0.25);
  CHECK(S::statistic({0, 0}, {0, 0}) == 0.0);
}

TEST_CASE("segregation: S of a random mixture is ~1/n̄ (counting noise)", "[segregation]") {
  // Binomial labels, p = 1/2, m beads per tile: E[ψ²] = 1/m.
  constexpr int kTiles = 20000, kPerTile = 8;
  std::mt19937_64 rng(5);
  std::bernoulli_distribution coin(0.5);
  std::vector<int> first(kTiles, 0), total(kTiles, kPerTile);
  for (auto& f : first)
    for (int k = 0; k < kPerTile; ++k) f += coin(rng);
  // Var[ψ²] for m = 8: E[ψ⁴] - E[ψ²]² = (3m² - 2m)/m⁴ - 1/m² = 2(m - 1)/m³;
  // the mean of kTiles such values is within 5 standard errors.
  const double sd = std::sqrt(2.0 * (kPerTile - 1) / std::pow(kPerTile, 3) / kTiles);
  CHECK(SegregationObserver::statistic(first, total) == Approx(1.0 / kPerTile).margin(5 * sd));
}

TEST_CASE("segregation: options are validated, naming the key", "[segregation]") {
  const SystemParams p = edmd::test::small_paper_bilayer();
  auto rejects = [&](SegregationOptions o, const std::string& key) {
    INFO(key);
    try {
      SegregationObserver obs(p, o);
      FAIL("accepted");
    } catch (const core::ParameterError& e) {
      CHECK(e.name() == key);
    }
  };
  SegregationOptions o = options();
  o.tile = 0.5;
  rejects(o, "observe.segregation.tile");
  o = options();
  o.tile = 16.0;  // > L/2
  rejects(o, "observe.segregation.tile");
  o = options();
  o.interval = 0.0;
  rejects(o, "observe.segregation.interval");
  o = options();
  o.relabellings = 10;
  rejects(o, "observe.segregation.relabellings");
  o = options();
  o.threshold = -1.0;
  rejects(o, "observe.segregation.threshold");
  o = options();
  o.early_to = o.early_from;
  rejects(o, "observe.segregation.early_to");
}

TEST_CASE("segregation: a constructed segregated configuration", "[segregation]") {
  const SystemParams p = edmd::test::small_paper_bilayer();  // L = 30: 10 x 10 tiles of 3
  Simulation sim(p);
  const double half = p.box / 2.0;  // a tile edge
  relabel(sim, [&](double x, double) { return std::uint8_t(x < half ? 0 : 1); });
  SegregationObserver obs(p, options());
  REQUIRE(obs.tiles() == 10);
  CHECK(obs.next_sample() == 0.0);
  obs.on_sample(sim);
  CHECK(obs.next_sample() == 1.0);
  REQUIRE(obs.samples().size() == 1);
  const SegregationSample& s = obs.samples()[0];
  CHECK(s.time == 0.0);
  CHECK(s.statistic == 1.0);  // every tile is pure
  CHECK(s.relabelled_max < 0.5);

  const Verdict v = obs.verdict();
  INFO(v.report());
  CHECK(v.segregated);
  CHECK(is_segregated(s, options().threshold));  // the sample's verdict is the observer's
  CHECK_FALSE(is_segregated(s, v.ratio));          // ratio > threshold, strictly
  CHECK(v.p_value == Approx(1.0 / 200.0));  // no relabelling reaches S = 1: p = 1/(M+1)
  CHECK(v.confidence == Approx(1.0 - 1.0 / 200.0));
  CHECK(v.ratio == Approx(1.0 / s.relabelled_mean));
  // A random mixture's S is ~1/n̄, n̄ = 784/100 beads per tile.
  CHECK(v.ratio == Approx(7.84).epsilon(0.25));
  CHECK(v.report().find("SEGREGATED") != std::string::npos);

  // The field: +1 on the left half of the tiles, -1 on the right.
  const auto& psi = obs.field();
  REQUIRE(psi.size() == 100);
  for (int ty = 0; ty < 10; ++ty)
    for (int tx = 0; tx < 10; ++tx) {
      INFO("tile " << tx << ", " << ty);
      REQUIRE_FALSE(std::isnan(psi[std::size_t(ty * 10 + tx)]));
      CHECK(psi[std::size_t(ty * 10 + tx)] == (tx < 5 ? 1.0 : -1.0));
    }

  // Correlation length of stripes of period L: only (m, 0) modes, odd m <= G/2 = 5, with
  // |ψ̂(m)|² ∝ 1/sin²(πm/G) (a square wave on G = 10 tiles). L(t) = 2π/k1 with k1 the
  // power-weighted mean of 2πm/L.
  double power = 0, moment = 0;
  for (int m = 1; m <= 5; m += 2) {
    const double w = 1.0 / std::pow(std::sin(std::numbers::pi * m / 10.0), 2);
    power += w;
    moment += m * w;
  }
  CHECK(s.length == Approx(p.box * power / moment).epsilon(1e-12));

  // Mobility: all beads sit in ψ = ±1 tiles (bins 0 and 9); the t = 0 sample is early.
  const auto centres = obs.mobility_centres();
  REQUIRE(centres.size() == 10);
  CHECK(centres.front() == Approx(-0.9));
  CHECK(centres.back() == Approx(0.9));
  double ke_left = 0, ke_right = 0;
  std::int64_t left = 0, right = 0;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    const double ke = 0.5 * (b.vx * b.vx + b.vy * b.vy);
    if (b.x < half) ke_left += ke, ++left;
    else ke_right += ke, ++right;
  }
  const auto& counts = obs.mobility_counts(false);
  CHECK(counts[9] == left);   // ψ = +1: species 0, the left half
  CHECK(counts[0] == right);
  for (int b = 1; b < 9; ++b) CHECK(counts[std::size_t(b)] == 0);
  const auto mob = obs.mobility(false);
  CHECK(mob[9] == Approx(ke_left / double(left)).epsilon(1e-12));
  CHECK(mob[0] == Approx(ke_right / double(right)).epsilon(1e-12));
  CHECK(std::isnan(mob[4]));
  for (auto c : obs.mobility_counts(true)) CHECK(c == 0);  // late window starts at 50
}

TEST_CASE("segregation: a random configuration is mixed", "[segregation]") {
  SystemParams p = edmd::test::small_paper_bilayer();
  Simulation sim(p);  // species are shuffled at placement
  SegregationOptions o = options();
  o.tile = 2.0;  // 15 x 15 tiles of ~3.5 beads: S fluctuates by ~sqrt(2/225) ≈ 9%
  SegregationObserver obs(p, o);
  obs.on_sample(sim);
  const Verdict v = obs.verdict();
  INFO(v.report());
  CHECK_FALSE(v.segregated);
  CHECK_FALSE(is_segregated(obs.samples().back(), o.threshold));
  CHECK(v.ratio == Approx(1.0).margin(0.4));  // 4 standard deviations
  CHECK(v.p_value > 1.0 / 200.0);
  CHECK(v.report().find("mixed") != std::string::npos);
}

TEST_CASE("segregation: samples at start, start + interval, ... during a run", "[segregation]") {
  const SystemParams p = edmd::test::small_paper_bilayer(12.0, 100);
  SegregationOptions o = options(19);
  o.start = 0.05;
  o.interval = 0.1;
  o.tile = 2.0;
  SegregationObserver obs(p, o);
  Simulation sim(p);
  sim.add_observer(&obs);
  sim.run_until(0.5);
  REQUIRE(obs.samples().size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    // Sample times are the requested ones, to the rounding of the rebased clock.
    CHECK(obs.samples()[k].time == Approx(0.05 + 0.1 * double(k)).margin(8 * kRound));
    CHECK(obs.samples()[k].statistic >= 0.0);
    CHECK(obs.samples()[k].statistic <= 1.0);
  }
  CHECK(obs.next_sample() == Approx(0.55));

  // Checkpoint round trip.
  std::stringstream buf;
  obs.save(buf);
  SegregationObserver copy(p, o);
  copy.load(buf);
  REQUIRE(copy.samples().size() == 5);
  CHECK(copy.samples().back().statistic == obs.samples().back().statistic);
  CHECK(copy.verdict().p_value == obs.verdict().p_value);
  CHECK(copy.next_sample() == obs.next_sample());
}

TEST_CASE("segregation: power-law fit of L(t)", "[segregation]") {
  // Samples with L = 2 t^0.25 exactly, given to the observer through its checkpoint
  // format (next sample, then size-prefixed arrays: samples, field, relabelled S, and
  // the four mobility arrays).
  const SystemParams p = edmd::test::small_paper_bilayer();
  std::vector<SegregationSample> samples;
  for (int k = 1; k <= 8; ++k) {
    SegregationSample s;
    s.time = 5.0 * k;
    s.length = 2.0 * std::pow(s.time, 0.25);
    samples.push_back(s);
  }
  samples.push_back({});  // t = 0: excluded (log 0)
  const SegregationOptions o = options();
  std::stringstream buf;
  auto put = [&](const auto& v) { buf.write(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(o.start + double(samples.size()) * o.interval);  // the next sample, on the observer's schedule
  put(std::uint64_t(samples.size()));
  buf.write(reinterpret_cast<const char*>(samples.data()), std::streamsize(samples.size() * sizeof(SegregationSample)));
  put(std::uint64_t(0));  // field: not sampled yet
  put(std::uint64_t(0));  // relabelled statistics: none yet
  for (int k = 0; k < 4; ++k) {  // mobility sums and counts: zero
    put(std::uint64_t(o.mobility_bins));
    for (int b = 0; b < o.mobility_bins; ++b) put(std::int64_t(0));
  }
  SegregationObserver obs(p, o);
  obs.load(buf);
  REQUIRE(obs.samples().size() == 9);

  const PowerLawFit fit = obs.fit_length(0.0);
  CHECK(fit.points == 8);
  CHECK(fit.exponent == Approx(0.25).epsilon(1e-12));
  CHECK(fit.prefactor == Approx(2.0).epsilon(1e-12));
  CHECK(fit.exponent_error < 1e-10);
  const PowerLawFit late = obs.fit_length(22.0);  // t = 25, ..., 40
  CHECK(late.points == 4);
  CHECK(late.exponent == Approx(0.25).epsilon(1e-12));
  CHECK(obs.fit_length(36.0).points == 1);
  CHECK(obs.fit_length(36.0).exponent == 0.0);  // too few points: no fit
}

TEST_CASE("segregation: a checkpoint written with other options is refused", "[segregation][checkpoint]") {
  const SystemParams p = edmd::test::small_paper_bilayer();
  Simulation sim(p);
  SegregationObserver obs(p, options(19));
  sim.add_observer(&obs);
  sim.run_until(2.5);
  REQUIRE(obs.samples().size() == 3);
  std::stringstream buf;
  obs.save(buf);
  const std::string bytes = buf.str();
  auto refused = [&](const SegregationOptions& o, const std::string& names) {
    SegregationObserver copy(p, o);
    std::stringstream in(bytes);
    try {
      copy.load(in);
      FAIL("loaded a checkpoint written with other options");
    } catch (const std::runtime_error& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(names) != std::string::npos);
    }
  };
  SegregationOptions o = options(19);
  o.relabellings = 29;
  refused(o, "relabelled statistics");
  o = options(19);
  o.mobility_bins = 12;
  refused(o, "mobility");
  o = options(19);
  o.interval = 0.5;
  refused(o, "schedule");
  SegregationObserver same(p, options(19));
  std::stringstream in(bytes);
  CHECK_NOTHROW(same.load(in));
}

TEST_CASE("segregation: the power-law fit, from chosen exponents", "[segregation]") {
  std::vector<std::pair<double, double>> points;
  for (int k = 1; k <= 6; ++k) points.emplace_back(2.0 * k, 3.0 * std::pow(2.0 * k, 0.4));
  points.emplace_back(0.0, 1.0);  // t = 0 and a non-finite L are skipped
  points.emplace_back(5.0, std::numeric_limits<double>::quiet_NaN());
  const PowerLawFit fit = fit_power_law(points);
  CHECK(fit.points == 6);
  CHECK(fit.exponent == Approx(0.4).epsilon(1e-12));
  CHECK(fit.prefactor == Approx(3.0).epsilon(1e-12));
  CHECK(fit.exponent_error < 1e-12);
  // Every point at one time: no slope to fit, and no NaN.
  const PowerLawFit flat = fit_power_law({{4.0, 1.0}, {4.0, 2.0}, {4.0, 3.0}});
  CHECK(flat.points == 3);
  CHECK(flat.exponent == 0.0);
  CHECK(std::isfinite(flat.exponent_error));
}
