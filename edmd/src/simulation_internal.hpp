#pragma once
// What the files of Simulation share (private: not installed): the contact tolerances,
// and the members the hot path of several files calls, defined inline so that they
// compile into each caller as they did when the simulator was one file.

#include <algorithm>
#include <cmath>
#include <vector>

#include "syncseg/edmd/kernels.hpp"
#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

// A touching pair collides at once only if it approaches faster than this fraction of the
// sum of the two beads' speeds (|vx| + |vy| + |vz| each). A collision leaves its pair with
// a normal speed that is exact but for the rounding of the new velocities (a few ulps of
// them, ~1e-15 of the speeds); a genuine approach of touching beads (three at once) is
// O(1) of them. Ignoring an approach below the slop lets an overlap grow at most at that
// speed until either bead's next event: ~1e-12 x 100 x T, far below any tolerance.
inline constexpr double kTouchSlop = 1e-12;
// A touching riding pair that does not approach is looked at again a little later, when
// it may have come back into contact by at most this much (diameters): 10x below
// check_invariants()' default tolerance. (The later, the fewer events a bead pushed along
// by a riding one costs: each look may find it pressed back and collide it.)
inline constexpr double kProbeOverlap = 1e-10;

inline void Simulation::advance(std::uint32_t i, double t) noexcept { advance_copy(i, beads_[i], t); }

inline void Simulation::advance_copy(std::uint32_t i, Bead& b, double t) const noexcept {
  const double dt = t - b.t;
  b.x += b.vx * dt;
  b.y += b.vy * dt;
  if (motion_[i] == Motion::Flying) {
    b.z += (b.vz - 0.5 * gravity_ * dt) * dt;
    b.vz -= gravity_ * dt;
  } else {
    const core::Plate p = motion_[i] == Motion::RidingBottom ? core::Plate::Bottom : core::Plate::Top;
    b.z = plates_.contact_height(p, phase_at(t));
    b.vz = plates_.velocity(phase_at(t));
  }
  b.t = t;
}

inline Bead Simulation::at_now(std::uint32_t i) const noexcept {
  Bead b = beads_[i];
  advance_copy(i, b, now_);
  return b;
}

// Contact time (rebased clock) of two flying beads, b brought to a's time: their relative
// motion is straight. `slop` guards touching pairs that approach only by rounding.
inline double straight_pair_time(const Bead& a, double speed_a, const Bead& b, double L, double gravity,
                                        bool cube) noexcept {
  const double dt = a.t - b.t;
  const double dx = minimum_image(b.x + b.vx * dt - a.x, L);
  const double dy = minimum_image(b.y + b.vy * dt - a.y, L);
  const double bz = b.z + (b.vz - 0.5 * gravity * dt) * dt;
  const double dz = cube ? minimum_image(bz - a.z, L) : bz - a.z;
  const double bvz = b.vz - gravity * dt;
  const double slop = kTouchSlop * (speed_a + std::abs(b.vx) + std::abs(b.vy) + std::abs(bvz));
  return a.t + pair_collision_time(dx, dy, dz, b.vx - a.vx, b.vy - a.vy, bvz - a.vz, slop);
}

inline double Simulation::pair_time(std::uint32_t i, const Bead& a, double speed_a, std::uint32_t j,
                                    bool straight, double& again) const {
  const bool cube = geometry_ == Geometry::PeriodicCube;
  if (straight || (motion_[i] == Motion::Flying && motion_[j] == Motion::Flying)) {
    // Straight relative motion: bring j to i's time (now) and solve the quadratic.
    return straight_pair_time(a, speed_a, beads_[j], box_, gravity_, cube);
  }
  if (motion_[i] != Motion::Flying && motion_[j] != Motion::Flying) {
    // Both ride (the plates move together): straight too, at a constant height difference.
    Bead b = beads_[j];
    advance_copy(j, b, a.t);
    return straight_pair_time(a, speed_a, b, box_, 0.0, cube);
  }
  return riding_pair_time(a, i, j, again);
}

inline void Simulation::schedule(std::uint32_t i) noexcept {
  const Pending& p = pending_[i];
  queue_.set(i, std::min({p.pair, p.cell, p.wall}));
}

// f(i, j, distance) for every pair i < j in neighbouring cells (views: the beads at now).
template <class F>
void Simulation::for_each_near_pair(const std::vector<BeadView>& views, F&& f) const {
  const CellGrid& g = grid_;
  const int zr = g.dims() == 3 ? 1 : 0;
  for (std::uint32_t i = 0; i < views.size(); ++i) {
    const int cx = g.coord(i, 0), cy = g.coord(i, 1), cz = g.coord(i, 2);
    for (int oz = -zr; oz <= zr; ++oz)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          const int c = g.index(g.wrap(cx + ox), g.wrap(cy + oy), g.dims() == 3 ? g.wrap(cz + oz) : 0);
          g.for_each_in(c, [&](std::uint32_t j) {
            if (j <= i) return;
            const BeadView& a = views[i];
            const BeadView& b = views[j];
            const double dx = minimum_image(b.x - a.x, box_), dy = minimum_image(b.y - a.y, box_);
            const double dz = geometry_ == Geometry::PeriodicCube ? minimum_image(b.z - a.z, box_) : b.z - a.z;
            f(i, j, std::sqrt(dx * dx + dy * dy + dz * dz));
          });
        }
  }
}

}  // namespace syncseg::edmd
