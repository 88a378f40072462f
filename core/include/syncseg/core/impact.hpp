#pragma once
// Impact laws: small pure functions of (state, params), no loops, no I/O.

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(), used by draw_tangential_kick

#include "syncseg/core/random.hpp"

namespace syncseg::core {

/// Bead velocity v after hitting a plate moving at u with restitution ε:
/// the relative velocity reverses and shrinks by ε, v' - u = -ε (v - u).
constexpr double plate_impact_velocity(double v, double u, double eps) noexcept {
  return (1.0 + eps) * u - eps * v;
}

using Vec3 = Eigen::Vector3d;

struct PairVelocities {
  Vec3 first;
  Vec3 second;
};

/// Two equal beads colliding, `normal` the unit vector from the first bead's centre
/// to the second's. The normal relative velocity reverses and shrinks by ε; the
/// tangential relative velocity changes by `tangential_kick` (the roughness model:
/// zero for smooth beads). Momentum is conserved exactly for any kick, because the
/// beads' masses are equal and the kick is shared with opposite signs.
/// The kick's component along the normal is ignored.
inline PairVelocities pair_impact(const Vec3& v1, const Vec3& v2, const Vec3& normal, double eps,
                                  const Vec3& tangential_kick = Vec3::Zero()) noexcept {
  const double approach = (v1 - v2).dot(normal);  // > 0 when the beads approach
  const Vec3 dv_normal = (0.5 * (1.0 + eps) * approach) * normal;
  const Vec3 kick = tangential_kick - tangential_kick.dot(normal) * normal;
  return {v1 - dv_normal - 0.5 * kick, v2 + dv_normal + 0.5 * kick};
}

/// The same collision when a plate holds either bead (it rides the plate): the plate takes
/// the vertical part of that bead's impulse, as a resting contact does, so the bead keeps
/// its vertical velocity (the plate's) and only its horizontal velocity changes.
/// `free1`, `free2`: 1 for a flying bead, 0 for one a plate holds (vertical inverse
/// masses). The kick is shared as in pair_impact(), a plate taking a held bead's vertical
/// part of it; the normal relative velocity the beads then have reverses and shrinks by ε,
/// now against the bead and its plate together (no impulse if the kick left them parting).
/// With both free this is pair_impact(). Horizontal momentum is conserved.
inline PairVelocities pair_impact_held(const Vec3& v1, const Vec3& v2, const Vec3& normal, double eps, double free1,
                                       double free2, const Vec3& tangential_kick = Vec3::Zero()) noexcept {
  const Vec3 w1(1.0, 1.0, free1), w2(1.0, 1.0, free2);
  const Vec3 kick = 0.5 * (tangential_kick - tangential_kick.dot(normal) * normal);
  const Vec3 u1 = v1 - w1.cwiseProduct(kick), u2 = v2 + w2.cwiseProduct(kick);
  const double approach = std::max(0.0, (u1 - u2).dot(normal));
  // Impulse P along the normal: the normal relative velocity changes by P n·(W1 + W2) n.
  const double mobility = normal.dot(w1.cwiseProduct(normal)) + normal.dot(w2.cwiseProduct(normal));
  const Vec3 impulse = ((1.0 + eps) * approach / mobility) * normal;
  return {u1 - w1.cwiseProduct(impulse), u2 + w2.cwiseProduct(impulse)};
}

/// A Gaussian kick to the tangential relative velocity, isotropic in the plane
/// perpendicular to `normal`, standard deviation `sigma` per tangential component (the same
/// kicks from a seed with every standard library: see random.hpp).
template <Uniform64Engine Rng>
Vec3 draw_tangential_kick(const Vec3& normal, double sigma, Rng& rng) {
  if (sigma == 0.0) return Vec3::Zero();
  // An orthonormal pair (t1, t2) spanning the tangent plane.
  const Vec3 helper = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = normal.cross(helper).normalized();
  const Vec3 t2 = normal.cross(t1);
  const auto [a, b] = standard_normal_pair(rng);
  return (sigma * a) * t1 + (sigma * b) * t2;
}

}  // namespace syncseg::core
