// Regression: impact.hpp included only <Eigen/Core>, but draw_tangential_kick() uses
// Vector3d::cross() from <Eigen/Geometry>: any program calling it failed to link
// (undefined reference to MatrixBase::cross). Fix: impact.hpp includes <Eigen/Geometry>.
// This file deliberately includes nothing else from Eigen.
#include "syncseg/core/impact.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

TEST_CASE("regression: draw_tangential_kick compiles and links from impact.hpp alone") {
  std::mt19937_64 rng(1);
  const syncseg::core::Vec3 n(0.0, 0.0, 1.0);
  const syncseg::core::Vec3 k = syncseg::core::draw_tangential_kick(n, 1.0, rng);
  constexpr double kPerp = 1e-15;  // k·n is rounding only
  CHECK(std::abs(k.dot(n)) <= kPerp * (k.norm() + 1.0));
  CHECK(k.norm() > 0.0);
}
