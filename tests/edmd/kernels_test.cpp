// The pure kernels: pair collision time, cell exit time, minimum image. Known answers,
// and a randomised comparison of the collision time with an independent long-double
// evaluation of the textbook root.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "syncseg/edmd/kernels.hpp"

using namespace syncseg::edmd;

namespace {
constexpr double kRound = std::numeric_limits<double>::epsilon();
// The contact time from the cancellation-free root vs the long-double textbook one: both
// are a few roundings of O(1) terms, but the root is ill-conditioned near grazing (disc
// -> 0): its error grows like ε/sqrt(disc/b²), so compare relative to that.
constexpr double kRootUlps = 64.0;
}  // namespace

TEST_CASE("kernels: head-on collision of unit spheres", "[kernels]") {
  // Centres 3 apart closing at 2: they touch when 1 apart, after 1.
  CHECK(pair_collision_time(3, 0, 0, -2, 0, 0) == 1.0);
  CHECK(pair_collision_time(0, -3, 0, 0, 2, 0) == 1.0);
  CHECK(pair_collision_time(0, 0, 5, 0, 0, -1) == 4.0);
}

TEST_CASE("kernels: oblique collision at a known impact parameter", "[kernels]") {
  // Relative motion along -x with impact parameter b = 0.6: contact at x = 0.8, so from
  // x = 2.8 at speed 1 the time is 2.
  CHECK(pair_collision_time(2.8, 0.6, 0, -1, 0, 0) == Approx(2.0).epsilon(4 * kRound));
  CHECK(pair_collision_time(2.8, 0.0, 0.6, -1, 0, 0) == Approx(2.0).epsilon(4 * kRound));
}

TEST_CASE("kernels: receding, resting and missing pairs never collide", "[kernels]") {
  CHECK(pair_collision_time(3, 0, 0, 1, 0, 0) == kNever);         // receding
  CHECK(pair_collision_time(3, 0, 0, 0, 0, 0) == kNever);         // at rest
  CHECK(pair_collision_time(3, 0, 0, 0, 1, 0) == kNever);         // moving sideways: b = 0
  CHECK(pair_collision_time(3, 1.0001, 0, -1, 0, 0) == kNever);  // passes just outside
  CHECK(pair_collision_time(3, 0.9999, 0, -1, 0, 0) < kNever);   // and just inside
  CHECK(pair_collision_time(0.5, 0, 0, 1, 0, 0) == kNever);       // overlapping but receding
}

TEST_CASE("kernels: touching or overlapping and approaching collide at once", "[kernels]") {
  CHECK(pair_collision_time(1, 0, 0, -1, 0, 0) == 0.0);
  CHECK(pair_collision_time(0.9, 0, 0, -1e-3, 0, 0) == 0.0);
  CHECK(pair_collision_time(0, 0.99, 0, 0.1, -1, 0) == 0.0);
}

TEST_CASE("kernels: a touching pair approaching within the slop is left alone", "[kernels]") {
  // Just after an ε = 0 collision: touching, normal speed zero but for rounding.
  const double slop = 1e-12 * 60.0;
  CHECK(pair_collision_time(1.0, 0, 0, -1e-14, 5.0, 0, slop) == kNever);
  CHECK(pair_collision_time(0.999999999, 0, 0, -1e-14, 5.0, 0, slop) == kNever);
  // A genuine approach still collides at once, whatever the slop...
  CHECK(pair_collision_time(1.0, 0, 0, -1e-3, 5.0, 0, slop) == 0.0);
  // ...and a separated pair is not affected by it at all.
  CHECK(pair_collision_time(3, 0, 0, -2, 0, 0, slop) == 1.0);
  CHECK(pair_collision_time(1.0, 0, 0, -1e-14, 5.0, 0) == 0.0);  // no slop: as before
}

TEST_CASE("kernels: nearly touching fast pairs: the root adds no cancellation", "[kernels]") {
  // c = |dr|² - 1 tiny and speeds large. The time is c/(2|b|) to first order; its only
  // error is the rounding of c itself (ulp(1)/c relative), none from the root.
  for (const double gap : {1e-6, 1e-9, 1e-11}) {
    const double dx = 1.0 + gap;
    const double t = pair_collision_time(dx, 0, 0, -100.0, 0, 0);
    const double exact = (dx - 1.0) / 100.0;  // dx - 1 is exact (Sterbenz)
    const double c_rounding = 2.0 * kRound / (2.0 * gap);
    INFO("gap " << gap);
    CHECK(t > 0.0);
    CHECK(t == Approx(exact).epsilon(2.0 * c_rounding + 1e-15));
  }
}

TEST_CASE("kernels: random pairs against a long-double root and the closest approach", "[kernels]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), vel(-5.0, 5.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 200000; ++k) {
    const double dx = pos(rng), dy = pos(rng), dz = pos(rng);
    const double vx = vel(rng), vy = vel(rng), vz = vel(rng);
    const long double b = (long double)dx * vx + (long double)dy * vy + (long double)dz * vz;
    const long double c = (long double)dx * dx + (long double)dy * dy + (long double)dz * dz - 1.0L;
    const long double v2 = (long double)vx * vx + (long double)vy * vy + (long double)vz * vz;
    if (c <= 0.0L) continue;  // covered above
    const long double disc = b * b - v2 * c;
    const double t = pair_collision_time(dx, dy, dz, vx, vy, vz);
    INFO("dr = (" << dx << ", " << dy << ", " << dz << "), dv = (" << vx << ", " << vy << ", " << vz << ")");
    if (b >= 0.0L || disc < 0.0L) {
      // Closest approach (if any, ahead) stays at or beyond contact: no collision.
      if (t != kNever) {
        // Only a grazing pair at the edge of rounding may go either way.
        CHECK(std::abs(double(disc)) <= 16 * kRound * double(b * b + v2 * c));
      }
      ++misses;
      continue;
    }
    REQUIRE(t < kNever);
    const long double root = (-b - std::sqrt(disc)) / v2;
    // Error sources: the root's conditioning near grazing, and the rounding of c itself
    // (~ε|dr|², which moves t by δc / (-b + sqrt(disc))).
    const double cond = std::sqrt(double(b * b) / std::max(double(disc), 1e-300));
    const double from_c = (1.0 + double(c)) / double(-b + std::sqrt(disc));
    CHECK(std::abs(t - double(root)) <= kRootUlps * kRound * (cond * double(root) + from_c));
    ++hits;
  }
  CHECK(hits > 5000);
  CHECK(misses > 10000);
}

TEST_CASE("kernels: cell exit time", "[kernels]") {
  CHECK(cell_exit_time(0.25, 2.0, 0.0, 1.0) == 0.375);
  CHECK(cell_exit_time(0.25, -0.5, 0.0, 1.0) == 0.5);
  CHECK(cell_exit_time(0.25, 0.0, 0.0, 1.0) == kNever);
  // A coordinate that rounding left just outside its cell leaves at once, never in the past.
  CHECK(cell_exit_time(1.0 + 1e-15, 1.0, 0.0, 1.0) == 0.0);
  CHECK(cell_exit_time(-1e-15, -1.0, 0.0, 1.0) == 0.0);
}

TEST_CASE("kernels: minimum image", "[kernels]") {
  const double L = 10.0;
  CHECK(minimum_image(6.0, L) == -4.0);
  CHECK(minimum_image(-6.0, L) == 4.0);
  CHECK(minimum_image(4.0, L) == 4.0);
  CHECK(minimum_image(-4.0, L) == -4.0);
  CHECK(minimum_image(0.0, L) == 0.0);
  CHECK(std::abs(minimum_image(5.0, L)) == 5.0);  // half a box: either image
  CHECK(minimum_image(9.5, L) == -0.5);
}
