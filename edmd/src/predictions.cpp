// Predictions: from a bead's state at now, its next pair collision (straight pairs by
// a quadratic, pairs with a riding bead by conservative stepping), cell crossing and
// plate impact or lift-off; and the scans of the cells around it that find the pairs.
#include <boost/math/tools/toms748_solve.hpp>
#include <limits>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/riding.hpp"
#include "simulation_internal.hpp"

namespace syncseg::edmd {
namespace {

// A riding bead's pair predictions look at most this far ahead (in periods) before a
// Recheck: the conservative stepping below is bounded per prediction.
constexpr double kRidingHorizonPeriods = 0.125;
// Conservative steps per riding-pair prediction before a Recheck takes over.
constexpr int kRidingMaxSteps = 64;
// Nudges (doubling from one ulp of the period) that make a lift-off instant one where the
// plate really lets go, as in core's engine.
constexpr int kMaxLiftoffNudges = 64;

// A touching riding pair counts as moving apart only if f = |Δr|² - 1 grows by more than
// this: the rounding of f for positions up to ~10³ diameters is ~1e-13, and the bounce of a
// pressed pair after a probe collision lifts f by ~1e-10.
constexpr double kApartNoise = 1e-12;

}  // namespace

double Simulation::riding_pair_time(const Bead& a, std::uint32_t i, std::uint32_t j, double& again) const {
  // A riding bead moves with its plate: the separation is not straight. Step with the
  // guaranteed lower bound f(s+δ) >= f + f'δ - Mδ²/2 of f = |Δr|² - 1, M bounding |f''|
  // over the horizon, so no contact is stepped over; refine a sign change with TOMS748.
  // Returns the contact time, or kNever with `again` set to the time at which the caller's
  // Recheck must look again (the horizon, or where the step budget ran out).
  const double t0 = a.t;
  const double horizon = kRidingHorizonPeriods * params_.period();
  again = t0 + horizon;
  auto state = [&](std::uint32_t k, double t, double* r, double* v) {
    Bead q = k == i ? a : beads_[k];
    advance_copy(k, q, t);
    r[0] = q.x, r[1] = q.y, r[2] = q.z;
    v[0] = q.vx, v[1] = q.vy, v[2] = q.vz;
  };
  auto eval = [&](double s, double& f, double& rate, double& dist, double& speed) {
    double ri[3], vi[3], rj[3], vj[3];
    state(i, t0 + s, ri, vi);
    state(j, t0 + s, rj, vj);
    const double d[3] = {minimum_image(rj[0] - ri[0], box_), minimum_image(rj[1] - ri[1], box_), rj[2] - ri[2]};
    const double w[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
    const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    f = d2 - 1.0;
    rate = 2.0 * (d[0] * w[0] + d[1] * w[1] + d[2] * w[2]);
    dist = std::sqrt(d2);
    speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  };
  double f, rate, dist, speed;
  eval(0.0, f, rate, dist, speed);
  const double da = relative_acceleration_bound();
  const double v_max = speed + da * horizon;
  const double r_max = dist + v_max * horizon;
  const double M = 2.0 * (v_max * v_max + r_max * da);
  double s = 0.0;
  // f at which the pair is in contact: 0, or below it for a pair that already overlaps (a
  // pressed pair, by at most kProbeOverlap): such a pair meets again at the depth it has, so
  // that the overlap of a bead bouncing on a riding one cannot grow from bounce to bounce.
  double level = 0.0;
  if (f <= 0.0) {  // touching: collide now only if approaching beyond rounding (kTouchSlop)
    double ri[3], vi[3], rj[3], vj[3];
    state(i, t0, ri, vi);
    state(j, t0, rj, vj);
    const double slop = kTouchSlop * (std::abs(vi[0]) + std::abs(vi[1]) + std::abs(vi[2]) + std::abs(vj[0]) +
                                      std::abs(vj[1]) + std::abs(vj[2]));
    if (rate < -2.0 * slop) return t0;  // rate = 2 dr·dv
    // Touching but not approaching (a bead that collided, then began to ride). The motion
    // is curved, so the pair can come back while still in reach. The bound
    // f(δ) >= f(0) + rate δ - Mδ²/2 peaks at δ = rate / M: if the pair has moved apart
    // there, its return is found exactly, as any pair's.
    const double peak = std::max(rate, 0.0) / M;
    bool apart = false;
    if (peak > 0.0 && peak < horizon) {
      double fp, rp, dp, sp;
      eval(peak, fp, rp, dp, sp);
      if (fp - f > kApartNoise) {
        if (fp <= 0.0) level = f;
        apart = true;
        s = peak, f = fp, rate = rp;
      }
    }
    if (!apart) {
      // Pressed, with no normal speed to speak of: look again later, at the δ where Mδ²/4
      // (the deepest overlap a contact before then can reach) is kProbeOverlap.
      s = std::max(peak, std::sqrt(4.0 * kProbeOverlap / M));
      if (s >= horizon) return kNever;
      eval(s, f, rate, dist, speed);
      if (f <= 0.0) {
        if (rate < 0.0) return t0 + s;  // pressed back together: collide there
        again = t0 + s;                 // still touching, undecided: look again from there
        return kNever;
      }
    }
  }
  for (int step = 0; step < kRidingMaxSteps; ++step) {
    if (f > 0.0) level = 0.0;  // apart: they meet at contact
    const double gap = f - level;
    const double delta = (rate + std::sqrt(std::max(0.0, rate * rate + 2.0 * M * gap))) / M;
    const double s_next = s + std::max(delta, 1e-15 * params_.period());
    if (s_next >= horizon) return kNever;
    double fn, rn, dn, sn;
    eval(s_next, fn, rn, dn, sn);
    if (fn <= level) {
      auto fs = [&](double x) {
        double a1, a2, a3, a4;
        eval(x, a1, a2, a3, a4);
        return a1 - level;
      };
      boost::uintmax_t iters = 100;
      const double tol = 1e-15 * params_.period();
      auto close = [tol](double x, double y) { return std::abs(y - x) <= tol; };
      const auto r = boost::math::tools::toms748_solve(fs, s, s_next, gap, fn - level, close, iters, core::QuietPolicy());
      return t0 + r.second;
    }
    s = s_next;
    f = fn;
    rate = rn;
  }
  again = t0 + s;  // nothing before s: the Recheck predicts again there
  return kNever;
}

void Simulation::earliest_straight(const Bead& a, std::uint32_t self, const std::uint32_t* list, int count,
                                   double& best, std::uint32_t& partner) const noexcept {
  const bool cube = geometry_ == Geometry::PeriodicCube;
  const double speed = std::abs(a.vx) + std::abs(a.vy) + std::abs(a.vz);
  for (int m = 0; m < count; ++m) {
    const std::uint32_t k = list[m];
    if (k == self) continue;
    const double t = straight_pair_time(a, speed, beads_[k], box_, gravity_, cube);
    if (t < best) best = t, partner = k;
  }
}

bool Simulation::gathered_scans() const noexcept {
  return riding_ == 0 && grid_.spilled() <= CellGrid::kMaxSpillFast;
}

void Simulation::predict_both(std::uint32_t i, std::uint32_t j, int* cells, int n_cells,
                              const std::vector<CellGrid::UnionCell>* table) {
  // After a collision both beads need every pair prediction afresh; their neighbourhoods
  // overlap (adjacent cells), so one sweep over the union loads each neighbour once and
  // serves both.
  if (!gathered_scans()) {
    predict_all_of(i);
    predict_all_of(j);
    return;
  }
  const CellGrid& g = grid_;
  const Bead& a = beads_[i];
  const Bead& b = beads_[j];
  Pending& pa = pending_[i];
  Pending& pb = pending_[j];
  double best_a = kNever, best_b = kNever;
  std::uint32_t partner_a = kNoPartner, partner_b = kNoPartner;
  // Gather the neighbours of each bead, copying whole cells (no branch on their counts),
  // then prefetch the records, so that the bead loads are in flight together.
  constexpr std::size_t kRoom = CellGrid::kUnionCells * CellGrid::kSlots + CellGrid::kMaxSpillFast;
  std::uint32_t near_a[kRoom], near_b[kRoom];
  int count_a = 0, count_b = 0;
  for (int k = 0; k < n_cells; ++k) {
    const CellGrid::UnionCell& u = (*table)[std::size_t(k)];
    const int c = cells[k];
    const int m = g.gather(c, near_a + count_a);
    std::memcpy(near_b + count_b, near_a + count_a, sizeof(std::uint32_t) * std::size_t(std::max(m, CellGrid::kSlots)));
    count_a += (u.mask & 1) ? m : 0;
    count_b += (u.mask & 2) ? m : 0;
  }
  for (int m = 0; m < count_a; ++m) __builtin_prefetch(&beads_[near_a[m]]);
  for (int m = 0; m < count_b; ++m) __builtin_prefetch(&beads_[near_b[m]]);
  earliest_straight(a, i, near_a, count_a, best_a, partner_a);
  earliest_straight(b, j, near_b, count_b, best_b, partner_b);
  pa.pair = best_a;
  pa.partner = partner_a;
  if (partner_a != kNoPartner) pa.partner_counter = counter_[partner_a];
  pb.pair = best_b;
  pb.partner = partner_b;
  if (partner_b != kNoPartner) pb.partner_counter = counter_[partner_b];
  predict_cell(i, a, pa);
  predict_wall(i, a, pa);
  schedule(i);
  predict_cell(j, b, pb);
  predict_wall(j, b, pb);
  schedule(j);
}

void Simulation::scan_cell(std::uint32_t i, const Bead& a, int c, Pending& p) const {
  const CellGrid& g = grid_;
  const bool straight = riding_ == 0;  // no bead rides a plate: every pair moves straight
  double best = p.pair;
  std::uint32_t partner = p.partner;
  const double speed_a = std::abs(a.vx) + std::abs(a.vy) + std::abs(a.vz);
  g.for_each_in(c, [&](std::uint32_t j) {
    if (j == i) return;
    double again = kNever;
    const double t = pair_time(i, a, speed_a, j, straight, again);
    if (t == kNever) {  // a riding pair with nothing before `again`: look again then
      if (again < best) {
        best = again;
        partner = kNoPartner;
      }
      return;
    }
    if (t < best) {
      best = t;
      partner = j;
    }
  });
  p.pair = best;
  p.partner = partner;
  if (partner != kNoPartner) p.partner_counter = counter_[partner];
}

void Simulation::scan_cells(std::uint32_t i, const Bead& a, const int* cells, int count, Pending& p) const {
  if (!gathered_scans()) {
    for (int k = 0; k < count; ++k) scan_cell(i, a, cells[k], p);
    return;
  }
  // Gather the neighbours first, copying whole cells (no branch on their counts), then
  // prefetch their records, so that the bead loads are in flight together.
  const CellGrid& g = grid_;
  double best = p.pair;
  std::uint32_t partner = p.partner;
  std::uint32_t who[CellGrid::kMaxNeighbourhood * CellGrid::kSlots + CellGrid::kMaxSpillFast];
  int gathered = 0;
  for (int c = 0; c < count; ++c) g.prefetch(cells[c]);
  for (int c = 0; c < count; ++c) gathered += g.gather(cells[c], who + gathered);
  for (int m = 0; m < gathered; ++m) __builtin_prefetch(&beads_[who[m]]);
  earliest_straight(a, i, who, gathered, best, partner);
  p.pair = best;
  p.partner = partner;
  if (partner != kNoPartner) p.partner_counter = counter_[partner];
}

void Simulation::predict_pairs(std::uint32_t i, const Bead& a, Pending& p) const {
  p.pair = kNever;
  p.partner = kNoPartner;
  int cells[CellGrid::kMaxNeighbourhood];
  const int n = grid_.neighbourhood(i, cells);
  scan_cells(i, a, cells, n, p);
}

void Simulation::predict_cell(std::uint32_t i, const Bead& b, Pending& p) const {
  const double pos[3] = {b.x, b.y, b.z};
  const double vel[3] = {b.vx, b.vy, b.vz};
  const CellGrid::Exit exit = grid_.next_exit(i, b.t, pos, vel);
  p.cell = exit.time;
  if (exit.time < kNever) {  // else the axis and direction stay as they were (they are saved)
    p.axis = exit.axis;
    p.direction = exit.direction;
  }
}

void Simulation::predict_wall(std::uint32_t i, const Bead& b, Pending& p) const {
  p.wall = kNever;
  p.wall_type = EventType::None;
  if (geometry_ != Geometry::Bilayer) return;
  if (motion_[i] == Motion::Flying) {
    const core::Contact c = contact_->first_contact({b.z, b.vz, phase_at(b.t)});
    if (c.status == core::ContactStatus::Exhausted) ++counters_.contact_failures;
    if (c.found()) {
      p.wall = b.t + c.time;
      p.wall_type = c.plate == core::Plate::Bottom ? EventType::Bottom : EventType::Top;
    }
    return;
  }
  const core::Plate plate = motion_[i] == Motion::RidingBottom ? core::Plate::Bottom : core::Plate::Top;
  double ahead = 0.0;
  if (!core::liftoff_advance(plates_, gravity_, plate, phase_at(b.t), ahead)) return;  // rides for ever
  double t = b.t + ahead / omega_;
  double nudge = std::numeric_limits<double>::epsilon() * params_.period();
  for (int k = 0; k < kMaxLiftoffNudges && core::separating_acceleration(plates_, gravity_, plate, phase_at(t)) < 0.0; ++k) {
    t += nudge;
    nudge *= 2.0;
  }
  p.wall = t;
  p.wall_type = EventType::LiftOff;
}


void Simulation::predict_all_of(std::uint32_t i) {
  const Bead& b = beads_[i];  // at now: every caller advanced it
  Pending& p = pending_[i];
  predict_pairs(i, b, p);
  predict_cell(i, b, p);
  predict_wall(i, b, p);
  schedule(i);
}

void Simulation::predict_everything() {
  pending_.assign(beads_.size(), Pending{kNever, kNever, kNever, kNoPartner, 0, 0, 0, EventType::None, 0});
  for (std::uint32_t i = 0; i < beads_.size(); ++i) advance(i, now_);
  for (std::uint32_t i = 0; i < beads_.size(); ++i) predict_all_of(i);
}

}  // namespace syncseg::edmd
