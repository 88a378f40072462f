// Impact laws: plate impacts, two-bead impacts, the tangential (roughness) kick.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "syncseg/core/impact.hpp"

using namespace syncseg::core;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// A handful of roundings of O(1) velocities.
constexpr double kRoundoff = 32 * kEps;

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v;
  do v = Vec3(n(rng), n(rng), n(rng));
  while (v.norm() < 1e-3);
  return v.normalized();
}

Vec3 random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

double kinetic(const Vec3& a, const Vec3& b) { return 0.5 * a.squaredNorm() + 0.5 * b.squaredNorm(); }

}  // namespace

TEST_CASE("impact: plate impact reverses the relative velocity, scaled by ε") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-50, 50), e(0, 1);
  for (int i = 0; i < 10000; ++i) {
    const double v = u(rng), w = u(rng), eps = e(rng);
    const double out = plate_impact_velocity(v, w, eps);
    const double scale = std::abs(v) + std::abs(w);
    INFO("v=" << v << " u=" << w << " eps=" << eps);
    REQUIRE(out - w == Approx(-eps * (v - w)).margin(kRoundoff * scale));
    // ε = 1 conserves the relative speed.
    const double elastic = plate_impact_velocity(v, w, 1.0);
    REQUIRE(std::abs(elastic - w) == Approx(std::abs(v - w)).margin(kRoundoff * scale));
    REQUIRE((elastic - w) * (v - w) <= 0.0);
    // ε = 0: the bead leaves with the plate.
    REQUIRE(plate_impact_velocity(v, w, 0.0) == Approx(w).margin(kRoundoff * scale));
  }
  // Constant-expression use: a bead at -3 meeting a still plate with ε = 0.5 leaves at 1.5.
  static_assert(plate_impact_velocity(-3.0, 0.0, 0.5) == 1.5);
  static_assert(plate_impact_velocity(-2.0, 1.0, 1.0) == 4.0);
}

TEST_CASE("impact: pair impact conserves momentum and obeys the normal restitution law") {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> e(0, 1);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 v1 = random_vec(rng, 30), v2 = random_vec(rng, 30), n = random_unit(rng);
    const double eps = i % 10 == 0 ? 1.0 : e(rng);
    const Vec3 kick = (i % 2) ? random_vec(rng, 5) : Vec3::Zero();
    const PairVelocities out = pair_impact(v1, v2, n, eps, kick);
    const double scale = v1.norm() + v2.norm() + kick.norm();
    INFO("case " << i << " eps=" << eps);
    // Momentum (equal masses), with and without a kick.
    REQUIRE((out.first + out.second - v1 - v2).norm() <= kRoundoff * scale);
    // Normal relative velocity: reversed and scaled by ε, whatever the kick.
    const double wn = (v1 - v2).dot(n);
    const double wn_after = (out.first - out.second).dot(n);
    REQUIRE(wn_after == Approx(-eps * wn).margin(kRoundoff * scale));
    // The tangential relative velocity changes by exactly the kick's tangential part
    // (v1 - v2 decreases by it; the sign is immaterial for a symmetric random kick).
    const Vec3 kick_t = kick - kick.dot(n) * n;
    const Vec3 wt_before = (v1 - v2) - wn * n;
    const Vec3 wt_after = (out.first - out.second) - wn_after * n;
    REQUIRE((wt_after - wt_before + kick_t).norm() <= kRoundoff * scale);
  }
}

TEST_CASE("impact: pair impact with ε = 1 and no kick conserves kinetic energy") {
  std::mt19937_64 rng(29);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 v1 = random_vec(rng, 30), v2 = random_vec(rng, 30), n = random_unit(rng);
    const PairVelocities out = pair_impact(v1, v2, n, 1.0);
    const double ke = kinetic(v1, v2);
    REQUIRE(kinetic(out.first, out.second) == Approx(ke).margin(kRoundoff * (ke + 1)));
    REQUIRE((out.first - out.second).norm() == Approx((v1 - v2).norm()).margin(kRoundoff * 60));
  }
}

TEST_CASE("impact: energy lost in the centre-of-mass frame is (1 - ε²) of the normal relative KE") {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> e(0, 1);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 v1 = random_vec(rng, 30), v2 = random_vec(rng, 30), n = random_unit(rng);
    const double eps = e(rng);
    const PairVelocities out = pair_impact(v1, v2, n, eps);
    const Vec3 cm = 0.5 * (v1 + v2);
    const Vec3 cm_after = 0.5 * (out.first + out.second);
    const double before = kinetic(v1 - cm, v2 - cm);
    const double after = kinetic(out.first - cm_after, out.second - cm_after);
    // Normal relative KE in the CM frame: (1/2) μ w_n² with reduced mass μ = 1/2.
    const double wn = (v1 - v2).dot(n);
    const double normal_ke = 0.25 * wn * wn;
    INFO("eps=" << eps);
    REQUIRE(before - after == Approx((1 - eps * eps) * normal_ke).margin(kRoundoff * (before + 1)));
    // And the CM motion is untouched.
    REQUIRE((cm_after - cm).norm() <= kRoundoff * 60);
  }
}

TEST_CASE("impact: the normal component of a kick is ignored") {
  const Vec3 v1(1, 2, -3), v2(-0.5, 0.25, 4), n = Vec3(1, 1, 1).normalized();
  const PairVelocities plain = pair_impact(v1, v2, n, 0.7);
  const PairVelocities along = pair_impact(v1, v2, n, 0.7, 3.0 * n);
  CHECK((plain.first - along.first).norm() <= kRoundoff * 10);
  CHECK((plain.second - along.second).norm() <= kRoundoff * 10);
}

TEST_CASE("impact: draw_tangential_kick is tangential, isotropic, with variance σ² per component") {
  // Statistical test, seeded. For N samples of a 2D isotropic Gaussian of σ per component:
  //   mean of |k|²      = 2σ²,  standard error 2σ²/√N   (|k|²/σ² is χ² with 2 dof)
  //   mean of (k·e)²    = σ²,   standard error √2 σ²/√N for any unit tangent e
  //   mean of (k·e1)(k·e2) = 0, standard error σ²/√N for orthogonal tangents
  //   mean of k·e       = 0,    standard error σ/√N
  // Bounds at 5 standard errors: a false failure has probability ~6e-7 per check.
  constexpr int kSamples = 40000;
  constexpr double kSigmas = 5.0;
  constexpr double kPerpTol = 8 * kEps;  // k·n is rounding only
  std::mt19937_64 rng(0xC0FFEE);
  const double root_n = std::sqrt(double(kSamples));
  // Normals along the axes, on both sides of the |n_x| = 0.9 switch of the helper axis
  // inside draw_tangential_kick, and random ones.
  const std::vector<Vec3> normals{Vec3(Vec3::UnitX()), Vec3(Vec3::UnitZ()), Vec3(0.9, 0.3, 0.1).normalized(),
                                  Vec3(0.95, -0.3122, 0.0).normalized(), Vec3(0.85, 0.52678, 0.0).normalized(),
                                  random_unit(rng), random_unit(rng)};
  for (const Vec3& normal : normals) {
    const double sigma = 0.37;
    // A tangent basis of our own, independent of the one inside draw_tangential_kick.
    Vec3 e1 = normal.unitOrthogonal();
    Vec3 e2 = normal.cross(e1);
    const Vec3 mix1 = (e1 + e2).normalized(), mix2 = (e1 - e2).normalized();  // rotated by 45°
    double sq = 0, s1 = 0, s2 = 0, sm1 = 0, sm2 = 0, cross = 0, m1 = 0, m2 = 0;
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 k = draw_tangential_kick(normal, sigma, rng);
      REQUIRE(std::abs(k.dot(normal)) <= kPerpTol * (k.norm() + 1e-300));
      const double a = k.dot(e1), b = k.dot(e2);
      sq += k.squaredNorm();
      s1 += a * a;
      s2 += b * b;
      sm1 += std::pow(k.dot(mix1), 2);
      sm2 += std::pow(k.dot(mix2), 2);
      cross += a * b;
      m1 += a;
      m2 += b;
    }
    const double s2sig = sigma * sigma;
    INFO("normal = " << normal.transpose());
    CHECK(std::abs(sq / kSamples - 2 * s2sig) <= kSigmas * 2 * s2sig / root_n);
    for (const double s : {s1, s2, sm1, sm2}) CHECK(std::abs(s / kSamples - s2sig) <= kSigmas * std::sqrt(2.0) * s2sig / root_n);
    CHECK(std::abs(cross / kSamples) <= kSigmas * s2sig / root_n);
    CHECK(std::abs(m1 / kSamples) <= kSigmas * sigma / root_n);
    CHECK(std::abs(m2 / kSamples) <= kSigmas * sigma / root_n);
  }
  // σ = 0: no kick at all.
  CHECK(draw_tangential_kick(Vec3::UnitZ(), 0.0, rng) == Vec3::Zero());
}
