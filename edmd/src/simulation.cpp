// The simulator's state and its run: construction (placement or a given start), the cell
// order of the beads, the clock and its rebases, the run loop, samples, the report.
#include "syncseg/edmd/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "syncseg/core/random.hpp"
#include "simulation_internal.hpp"

namespace syncseg::edmd {
namespace {

// Beads are re-sorted into cell order every this many rebases (periods of the bilayer,
// time units of the cube): they move a few cells in that time.
constexpr std::int64_t kReorderRebases = 32;

}  // namespace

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
    const core::BeadPlateParams bp = bead_plate_params(params_);  // its restitution is unused here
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
  // core's draws, not std::shuffle and std::uniform_real_distribution, whose output the
  // standard leaves to each library: a seed places the same beads with any of them.
  core::shuffle(species_, rng_);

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
  core::shuffle(sites, rng_);
  const double slack = 0.5 * (spacing - 1.0);
  for (std::size_t i = 0; i < beads_.size(); ++i) {
    const std::int64_t s = sites[i];
    const int ix = int(s % per_axis), iy = int((s / per_axis) % per_axis), iz = int(s / per_axis / per_axis);
    Bead& b = beads_[i];
    b.x = (ix + 0.5) * spacing + slack * (2.0 * core::uniform01(rng_) - 1.0);
    b.y = (iy + 0.5) * spacing + slack * (2.0 * core::uniform01(rng_) - 1.0);
    if (dims == 3) {
      b.z = (iz + 0.5) * spacing + slack * (2.0 * core::uniform01(rng_) - 1.0);
    } else {
      // Anywhere between the plates (at t = 0 they are at their mid stroke), off the plates.
      const double margin = 1e-6 * params_.room;
      b.z = margin + (params_.room - 2.0 * margin) * core::uniform01(rng_);
    }
    const double v = params_.initial_speed;
    b.vx = v * (2.0 * core::uniform01(rng_) - 1.0);
    b.vy = v * (2.0 * core::uniform01(rng_) - 1.0);
    b.vz = v * (2.0 * core::uniform01(rng_) - 1.0);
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

void Simulation::synchronise() { predict_everything(); }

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

}  // namespace syncseg::edmd
