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

// The i-th random collision of a property test: velocities, normal, ε (1 every tenth
// case), a tangential kick every other case.
struct RandomCase {
  Vec3 v1, v2, n, kick;
  double eps;
};
RandomCase random_case(std::mt19937_64& rng, int i) {
  std::uniform_real_distribution<double> e(0, 1);
  RandomCase c;
  c.v1 = random_vec(rng, 30), c.v2 = random_vec(rng, 30), c.n = random_unit(rng);
  c.eps = i % 10 == 0 ? 1.0 : e(rng);
  c.kick = (i % 2) ? random_vec(rng, 5) : Vec3::Zero();
  return c;
}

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
  for (int i = 0; i < 20000; ++i) {
    const auto [v1, v2, n, kick, eps] = random_case(rng, i);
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

TEST_CASE("impact: a held bead (riding a plate) keeps its vertical velocity, the pair obeys the restitution law") {
  // The plate takes the vertical part of a held bead's impulse: horizontal momentum is
  // conserved, the held bead's vz is untouched, and the normal relative velocity still
  // reverses and shrinks by ε (the impulse is larger, the held bead being stiffer).
  std::mt19937_64 rng(31);
  for (int i = 0; i < 20000; ++i) {
    auto [v1, v2, n, kick, eps] = random_case(rng, i);
    if ((v1 - v2).dot(n) < 0.0) n = -n;  // collisions happen to approaching beads
    const double free1 = (i % 3 == 0) ? 1.0 : 0.0, free2 = (i % 3 == 1) ? 1.0 : 0.0;  // one or both held
    const PairVelocities out = pair_impact_held(v1, v2, n, eps, free1, free2, kick);
    const double scale = v1.norm() + v2.norm() + kick.norm();
    INFO("case " << i << " eps=" << eps << " free " << free1 << free2);
    const Vec3 dp = out.first + out.second - v1 - v2;
    REQUIRE(std::hypot(dp.x(), dp.y()) <= kRoundoff * scale);
    if (free1 == 0.0) REQUIRE(out.first.z() == v1.z());
    if (free2 == 0.0) REQUIRE(out.second.z() == v2.z());
    const double wn_after = (out.first - out.second).dot(n);
    REQUIRE(wn_after <= kRoundoff * scale);  // never left approaching, kick or not
    if (kick.isZero()) {
      // The law against the velocities before. (With a kick a held bead cannot take its
      // share's vertical part, which moves the approach the law applies to.)
      const double wn = (v1 - v2).dot(n);
      REQUIRE(wn_after == Approx(-eps * wn).margin(kRoundoff * scale));
    }
  }
}

TEST_CASE("impact: pair_impact_held with both beads free is pair_impact") {
  std::mt19937_64 rng(37);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v1 = random_vec(rng, 30), v2 = random_vec(rng, 30), kick = random_vec(rng, 5);
    Vec3 n = random_unit(rng);
    if ((v1 - v2).dot(n) < 0.0) n = -n;  // approaching (pair_impact_held pushes only)
    const PairVelocities a = pair_impact(v1, v2, n, 0.6, kick), b = pair_impact_held(v1, v2, n, 0.6, 1.0, 1.0, kick);
    REQUIRE((a.first - b.first).norm() <= kRoundoff * 60);
    REQUIRE((a.second - b.second).norm() <= kRoundoff * 60);
  }
}

TEST_CASE("impact: a bead falling onto a held one, known answer, elastic in the plate's frame") {
  // Bead 1 falls at 1 onto bead 2 held on a plate at rest, the line of centres at
  // 53.13° below the horizontal: n = (0.6, 0, -0.8). Approach 0.8; the mobility is
  // 1 + 0.6² = 1.36; ε = 1: impulse 1.6 / 1.36 = 20/17 along n.
  const Vec3 n(0.6, 0.0, -0.8);
  const PairVelocities out = pair_impact_held(Vec3(0, 0, -1), Vec3::Zero(), n, 1.0, 1.0, 0.0);
  const double p = 20.0 / 17.0;
  CHECK((out.first - Vec3(-0.6 * p, 0.0, -1.0 + 0.8 * p)).norm() <= kRoundoff);
  CHECK((out.second - Vec3(0.6 * p, 0.0, 0.0)).norm() <= kRoundoff);
  CHECK(kinetic(out.first, out.second) == Approx(0.5).epsilon(kRoundoff));
  // Any vertical plate velocity u: elastic in the frame moving with the plate.
  std::mt19937_64 rng(41);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v1 = random_vec(rng, 30);
    Vec3 n2 = random_unit(rng);
    const double u = std::uniform_real_distribution<double>(-5, 5)(rng);
    const Vec3 v2 = Vec3(random_vec(rng, 30).x(), random_vec(rng, 30).y(), u);
    if ((v1 - v2).dot(n2) < 0.0) n2 = -n2;
    const PairVelocities o = pair_impact_held(v1, v2, n2, 1.0, 1.0, 0.0);
    const Vec3 lift(0, 0, u);
    const double before = kinetic(v1 - lift, v2 - lift), after = kinetic(o.first - lift, o.second - lift);
    REQUIRE(after == Approx(before).margin(kRoundoff * (before + 1)));
  }
}
