// CollisionAngleObserver on synthetic collisions: the pair index, θ binning, the mean
// angle, ε_eff(θ) known answers, collisions with a held bead, the start time, validation
// and checkpointing.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "syncseg/edmd/observers/collision_angles.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;

// A collision at angle θ to the horizontal: normal (cos θ, 0, sin θ) (or pointing down).
// The beads move at U along x together and at ±w vertically (out of phase); after the
// collision they keep U but exchange, along the normal, what a head-on collision would:
// written from the impact law by hand, c = (1 + ε) w sin θ (see below).
PairCollision collision(double theta, std::uint8_t a, std::uint8_t b, double eps, double U = 3.0,
                        double w = 2.0, double time = 1.0, bool downward = false) {
  PairCollision c;
  c.time = time;
  c.species_i = a;
  c.species_j = b;
  const double nz = downward ? -std::sin(theta) : std::sin(theta);
  c.normal[0] = std::cos(theta);
  c.normal[2] = nz;
  // v_i = (U, 0, w), v_j = (U, 0, -w): approach (v_i - v_j)·n = 2 w nz; each bead's
  // velocity changes by (1 + ε)/2 · approach · n = (1 + ε) w nz n.
  const double k = (1.0 + eps) * w * nz;
  const double vi[3] = {U, 0.0, w}, vj[3] = {U, 0.0, -w};
  for (int d = 0; d < 3; ++d) {
    c.vi_before[d] = vi[d];
    c.vj_before[d] = vj[d];
    c.vi_after[d] = vi[d] - k * c.normal[d];
    c.vj_after[d] = vj[d] + k * c.normal[d];
  }
  c.restitution = eps;
  return c;
}

// ε_eff for that collision: horizontal energy 2U² before, (U - k cos θ)² + (U + k cos θ)²
// after, so ε_eff = 1 + (k cos θ / U)².
double expected_eff(double theta, double eps, double U = 3.0, double w = 2.0) {
  const double k = (1.0 + eps) * w * std::sin(theta);
  return 1.0 + std::pow(k * std::cos(theta) / U, 2);
}

// An observer of two species in 15° bins.
CollisionAngleObserver fifteen_degree_bins() {
  CollisionAngleOptions o;
  o.bins = 6;
  return CollisionAngleObserver(2, o);
}

}  // namespace

TEST_CASE("collision angles: the unordered pair index", "[collision_angles]") {
  for (std::size_t species = 1; species <= 4; ++species) {
    CollisionAngleObserver obs(species, {});
    CHECK(obs.pairs() == species * (species + 1) / 2);
    std::set<std::size_t> seen;
    for (std::size_t a = 0; a < species; ++a)
      for (std::size_t b = a; b < species; ++b) {
        const std::size_t k = obs.pair_index(a, b);
        CHECK(obs.pair_index(b, a) == k);
        CHECK(k < obs.pairs());
        seen.insert(k);
      }
    CHECK(seen.size() == obs.pairs());  // a bijection
  }
  CollisionAngleObserver two(2, {});
  CHECK(two.pair_index(0, 0) == 0);  // A-A
  CHECK(two.pair_index(0, 1) == 1);  // A-B
  CHECK(two.pair_index(1, 1) == 2);  // B-B
}

TEST_CASE("collision angles: θ is binned from 0 to π/2, whichever bead is on top", "[collision_angles]") {
  CollisionAngleOptions o;
  o.bins = 9;  // 10° bins
  CollisionAngleObserver obs(2, o);
  CHECK(obs.bins() == 9);
  CHECK(obs.bin_centre(0) == Approx(5.0 * std::numbers::pi / 180.0));
  CHECK(obs.bin_centre(8) == Approx(85.0 * std::numbers::pi / 180.0));
  const double deg = std::numbers::pi / 180.0;
  obs.on_pair(collision(25 * deg, 0, 0, 0.5));                       // bin 2
  obs.on_pair(collision(25 * deg, 0, 0, 0.5, 3, 2, 1, true));        // the same θ, i above j
  obs.on_pair(collision(0.0, 0, 1, 0.7));                            // bin 0
  obs.on_pair(collision(kHalfPi, 1, 0, 0.7));                        // θ = 90°: the last bin
  obs.on_pair(collision(47 * deg, 1, 1, 0.8));                       // bin 4
  const std::size_t aa = obs.pair_index(0, 0), ab = obs.pair_index(0, 1), bb = obs.pair_index(1, 1);
  CHECK(obs.counts(aa)[2] == 2);
  CHECK(obs.total(aa) == 2);
  CHECK(obs.counts(ab)[0] == 1);
  CHECK(obs.counts(ab)[8] == 1);
  CHECK(obs.total(ab) == 2);
  CHECK(obs.counts(bb)[4] == 1);
  CHECK(obs.total(bb) == 1);
  CHECK(obs.mean_angle(aa) == Approx(25 * deg));
  CHECK(obs.mean_angle(ab) == Approx(45 * deg));
  CHECK(obs.mean_angle(bb) == Approx(47 * deg));
}

TEST_CASE("collision angles: ε_eff(θ) known answers", "[collision_angles]") {
  CollisionAngleObserver obs = fifteen_degree_bins();
  const double deg = std::numbers::pi / 180.0;
  // Nearly horizontal line of centres: out-of-phase beads (±w) moving together (U)
  // exchange little along the normal; ε_eff = 1 + (k cos θ / U)², just above 1.
  obs.on_pair(collision(7.5 * deg, 0, 1, 0.7));
  // Two collisions in the 30-45° bin: ε_eff averages over them.
  obs.on_pair(collision(35 * deg, 0, 1, 0.7));
  obs.on_pair(collision(40 * deg, 0, 1, 0.7, 3.0, 4.0));
  // A head-on horizontal collision (θ = 0): the normal relative velocity 2u is replaced
  // by 2εu, so the horizontal energy scales by ε² (known answer for same-species A-A).
  PairCollision head_on;
  head_on.species_i = head_on.species_j = 0;
  head_on.time = 1.0;
  head_on.normal[0] = 1.0;
  const double u = 2.0, eps = 0.5;
  head_on.vi_before[0] = u;
  head_on.vj_before[0] = -u;
  head_on.vi_after[0] = -eps * u;
  head_on.vj_after[0] = eps * u;
  obs.on_pair(head_on);
  // No horizontal motion before: nothing to compare, not counted in ε_eff.
  PairCollision vertical;
  vertical.species_i = vertical.species_j = 1;
  vertical.time = 1.0;
  vertical.normal[2] = 1.0;
  vertical.vi_before[2] = 1.0;
  vertical.vi_after[2] = -0.8;
  obs.on_pair(vertical);

  const auto ab = obs.effective_restitution(obs.pair_index(0, 1));
  CHECK(ab[0] == Approx(expected_eff(7.5 * deg, 0.7)));
  CHECK(ab[2] == Approx(0.5 * (expected_eff(35 * deg, 0.7) + expected_eff(40 * deg, 0.7, 3.0, 4.0))));
  CHECK(ab[2] > 1.0);  // out-of-phase collisions at an angle gain horizontal energy
  CHECK(std::isnan(ab[1]));
  const auto aa = obs.effective_restitution(obs.pair_index(0, 0));
  CHECK(aa[0] == Approx(eps * eps));
  const auto bb = obs.effective_restitution(obs.pair_index(1, 1));
  CHECK(obs.counts(obs.pair_index(1, 1))[5] == 1);  // counted in the histogram...
  CHECK(std::isnan(bb[5]));                          // ...but not in ε_eff
}

TEST_CASE("collision angles: a collision with a held bead counts in θ, apart, but not in ε_eff", "[collision_angles]") {
  CollisionAngleObserver obs = fifteen_degree_bins();
  const double deg = std::numbers::pi / 180.0;
  obs.on_pair(collision(35 * deg, 0, 1, 0.7));
  PairCollision held = collision(40 * deg, 1, 0, 0.7, 3.0, 4.0);
  held.held = true;
  obs.on_pair(held);
  const std::size_t ab = obs.pair_index(0, 1);
  CHECK(obs.counts(ab)[2] == 2);
  CHECK(obs.held(ab)[2] == 1);
  CHECK(obs.total_held(ab) == 1);
  CHECK(obs.total_held(obs.pair_index(0, 0)) == 0);
  CHECK(obs.mean_angle(ab) == Approx(37.5 * deg));
  // ε_eff is the free collision's alone, not the mean over both.
  CHECK(obs.effective_restitution(ab)[2] == Approx(expected_eff(35 * deg, 0.7)));
  // A bin holding only held collisions has no ε_eff.
  held.normal[0] = std::cos(80 * deg), held.normal[2] = std::sin(80 * deg);
  obs.on_pair(held);
  CHECK(obs.held(ab)[5] == 1);
  CHECK(std::isnan(obs.effective_restitution(ab)[5]));
}

TEST_CASE("collision angles: collisions before `start` are ignored", "[collision_angles]") {
  CollisionAngleOptions o;
  o.start = 2.0;
  CollisionAngleObserver obs(2, o);
  obs.on_pair(collision(0.3, 0, 0, 0.5, 3, 2, 1.999));
  CHECK(obs.total(0) == 0);
  CHECK(std::isnan(obs.mean_angle(0)));
  obs.on_pair(collision(0.3, 0, 0, 0.5, 3, 2, 2.0));
  CHECK(obs.total(0) == 1);
}

TEST_CASE("collision angles: options are validated, and the state survives a checkpoint", "[collision_angles]") {
  CollisionAngleOptions bad;
  bad.bins = 1;
  CHECK_THROWS_AS(CollisionAngleObserver(2, bad), core::ParameterError);
  bad = {};
  bad.start = -1.0;
  try {
    CollisionAngleObserver obs(2, bad);
    FAIL("accepted a negative start");
  } catch (const core::ParameterError& e) {
    CHECK(e.name() == "observe.collision_angles.start");
  }

  CollisionAngleObserver obs(2, {});
  for (int k = 0; k < 50; ++k) {
    PairCollision c = collision(0.03 * k, std::uint8_t(k % 2), std::uint8_t(k % 3 == 0), 0.6);
    c.held = k % 7 == 0;
    obs.on_pair(c);
  }
  std::stringstream buf;
  obs.save(buf);
  CollisionAngleObserver copy(2, {});
  copy.load(buf);
  for (std::size_t q = 0; q < obs.pairs(); ++q) {
    CHECK(copy.counts(q) == obs.counts(q));
    CHECK(copy.held(q) == obs.held(q));
    CHECK(copy.mean_angle(q) == obs.mean_angle(q));
    const auto x = copy.effective_restitution(q), y = obs.effective_restitution(q);
    for (std::size_t k = 0; k < x.size(); ++k) CHECK((x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k]))));
  }
}

TEST_CASE("collision angles: a checkpoint written with other bins is refused", "[collision_angles][checkpoint]") {
  CollisionAngleObserver obs(2, {});
  obs.on_pair(collision(0.3, 0, 1, 0.6));
  std::stringstream buf;
  obs.save(buf);
  CollisionAngleOptions other;
  other.bins = 2 * CollisionAngleOptions{}.bins;
  CollisionAngleObserver copy(2, other);
  try {
    copy.load(buf);
    FAIL("loaded a histogram of other bins");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("collision-angle histogram") != std::string::npos);
  }
}
