#include "syncseg/edmd/simulation.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <istream>
#include <numbers>
#include <numeric>
#include <ostream>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "syncseg/core/impact.hpp"
#include "syncseg/core/riding.hpp"
#include "syncseg/edmd/kernels.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A riding bead's pair predictions look at most this far ahead (in periods) before a
// Recheck: the conservative stepping below is bounded per prediction.
constexpr double kRidingHorizonPeriods = 0.125;
// Conservative steps per riding-pair prediction before a Recheck takes over.
constexpr int kRidingMaxSteps = 64;
// Nudges (doubling from one ulp of the period) that make a lift-off instant one where the
// plate really lets go, as in core's engine.
constexpr int kMaxLiftoffNudges = 64;
// A plate impact sequence whose remaining duration is below this many periods is summed
// into riding (core's chattering criterion).
constexpr double kAccumulationWindow = 1e-7;

// A touching pair collides at once only if it approaches faster than this fraction of the
// sum of the two beads' speeds (|vx| + |vy| + |vz| each). A collision leaves its pair with
// a normal speed that is exact but for the rounding of the new velocities (a few ulps of
// them, ~1e-15 of the speeds); a genuine approach of touching beads (three at once) is
// O(1) of them. Ignoring an approach below the slop lets an overlap grow at most at that
// speed until either bead's next event: ~1e-12 x 100 x T, far below any tolerance.
constexpr double kTouchSlop = 1e-12;
// A touching riding pair that does not approach is looked at again a little later, when
// it may have come back into contact by at most this much (diameters): 10x below
// check_invariants()' default tolerance. (The later, the fewer events a bead pushed along
// by a riding one costs: each look may find it pressed back and collide it.)
constexpr double kProbeOverlap = 1e-10;
// A touching riding pair counts as moving apart only if f = |Δr|² - 1 grows by more than
// this: the rounding of f for positions up to ~10³ diameters is ~1e-13, and the bounce of a
// pressed pair after a probe collision lifts f by ~1e-10.
constexpr double kApartNoise = 1e-12;

// Beads are re-sorted into cell order every this many rebases (periods of the bilayer,
// time units of the cube): they move a few cells in that time.
constexpr std::int64_t kReorderRebases = 32;

// The beads due next whose records process() prefetches (4: the heap root's children;
// measured: 8 is no faster at N = 10^6, and prefetching their cells too is slower).
constexpr std::size_t kPrefetchedNext = 4;

constexpr std::uint32_t kCheckpointMagic = 0x53594e43;  // "SYNC"
constexpr std::uint32_t kCheckpointVersion = 6;  // 2: the parameters' fingerprint; 3: cell slots;
                                                 // 4: riding beads held in pair collisions (new dynamics);
                                                 // 5: held collisions counted; 6: no TC across the gap

using QuietPolicy = boost::math::policies::policy<
    boost::math::policies::evaluation_error<boost::math::policies::ignore_error>,
    boost::math::policies::domain_error<boost::math::policies::ignore_error>>;

}  // namespace

std::string InvariantReport::report() const {
  std::ostringstream out;
  out << (ok() ? "invariants hold" : "INVARIANTS VIOLATED") << ": " << overlaps << " overlaps (deepest "
      << max_overlap << "), " << outside << " beads beyond a plate (deepest " << max_plate_penetration << "), "
      << missed << " missed events";
  return out.str();
}

Simulation::Simulation(const SystemParams& params) : params_(params), geometry_(params.geometry), box_(params.box) {
  set_up();
  place_beads();
  build_cells();
  start_queue();
}

Simulation::Simulation(const SystemParams& params, const std::vector<InitialBead>& beads)
    : params_(params), geometry_(params.geometry), box_(params.box) {
  set_up();
  adopt(beads);
  build_cells();
  std::vector<BeadView> views;
  for (std::uint32_t i = 0; i < beads_.size(); ++i) views.push_back(bead(i));
  for_each_near_pair(views, [](std::uint32_t i, std::uint32_t j, double distance) {
    if (distance < 1.0)
      throw std::invalid_argument("initial bead " + std::to_string(i) + ": overlaps bead " + std::to_string(j) +
                                  " (centres " + std::to_string(distance) + " apart, less than a diameter)");
  });
  start_queue();
}

void Simulation::set_up() {
  params_.validate();
  gravity_ = geometry_ == Geometry::Bilayer ? params_.gravity : 0.0;
  if (geometry_ == Geometry::Bilayer) {
    core::BeadPlateParams bp;
    bp.drive = params_.drive;
    bp.room = params_.room;
    bp.gravity = params_.gravity;
    bp.restitution = 0.5;  // unused by the contact solver
    contact_ = std::make_unique<core::ContactSolver>(bp);
    plates_ = core::PlateMotion::of(bp);
    omega_ = params_.drive.omega();
    rebase_interval_ = params_.drive.period();
  } else {
    rebase_interval_ = 1.0;
  }
  n_species_ = params_.restitution.size();
  plate_eps_ = params_.restitution.plate;
  pair_eps_.resize(n_species_ * n_species_);
  for (std::size_t a = 0; a < n_species_; ++a)
    for (std::size_t b = 0; b < n_species_; ++b) pair_eps_[a * n_species_ + b] = params_.restitution.pair[a][b];
  rng_.seed(params_.seed);
}

void Simulation::start_queue() {
  queue_.reset(beads_.size());
  pending_.resize(beads_.size());
  reorder();
}

void Simulation::adopt(const std::vector<InitialBead>& given) {
  auto refuse = [](std::size_t i, const std::string& why) {
    throw std::invalid_argument("initial bead " + std::to_string(i) + ": " + why);
  };
  if (std::int64_t(given.size()) != params_.total())
    throw std::invalid_argument("initial configuration: " + std::to_string(given.size()) + " beads, the parameters say " +
                                std::to_string(params_.total()));
  std::vector<std::int64_t> per_species(n_species_, 0);
  const std::size_t n = given.size();
  beads_.assign(n, Bead{});
  counter_.assign(n, 0);
  motion_.assign(n, Motion::Flying);
  last_plate_.assign(n, Motion::Flying);
  id_.resize(n);
  std::iota(id_.begin(), id_.end(), 0u);
  species_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const InitialBead& g = given[i];
    for (const double v : {g.x, g.y, g.z, g.vx, g.vy, g.vz})
      if (!std::isfinite(v)) refuse(i, "a position or velocity is not finite");
    if (g.species >= n_species_) refuse(i, "species " + std::to_string(g.species) + " of " + std::to_string(n_species_));
    ++per_species[g.species];
    Bead& b = beads_[i];
    b.x = g.x - box_ * std::floor(g.x / box_);
    b.y = g.y - box_ * std::floor(g.y / box_);
    b.z = geometry_ == Geometry::PeriodicCube ? g.z - box_ * std::floor(g.z / box_) : g.z;
    if (geometry_ == Geometry::Bilayer && !(g.z >= 0.0 && g.z <= params_.room))
      refuse(i, "z = " + std::to_string(g.z) + " is not between the plates, [0, H = " + std::to_string(params_.room) + "]");
    b.vx = g.vx, b.vy = g.vy, b.vz = g.vz;
    species_[i] = g.species;
  }
  for (std::size_t s = 0; s < n_species_; ++s)
    if (per_species[s] != params_.counts[s])
      throw std::invalid_argument("initial configuration: " + std::to_string(per_species[s]) + " beads of species " +
                                  params_.restitution.species[s] + ", the parameters say " +
                                  std::to_string(params_.counts[s]));
}

Simulation::~Simulation() = default;

void Simulation::add_observer(Observer* observer) {
  observers_.push_back(observer);
  if (observer->wants_pairs()) pair_observers_.push_back(observer);
  if (observer->wants_plates()) plate_observers_.push_back(observer);
}

void Simulation::place_beads() {
  const std::int64_t n = params_.total();
  beads_.assign(std::size_t(n), Bead{});
  counter_.assign(std::size_t(n), 0);
  motion_.assign(std::size_t(n), Motion::Flying);
  last_plate_.assign(std::size_t(n), Motion::Flying);
  id_.resize(std::size_t(n));
  std::iota(id_.begin(), id_.end(), 0u);
  // Species labels in random order: a well-mixed start.
  species_.clear();
  for (std::size_t s = 0; s < params_.counts.size(); ++s)
    species_.insert(species_.end(), std::size_t(params_.counts[s]), std::uint8_t(s));
  std::shuffle(species_.begin(), species_.end(), rng_);

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int dims = geometry_ == Geometry::Bilayer ? 2 : 3;
  // A simple lattice with spacing a >= 1 and each bead jittered within (a - 1)/2: no
  // overlaps whatever the jitter. (Random sequential addition jams near area fraction
  // 0.55, below the paper's 0.68.)
  const int per_axis = int(std::ceil(std::pow(double(n), 1.0 / dims) - 1e-9));
  const double spacing = box_ / per_axis;
  if (spacing < 1.0)
    throw core::ParameterError("beads", double(n), "few enough for a lattice of spacing >= 1 in the box");
  std::vector<std::int64_t> sites(std::size_t(std::pow(per_axis, dims)));
  std::iota(sites.begin(), sites.end(), 0);
  std::shuffle(sites.begin(), sites.end(), rng_);
  const double slack = 0.5 * (spacing - 1.0);
  for (std::size_t i = 0; i < beads_.size(); ++i) {
    const std::int64_t s = sites[i];
    const int ix = int(s % per_axis), iy = int((s / per_axis) % per_axis), iz = int(s / per_axis / per_axis);
    Bead& b = beads_[i];
    b.x = (ix + 0.5) * spacing + slack * (2.0 * unit(rng_) - 1.0);
    b.y = (iy + 0.5) * spacing + slack * (2.0 * unit(rng_) - 1.0);
    if (dims == 3) {
      b.z = (iz + 0.5) * spacing + slack * (2.0 * unit(rng_) - 1.0);
    } else {
      // Anywhere between the plates (at t = 0 they are at their mid stroke), off the plates.
      const double margin = 1e-6 * params_.room;
      b.z = margin + (params_.room - 2.0 * margin) * unit(rng_);
    }
    const double v = params_.initial_speed;
    b.vx = v * (2.0 * unit(rng_) - 1.0);
    b.vy = v * (2.0 * unit(rng_) - 1.0);
    b.vz = v * (2.0 * unit(rng_) - 1.0);
    b.t = 0.0;
  }
  if (dims == 3) {  // zero total momentum in the cube
    double mx = 0, my = 0, mz = 0;
    for (const auto& b : beads_) mx += b.vx, my += b.vy, mz += b.vz;
    mx /= double(n), my /= double(n), mz /= double(n);
    for (auto& b : beads_) b.vx -= mx, b.vy -= my, b.vz -= mz;
  }
}

void Simulation::build_cells() {
  grid_ = CellGrid(geometry_ == Geometry::Bilayer ? 2 : 3, box_, beads_.size());
  for (std::uint32_t i = 0; i < beads_.size(); ++i) {
    const Bead& b = beads_[i];
    grid_.place(i, b.x, b.y, b.z);
    if (!grid_.insert(i)) ++counters_.crowded;
  }
}

void Simulation::reorder() {
  // Beads stored in cell order: a cell scan then reads neighbouring memory. Done at fixed
  // points of the run (construction and every kReorderRebases rebases), so that runs stay
  // deterministic and resumable.
  for (std::uint32_t i = 0; i < beads_.size(); ++i) advance(i, now_);
  const std::vector<std::uint32_t> order = grid_.cell_order();
  auto permute = [&](auto& v) {
    const auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  permute(beads_);
  permute(counter_);
  permute(id_);
  permute(species_);
  permute(motion_);
  permute(last_plate_);
  counters_.crowded += std::int64_t(grid_.renumber(order));
  predict_everything();
}

void Simulation::advance(std::uint32_t i, double t) noexcept { advance_copy(i, beads_[i], t); }

void Simulation::advance_copy(std::uint32_t i, Bead& b, double t) const noexcept {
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

Bead Simulation::at_now(std::uint32_t i) const noexcept {
  Bead b = beads_[i];
  advance_copy(i, b, now_);
  return b;
}

Simulation::BeadView Simulation::bead(std::uint32_t i) const {
  const Bead b = at_now(i);
  BeadView v{};
  v.x = b.x - box_ * std::floor(b.x / box_);
  v.y = b.y - box_ * std::floor(b.y / box_);
  v.z = geometry_ == Geometry::PeriodicCube ? b.z - box_ * std::floor(b.z / box_) : b.z;
  v.vx = b.vx;
  v.vy = b.vy;
  v.vz = b.vz;
  v.id = id_[i];
  v.species = species_[i];
  v.motion = motion_[i];
  return v;
}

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
      const auto r = boost::math::tools::toms748_solve(fs, s, s_next, gap, fn - level, close, iters, QuietPolicy());
      return t0 + r.second;
    }
    s = s_next;
    f = fn;
    rate = rn;
  }
  again = t0 + s;  // nothing before s: the Recheck predicts again there
  return kNever;
}

// Contact time (rebased clock) of two flying beads, b brought to a's time: their relative
// motion is straight. `slop` guards touching pairs that approach only by rounding.
static inline double straight_pair_time(const Bead& a, double speed_a, const Bead& b, double L, double gravity,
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

void Simulation::schedule(std::uint32_t i) noexcept {
  const Pending& p = pending_[i];
  queue_.set(i, std::min({p.pair, p.cell, p.wall}));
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

void Simulation::synchronise() { predict_everything(); }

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
    pi.phase = std::fmod(phase, kTwoPi);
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

void Simulation::rebase() {
  const double dt = rebase_interval_;
  for (auto& b : beads_) {
    b.t -= dt;
    b.last -= dt;
  }
  for (auto& p : pending_) {
    p.pair -= dt;
    p.cell -= dt;
    p.wall -= dt;
  }
  queue_.shift(dt);
  now_ -= dt;
  ++epoch_;
  if (epoch_ % kReorderRebases == 0) reorder();
}

double Simulation::sample_time(double scheduled) const noexcept {
  const double clock = time();
  // Twice run_until's end slack: the clock's own rounding plus that of the chunk's end.
  const double slack = 8.0 * std::numeric_limits<double>::epsilon() * (std::abs(scheduled) + rebase_interval_);
  return std::abs(clock - scheduled) <= slack ? scheduled : clock;
}

double Simulation::next_sample_time() const {
  double t = kNever;
  for (const Observer* o : observers_) t = std::min(t, o->next_sample());
  return t;
}

RunStatus Simulation::run_until(double until, std::uint64_t max_events) {
  for (std::uint64_t processed = 0;; ) {
    const double base = double(epoch_) * rebase_interval_;
    const double t_end = until - base;
    const double t_sample = observers_.empty() ? kNever : next_sample_time() - base;
    const double t_event = queue_.top_time();
    // A sample due a rounding after the end (k·interval against t_end) is still taken.
    const double end_slack = 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(until) + rebase_interval_);
    const double t_global = std::min({t_end, t_sample, rebase_interval_});
    if (t_global <= t_event) {
      if (t_sample <= t_end + end_slack && (t_sample <= rebase_interval_ || t_end < rebase_interval_)) {
        now_ = std::max(now_, std::min(t_sample, t_end));  // never past the end: runs split anywhere agree
        for (Observer* o : observers_)
          if (o->next_sample() - base <= std::max(now_, t_sample)) o->on_sample(*this);
        continue;
      }
      if (rebase_interval_ <= t_end) {
        now_ = rebase_interval_;
        rebase();
        continue;
      }
      now_ = std::max(now_, t_end);
      return counters_.contact_failures > 0 ? RunStatus::Failed : RunStatus::Completed;
    }
    process(queue_.top());
#ifndef NDEBUG
    // Debug builds check as they go, every 2^16 events, that no beads overlap and none is
    // beyond a plate, at a tolerance of 1e-7 diameters: rounding in lazily advanced
    // positions and pressed contacts stay below ~1e-8; a tunnelling bead does not. (Missed
    // events would show as overlaps; the tests compare full re-predictions directly.)
    if ((++debug_events_ & 0xffff) == 0) {
      const InvariantReport r = check_invariants(1e-7);
      if (r.overlaps > 0 || r.outside > 0)
        throw std::logic_error("edmd: " + r.report() + " at t = " + std::to_string(time()));
    }
#endif
    // Nothing is changed on the way out: a later call goes on as this one would have.
    if (++processed == max_events) return RunStatus::Paused;  // Failed is said at the end, as before
  }
}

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

std::size_t Simulation::bytes() const noexcept {
  const std::size_t n = beads_.size();
  std::size_t total = n * (sizeof(Bead) + sizeof(std::uint32_t) * 2 + sizeof(std::uint8_t) + 2 * sizeof(Motion));
  total += grid_.bytes();
  total += queue_.bytes();
  return total;
}

std::string Simulation::report() const {
  std::ostringstream out;
  const Counters& c = counters_;
  out << to_string(geometry_) << ", " << beads_.size() << " beads, t = " << time() << ": " << c.events()
      << " events (pair " << c.pair << ", bottom " << c.bottom << ", top " << c.top << ", cell " << c.cell
      << ", lift-off " << c.liftoff << ", recheck " << c.recheck << ", stale " << c.stale << "); TC acted on "
      << c.tc_pair << " pair and " << c.tc_plate << " plate collisions; " << c.ride_starts << " rides";
  if (c.held_pair) out << "; " << c.held_pair << " pair collisions with a riding bead";
  if (c.crowded) out << "; " << c.crowded << " entries into full cells";
  if (c.contact_failures) out << "; CONTACT SOLVER FAILURES " << c.contact_failures;
  return out.str();
}

void Simulation::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.put(kCheckpointMagic);
  out.put(kCheckpointVersion);
  out.put(fingerprint(params_));
  const std::uint64_t n = beads_.size();
  out.put(n);
  out.put(epoch_);
  out.put(now_);
  out.put(counters_);
  out.put_vector(beads_);
  out.put_vector(counter_);
  out.put_vector(id_);
  out.put_vector(species_);
  out.put_vector(motion_);
  grid_.save(out);
  out.put_vector(pending_);
  out.put_vector(last_plate_);
  std::ostringstream rng;
  rng << rng_;
  out.put_string(rng.str());
  if (!stream) throw std::runtime_error("checkpoint: write failed");
}

void Simulation::load(std::istream& stream) {
  BinaryReader in(stream);
  const auto magic = in.get<std::uint32_t>();
  const auto version = in.get<std::uint32_t>();
  if (magic != kCheckpointMagic || version != kCheckpointVersion)
    throw std::runtime_error("checkpoint: not a syncseg checkpoint of this version");
  const auto written_for = in.get<std::uint64_t>();
  const auto n = in.get<std::uint64_t>();
  if (n != beads_.size())
    throw std::runtime_error("checkpoint: " + std::to_string(n) + " beads, the scene has " + std::to_string(beads_.size()));
  if (written_for != fingerprint(params_))
    throw std::runtime_error("checkpoint: written for other parameters (one of " + field_names() +
                             " differs from the scene's)");
  in.get(epoch_);
  in.get(now_);
  in.get(counters_);
  in.get_vector(beads_);
  in.get_vector(counter_);
  in.get_vector(id_);
  in.get_vector(species_);
  in.get_vector(motion_);
  riding_ = std::count_if(motion_.begin(), motion_.end(), [](Motion m) { return m != Motion::Flying; });
  grid_.load(in);
  in.get_vector(pending_);
  in.get_vector(last_plate_);
  // Every array must match the scene (or the run would read past their ends).
  if (beads_.size() != n || counter_.size() != n || id_.size() != n || species_.size() != n ||
      motion_.size() != n || !grid_.fits(n) || pending_.size() != n || last_plate_.size() != n)
    throw std::runtime_error("checkpoint: corrupt (its arrays do not match the scene's " + std::to_string(n) +
                             " beads and " + std::to_string(grid_.cell_count()) + " cells)");
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool ok = species_[i] < n_species_ && std::uint8_t(motion_[i]) <= std::uint8_t(Motion::RidingTop) &&
                    std::uint8_t(last_plate_[i]) <= std::uint8_t(Motion::RidingTop) &&
                    (pending_[i].partner == kNoPartner || pending_[i].partner < n) && grid_.in_range(i);
    if (!ok) throw std::runtime_error("checkpoint: corrupt (bead " + std::to_string(i) + " does not fit the scene)");
  }
  if (!grid_.lists_consistent(n)) throw std::runtime_error("checkpoint: corrupt cell lists");
  const auto len = in.get<std::uint64_t>();
  if (len > 1 << 20) throw std::runtime_error("checkpoint: corrupt generator state");
  std::istringstream rng(in.get_bytes(std::size_t(len)));
  rng >> rng_;
  if (!rng) throw std::runtime_error("checkpoint: truncated");
  queue_.reset(n);
  for (std::uint32_t i = 0; i < n; ++i) schedule(i);
}

}  // namespace syncseg::edmd
