// Events: carrying out the earliest one (a pair collision, a plate impact, a cell
// crossing, a lift-off, or the Recheck / stale pair that only re-predicts), then
// re-predicting only what it changed.
#include <cmath>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/impact.hpp"
#include "syncseg/core/riding.hpp"
#include "simulation_internal.hpp"

namespace syncseg::edmd {
namespace {

// A plate impact sequence whose remaining duration is below this many periods is summed
// into riding (core's chattering criterion).
constexpr double kAccumulationWindow = 1e-7;

// The beads due next whose records process() prefetches (4: the heap root's children;
// measured: 8 is no faster at N = 10^6, and prefetching their cells too is slower).
constexpr std::size_t kPrefetchedNext = 4;

}  // namespace

void Simulation::collide_pair(std::uint32_t i, std::uint32_t j) {
  // The cells the new predictions scan: their slots load while the impact is computed.
  int cells[CellGrid::kUnionCells];
  const std::vector<CellGrid::UnionCell>* table = nullptr;
  int n_cells = 0;
  if (gathered_scans()) n_cells = grid_.pair_union(i, j, cells, table);
  advance(i, now_);
  advance(j, now_);
  Bead& a = beads_[i];
  Bead& b = beads_[j];
  double d[3] = {minimum_image(b.x - a.x, box_), minimum_image(b.y - a.y, box_), b.z - a.z};
  if (geometry_ == Geometry::PeriodicCube) d[2] = minimum_image(d[2], box_);
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const core::Vec3 normal(d[0] / len, d[1] / len, d[2] / len);
  const std::uint8_t si = species_[i], sj = species_[j];
  double eps = pair_eps_[si * n_species_ + sj];
  const bool tc = params_.tc > 0.0 && eps < 1.0 && (now_ - a.last < params_.tc || now_ - b.last < params_.tc);
  if (tc) {
    eps = 1.0;
    ++counters_.tc_pair;
  }
  const core::Vec3 vi(a.vx, a.vy, a.vz), vj(b.vx, b.vy, b.vz);
  const core::Vec3 kick =
      params_.roughness > 0.0 ? core::draw_tangential_kick(normal, params_.roughness, rng_) : core::Vec3::Zero();
  // A riding bead is in resting contact with its plate: the plate takes the vertical part
  // of its impulse and it rides on. (Pushed into the plate as a free bead, then bounced
  // off it, it would hand a bead resting on it nearly all of its own vertical velocity: a
  // restitution near 0 whatever ε, TC included, and the pair would collapse.)
  const bool held_i = motion_[i] != Motion::Flying, held_j = motion_[j] != Motion::Flying;
  const core::PairVelocities out =
      held_i || held_j ? core::pair_impact_held(vi, vj, normal, eps, held_i ? 0.0 : 1.0, held_j ? 0.0 : 1.0, kick)
                       : core::pair_impact(vi, vj, normal, eps, kick);
  a.vx = out.first.x(), a.vy = out.first.y(), a.vz = out.first.z();
  b.vx = out.second.x(), b.vy = out.second.y(), b.vz = out.second.z();
  a.last = b.last = now_;
  if (geometry_ == Geometry::Bilayer) last_plate_[i] = last_plate_[j] = Motion::Flying;
  ++counter_[i];
  ++counter_[j];
  ++counters_.pair;
  if (held_i || held_j) ++counters_.held_pair;
  if (!pair_observers_.empty()) {
    PairCollision pc;
    pc.time = time();
    pc.i = id_[i];
    pc.j = id_[j];
    pc.species_i = si;
    pc.species_j = sj;
    for (int k = 0; k < 3; ++k) {
      pc.normal[k] = normal(k);
      pc.vi_before[k] = vi(k);
      pc.vj_before[k] = vj(k);
      pc.vi_after[k] = out.first(k);
      pc.vj_after[k] = out.second(k);
    }
    pc.restitution = eps;
    pc.tc_acted = tc;
    pc.held = held_i || held_j;
    for (Observer* o : pair_observers_) o->on_pair(pc);
  }
  queue_.prefetch_entry(j);  // j's old key is erased from its bucket after the scan
  predict_both(i, j, cells, n_cells, table);
}

void Simulation::impact_plate(std::uint32_t i, core::Plate plate) {
  advance(i, now_);
  Bead& b = beads_[i];
  const double phase = phase_at(now_);
  const double u = plates_.velocity(phase);
  b.z = plates_.contact_height(plate, phase);
  const double v_before = b.vz;
  const double eps_species = plate_eps_[species_[i]];
  double eps = eps_species;
  const Motion here = plate == core::Plate::Bottom ? Motion::RidingBottom : Motion::RidingTop;
  const Motion across = plate == core::Plate::Bottom ? Motion::RidingTop : Motion::RidingBottom;
  const bool tc = params_.tc > 0.0 && eps < 1.0 && now_ - b.last < params_.tc && last_plate_[i] != across;
  if (tc) {
    eps = 1.0;
    ++counters_.tc_plate;
  }
  last_plate_[i] = here;
  const double approach = std::max(0.0, plate == core::Plate::Bottom ? u - v_before : v_before - u);
  const double leave = eps * approach;
  b.vz = plate == core::Plate::Bottom ? u + leave : u - leave;
  // Riding: an accumulating sequence (core's criterion), or one whose next flight would be
  // shorter than tc, where TC would keep the micro-bounces elastic and endless.
  bool ride = false;
  const double a = core::separating_acceleration(plates_, gravity_, plate, phase);
  if (a < 0.0) {
    const double next_flight = 2.0 * eps_species * approach / -a;
    const double remaining = core::accumulation_time(eps_species * approach, a, eps_species);
    ride = next_flight <= params_.tc || remaining <= kAccumulationWindow * params_.period();
  }
  if (ride) {
    motion_[i] = here;
    ++riding_;
    b.vz = u;
    ++counters_.ride_starts;
  }
  b.last = now_;
  ++counter_[i];
  if (plate == core::Plate::Bottom) ++counters_.bottom;
  else ++counters_.top;
  if (!plate_observers_.empty()) {
    PlateImpact pi;
    pi.time = time();
    pi.phase = std::fmod(phase, core::kTwoPi);
    pi.i = id_[i];
    pi.species = species_[i];
    pi.plate = plate;
    pi.v_before = v_before;
    pi.v_after = b.vz;
    pi.plate_velocity = u;
    pi.tc_acted = tc;
    pi.starts_riding = ride;
    for (Observer* o : plate_observers_) o->on_plate(pi);
  }
  predict_all_of(i);
}

void Simulation::cross_cell(std::uint32_t i) {
  advance(i, now_);
  CellGrid& g = grid_;
  Pending& p = pending_[i];
  const int axis = p.axis, dir = p.direction;
  // The layer of cells that becomes adjacent, beyond the entered cell: its slots load
  // while the bead moves between the cells' lists.
  int entered[3] = {g.coord(i, 0), g.coord(i, 1), g.coord(i, 2)};
  entered[axis] = g.wrap(entered[axis] + dir);
  entered[axis] = g.wrap(entered[axis] + dir);  // one further: the new layer's coordinate
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : (g.dims() == 3 ? 2 : -1);
  int layer[9];
  int n = 0;
  for (int du = -1; du <= 1; ++du) {
    for (int dv = (v < 0 ? 0 : -1); dv <= (v < 0 ? 0 : 1); ++dv) {
      int q[3] = {entered[0], entered[1], entered[2]};
      q[u] = g.wrap(q[u] + du);
      if (v >= 0) q[v] = g.wrap(q[v] + dv);
      layer[n] = g.index(q[0], q[1], g.dims() == 3 ? q[2] : 0);
      g.prefetch(layer[n++]);
    }
  }
  g.remove(i);
  const int wrapped = g.step(i, axis, dir);
  Bead& b = beads_[i];
  double* pos = axis == 0 ? &b.x : (axis == 1 ? &b.y : &b.z);
  if (wrapped < 0) *pos -= box_;
  else if (wrapped > 0) *pos += box_;
  if (!g.insert(i)) ++counters_.crowded;
  ++counters_.cell;
  // The trajectory is unchanged: the plate prediction stands, and so does the pair one if
  // its partner has not changed course; only the newly adjacent layer of cells is new.
  const bool pair_valid = p.partner != kNoPartner && counter_[p.partner] == p.partner_counter;
  if (!pair_valid) predict_pairs(i, b, p);
  else scan_cells(i, b, layer, n, p);
  predict_cell(i, b, p);
  schedule(i);
}

void Simulation::lift_off(std::uint32_t i) {
  advance(i, now_);
  const core::Plate plate = motion_[i] == Motion::RidingBottom ? core::Plate::Bottom : core::Plate::Top;
  if (core::separating_acceleration(plates_, gravity_, plate, phase_at(now_)) < 0.0) {
    // A rebase between the prediction and now shifted the lift-off instant by -T, which
    // rounds: it can land an ulp before the plate lets go. Flying from there would be a
    // zero-speed impact at once (a phantom impact, and a new ride). Keep riding and
    // predict the lift-off again on this clock; the trajectory is unchanged.
    ++counters_.recheck;
    predict_wall(i, beads_[i], pending_[i]);
    schedule(i);
    return;
  }
  motion_[i] = Motion::Flying;
  --riding_;
  ++counter_[i];
  ++counters_.liftoff;
  predict_all_of(i);
}

void Simulation::prefetch_bead(std::uint32_t i) const noexcept {
  __builtin_prefetch(&beads_[i]);
  __builtin_prefetch(&pending_[i]);
  __builtin_prefetch(&counter_[i]);
  grid_.prefetch_coord(i);
  __builtin_prefetch(&species_[i]);
  __builtin_prefetch(&motion_[i]);
  queue_.prefetch(i);
}

void Simulation::process(std::uint32_t i) {
  // At N >~ 10^5 each of a bead's arrays misses the cache: ask for all of them at once, and
  // for the partner's as soon as it is known, instead of one after another as they are used;
  // and for those of the beads due next (the root's children in the queue's heap: one of
  // them is next unless this event schedules an earlier one), whose events then start warm.
  prefetch_bead(i);
  std::uint32_t next[kPrefetchedNext];
  const std::size_t n_next = queue_.upcoming(next, kPrefetchedNext);
  for (std::size_t k = 0; k < n_next; ++k) prefetch_bead(next[k]);
  const double t = queue_.top_time();
  now_ = std::max(now_, t);  // time never runs backwards
  Pending& p = pending_[i];
  if (p.pair <= t) {
    if (p.partner == kNoPartner) {  // a riding horizon ends
      ++counters_.recheck;
      predict_pairs(i, at_now(i), p);
      schedule(i);
      return;
    }
    prefetch_bead(p.partner);
    if (counter_[p.partner] != p.partner_counter) {
      ++counters_.stale;
      predict_pairs(i, at_now(i), p);
      schedule(i);
      return;
    }
    collide_pair(i, p.partner);
    return;
  }
  if (p.wall <= t) {
    if (p.wall_type == EventType::LiftOff) lift_off(i);
    else impact_plate(i, p.wall_type == EventType::Bottom ? core::Plate::Bottom : core::Plate::Top);
    return;
  }
  cross_cell(i);
}

}  // namespace syncseg::edmd
