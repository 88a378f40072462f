// Invariants: overlaps, plate penetrations, and a full re-prediction of every pair and
// plate impact compared with the queue's next event.
#include <sstream>

#include "simulation_internal.hpp"

namespace syncseg::edmd {

std::string InvariantReport::report() const {
  std::ostringstream out;
  out << (ok() ? "invariants hold" : "INVARIANTS VIOLATED") << ": " << overlaps << " overlaps (deepest "
      << max_overlap << "), " << outside << " beads beyond a plate (deepest " << max_plate_penetration << "), "
      << missed << " missed events";
  return out.str();
}

InvariantReport Simulation::check_invariants(double tolerance) const {
  InvariantReport r;
  std::vector<BeadView> views;
  views.reserve(beads_.size());
  for (std::uint32_t i = 0; i < beads_.size(); ++i) views.push_back(bead(i));
  for_each_near_pair(views, [&](std::uint32_t, std::uint32_t, double distance) {
    const double overlap = 1.0 - distance;
    r.max_overlap = std::max(r.max_overlap, overlap);
    if (overlap > tolerance) ++r.overlaps;
  });
  for (std::uint32_t i = 0; i < beads_.size(); ++i) {
    if (geometry_ == Geometry::Bilayer) {
      const double phase = phase_at(now_);
      const double below = plates_.contact_height(core::Plate::Bottom, phase) - views[i].z;
      const double above = views[i].z - plates_.contact_height(core::Plate::Top, phase);
      const double worst = std::max(below, above);
      r.max_plate_penetration = std::max(r.max_plate_penetration, worst);
      if (worst > tolerance) ++r.outside;
    }
  }
  // No event missed: a fresh prediction of every pair of neighbours and of every bead's
  // plate impact finds nothing before the queue's next event. (Every pair, not a bead's
  // earliest partner only, so that one excused pair cannot hide another.) Excused: a pressed
  // contact with a riding bead, touching to within the tolerance and approaching no faster
  // than a probe's wait can make it (twice sqrt(2 a kProbeOverlap), a bounding the relative
  // acceleration): it is collided a little late by design, and a prediction started at
  // another instant resolves it at another; its overlap is what is checked.
  const double next = queue_.top_time();
  const double slack = tolerance * rebase_interval_;
  const double probe_speed = 2.0 * std::sqrt(2.0 * relative_acceleration_bound() * kProbeOverlap);
  auto pressed = [&](std::uint32_t i, std::uint32_t j) {
    if (motion_[i] == Motion::Flying && motion_[j] == Motion::Flying) return false;
    const BeadView& u = views[i];
    const BeadView& w = views[j];
    const double dx = minimum_image(w.x - u.x, box_), dy = minimum_image(w.y - u.y, box_), dz = w.z - u.z;
    const double closing = dx * (w.vx - u.vx) + dy * (w.vy - u.vy) + dz * (w.vz - u.vz);
    return std::sqrt(dx * dx + dy * dy + dz * dz) - 1.0 <= tolerance && std::abs(closing) <= probe_speed;
  };
  const CellGrid& g = grid_;
  for (std::uint32_t i = 0; i < beads_.size(); ++i) {
    const Bead b = at_now(i);
    Pending p{kNever, kNever, kNever, kNoPartner, 0, 0, 0, EventType::None, 0};
    predict_wall(i, b, p);
    bool missed = (p.wall_type == EventType::Bottom || p.wall_type == EventType::Top) && p.wall < next - slack;
    const double speed = std::abs(b.vx) + std::abs(b.vy) + std::abs(b.vz);
    int cells[CellGrid::kMaxNeighbourhood];
    const int n = g.neighbourhood(i, cells);
    for (int k = 0; k < n && !missed; ++k)
      g.for_each_in(cells[k], [&](std::uint32_t j) {
        if (j == i) return;
        double again = kNever;
        const double t = pair_time(i, b, speed, j, riding_ == 0, again);
        if (t < next - slack && !pressed(i, j)) missed = true;
      });
    if (missed) ++r.missed;
  }
  return r;
}

}  // namespace syncseg::edmd
