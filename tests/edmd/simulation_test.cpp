// The simulator as a whole: invariants over random runs at the paper's parameters and at
// extreme ones, determinism, checkpoints (with observers), and the initial state.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/observers/snapshots.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::compare_states;
using edmd::test::EventLog;
using edmd::test::kRound;
using edmd::test::small_paper_bilayer;

namespace {

// check_invariants' default tolerance (1e-9 diameters, and 1e-9 T for a fresh prediction
// earlier than the queue's next event) is what the clean runs must meet.
// Runs where riding beads push others along (ε = 0, Γω² < g) resolve those pressed
// contacts by chains of TC-elastic collisions, one every ~4e-6 T (riding_pair_time's
// probe), whose overlaps drift to ~4e-8 diameters (measured); inside an interval a fresh
// prediction may find the pair pressed now. They are held to 1e-5 (diameters, and
// periods): 250x the drift, 2x the probe interval, and 1e-3 of the 1e-2 overlaps of the
// bug those runs found.
constexpr double kCleanTol = 1e-9;
constexpr double kPressedTol = 1e-5;
// A normal is a unit vector divided out in double: a few ulps.
constexpr double kNormalTol = 16 * kRound;

struct Scenario {
  std::string name;
  SystemParams params;
  double until;
  int chunks;
  double tolerance;
};

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  out.push_back({"paper parameters (L = 30, 784 beads)", small_paper_bilayer(), 1.0, 10, kCleanTol});
  {
    SystemParams p = small_paper_bilayer();
    p.drive.amplitude = 0.005;  // Γω² ≈ 49 < g: beads ride the bottom plate for ever
    out.push_back({"Γω² < g (beads ride the bottom plate)", p, 0.3, 6, kPressedTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.drive.frequency = 200.0;  // Γω² ≈ 160 g, plate speed 125
    out.push_back({"high frequency f = 200", p, 0.2, 8, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.restitution.plate[0] = 0.0;
    p.restitution.pair[0][0] = 0.0;
    out.push_back({"ε = 0 for species A (plate and A-A)", p, 0.02, 5, kPressedTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.room = 0.05;
    out.push_back({"thin gap H = 0.05", p, 0.3, 6, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.drive.amplitude = 0.25;
    out.push_back({"strong drive Γ = 0.25", p, 0.3, 6, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.roughness = 2.0;
    out.push_back({"rough beads", p, 0.5, 5, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer();
    p.gravity = 0.0;
    out.push_back({"no gravity", p, 0.5, 5, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer(20.0, 400);  // floor(L)² beads: the densest allowed
    out.push_back({"densest layer (400 beads in L = 20)", p, 0.2, 4, kCleanTol});
  }
  {
    SystemParams p = small_paper_bilayer(10.0, 60);
    p.restitution.species = {"A", "B", "C"};
    p.restitution.plate = {0.3, 0.6, 0.9};
    p.restitution.pair = {{0.3, 0.4, 0.5}, {0.4, 0.6, 0.7}, {0.5, 0.7, 0.9}};
    p.counts = {20, 20, 20};
    out.push_back({"three species, small box", p, 1.0, 5, kCleanTol});
  }
  out.push_back({"elastic cube, φ = 0.3", elastic_cube(1000, 0.3, 5), 5.0, 5, kCleanTol});
  return out;
}

}  // namespace

TEST_CASE("simulation: the initial state is valid and well mixed", "[simulation]") {
  const SystemParams p = small_paper_bilayer();
  Simulation sim(p);
  REQUIRE(sim.size() == 784);
  CHECK(sim.time() == 0.0);
  const InvariantReport r = sim.check_invariants();
  INFO(r.report());
  CHECK(r.ok());
  std::set<std::uint32_t> ids;
  std::vector<std::int64_t> per_species(2, 0);
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    ids.insert(b.id);
    ++per_species.at(b.species);
    CHECK(b.motion == Motion::Flying);
    CHECK(b.x >= 0.0);
    CHECK(b.x < p.box);
    CHECK(b.y >= 0.0);
    CHECK(b.y < p.box);
    CHECK(b.z > 0.0);  // between the plates, which are at mid stroke at t = 0
    CHECK(b.z < p.room);
    CHECK(std::abs(b.vx) <= p.initial_speed);
    CHECK(std::abs(b.vy) <= p.initial_speed);
    CHECK(std::abs(b.vz) <= p.initial_speed);
  }
  CHECK(ids.size() == 784);
  CHECK(*ids.rbegin() == 783);
  CHECK(per_species[0] == 392);
  CHECK(per_species[1] == 392);
  CHECK(sim.bytes() >= 784 * sizeof(Bead));
  CHECK(sim.report().find("784 beads") != std::string::npos);
}

TEST_CASE("simulation: a seed places the same beads with any standard library", "[simulation]") {
  // Known answers of core's portable draws (shuffle, uniform01) on mt19937_64: with
  // std::shuffle and std::uniform_real_distribution they were libstdc++'s own.
  SystemParams p = paper_bilayer();
  p.box = 10.0, p.counts = {20, 20}, p.seed = 3;
  const Simulation sim(p);
  std::string species(40, '?');
  for (std::uint32_t i = 0; i < 40; ++i) {
    const Simulation::BeadView b = sim.bead(i);
    species[b.id] = char('0' + b.species);
    if (b.id == 21) {
      CHECK(b.x == 0x1.8216a1ae93557p-1);
      CHECK(b.y == 0x1.b81708d815881p-1);
      CHECK(b.z == 0x1.7267a0e9e5c62p-3);
      CHECK(b.vx == -0x1.595c78f0685ecp+4);
      CHECK(b.vy == 0x1.631058d27b03fp+1);
      CHECK(b.vz == 0x1.3ecfe6ca77b44p+0);
    }
  }
  CHECK(species == "0101011001101000101011011011001000011101");
}

TEST_CASE("simulation: the cube starts with zero total momentum", "[simulation]") {
  Simulation sim(elastic_cube(500, 0.05, 3));
  double px = 0, py = 0, pz = 0, scale = 0;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    px += b.vx, py += b.vy, pz += b.vz;
    scale += std::abs(b.vx) + std::abs(b.vy) + std::abs(b.vz);
    CHECK(b.z >= 0.0);
    CHECK(b.z < sim.params().box);
  }
  // The mean is subtracted in double: what is left is the rounding of N sums.
  CHECK(std::abs(px) <= 8 * kRound * scale);
  CHECK(std::abs(py) <= 8 * kRound * scale);
  CHECK(std::abs(pz) <= 8 * kRound * scale);
  CHECK(sim.check_invariants().ok());
}

TEST_CASE("simulation: invariants hold over random runs, at the paper's and extreme parameters", "[simulation]") {
  for (const Scenario& s : scenarios()) {
    INFO("scenario: " << s.name);
    Simulation sim(s.params);
    // A run that spins on collisions fails on this budget instead of hanging (generous:
    // the heaviest scenario needs ~1e6 collisions).
    EventLog log(20'000'000);
    sim.add_observer(&log);
    for (int k = 1; k <= s.chunks; ++k) {
      const double until = s.until * k / s.chunks;
      REQUIRE(sim.run_until(until) == RunStatus::Completed);
      INFO("t = " << until << "; " << sim.report());
      CHECK(std::abs(sim.time() - until) <= 4 * kRound * until);
      const InvariantReport r = sim.check_invariants(s.tolerance);
      INFO(r.report());
      REQUIRE(r.ok());
      REQUIRE(sim.counters().contact_failures == 0);
    }
    INFO(sim.report());
    CHECK(log.backwards == 0);  // time never decreases, across rebases too
    CHECK(log.non_finite == 0);
    CHECK(log.bad_phase == 0);
    CHECK(log.max_normal_error <= kNormalTol);
    CHECK(log.pairs > 100);
    if (s.params.geometry == Geometry::Bilayer) CHECK(log.plates > 100);
    CHECK(log.last <= s.until);
  }
}

TEST_CASE("simulation: run_until an earlier time changes nothing", "[simulation]") {
  Simulation a(small_paper_bilayer(10.0, 60));
  Simulation b(small_paper_bilayer(10.0, 60));
  a.run_until(0.3);
  b.run_until(0.3);
  b.run_until(0.1);
  CHECK(b.time() == a.time());
  CHECK(compare_states(a, b).empty());
}

TEST_CASE("simulation: run_until with an event budget pauses after it and resumes exactly", "[simulation]") {
  SystemParams p = small_paper_bilayer(10.0, 60);
  p.roughness = 0.5;  // the generator's position must survive the pauses too
  SegregationOptions options;
  options.tile = 2.5;
  options.relabellings = 19;
  options.interval = 0.01;
  Simulation whole(p), paused(p);
  SegregationObserver seen_whole(p, options), seen_paused(p, options);
  whole.add_observer(&seen_whole);
  paused.add_observer(&seen_paused);
  REQUIRE(whole.run_until(0.2) == RunStatus::Completed);

  const std::uint64_t budget = 997;  // prime: pauses fall anywhere between samples and rebases
  std::uint64_t pauses = 0;
  RunStatus status;
  while ((status = paused.run_until(0.2, budget)) == RunStatus::Paused) {
    ++pauses;
    REQUIRE(std::uint64_t(paused.counters().events()) == pauses * budget);  // exactly the budget each time
    REQUIRE(paused.time() <= 0.2);
  }
  CHECK(status == RunStatus::Completed);
  CHECK(pauses == std::uint64_t(whole.counters().events()) / budget);
  CHECK(paused.time() == whole.time());
  CHECK(compare_states(whole, paused).empty());
  CHECK(paused.counters().events() == whole.counters().events());
  REQUIRE(seen_paused.samples().size() == seen_whole.samples().size());
  for (std::size_t k = 0; k < seen_whole.samples().size(); ++k)
    CHECK(seen_paused.samples()[k].statistic == seen_whole.samples()[k].statistic);
  // A budget of 1 pauses after every event, also just before each sample and rebase.
  Simulation stepped(p);
  SegregationObserver seen_stepped(p, options);
  stepped.add_observer(&seen_stepped);
  std::uint64_t steps = 0;
  while ((status = stepped.run_until(0.05, 1)) == RunStatus::Paused) ++steps;
  CHECK(status == RunStatus::Completed);
  Simulation reference(p);
  SegregationObserver seen_reference(p, options);
  reference.add_observer(&seen_reference);
  REQUIRE(reference.run_until(0.05) == RunStatus::Completed);
  CHECK(steps == std::uint64_t(reference.counters().events()));
  CHECK(compare_states(reference, stepped).empty());
  REQUIRE(seen_stepped.samples().size() == seen_reference.samples().size());
  for (std::size_t k = 0; k < seen_reference.samples().size(); ++k)
    CHECK(seen_stepped.samples()[k].time == seen_reference.samples()[k].time);
  // 0 is no limit.
  Simulation unlimited(p);
  CHECK(unlimited.run_until(0.2, 0) == RunStatus::Completed);
  CHECK(compare_states(whole, unlimited).empty());
}

TEST_CASE("simulation: same parameters and seed give bit-identical runs, other seeds differ", "[simulation]") {
  SystemParams p = small_paper_bilayer();
  p.roughness = 0.5;  // the kicks draw from the generator too
  Simulation a(p), b(p);
  a.run_until(0.4);
  b.run_until(0.4);
  INFO(a.report());
  CHECK(compare_states(a, b).empty());
  CHECK(a.counters().events() == b.counters().events());
  CHECK(a.counters().pair == b.counters().pair);
  CHECK(a.counters().tc_pair == b.counters().tc_pair);

  SystemParams q = p;
  q.seed = p.seed + 1;
  Simulation c(q);
  CHECK_FALSE(compare_states(a, c).empty());  // different from the start...
  c.run_until(0.4);
  int differing = 0;
  for (std::uint32_t i = 0; i < a.size(); ++i) differing += a.bead(i).x != c.bead(i).x;
  CHECK(differing > int(a.size()) / 2);  // ...and after
}

TEST_CASE("simulation: observers do not perturb the run", "[simulation]") {
  const SystemParams p = small_paper_bilayer();
  Simulation plain(p), observed(p);
  SegregationOptions so;
  so.interval = 0.05;
  so.relabellings = 19;
  SegregationObserver seg(p, so);
  SnapshotObserver snaps({0.0, 0.123, 0.25});
  CollisionAngleObserver angles(2, {});
  PlatePhaseObserver phases(2, 20, 0.0);
  observed.add_observer(&seg);
  observed.add_observer(&snaps);
  observed.add_observer(&angles);
  observed.add_observer(&phases);
  plain.run_until(0.3);
  observed.run_until(0.3);
  CHECK(compare_states(plain, observed).empty());
  CHECK(seg.samples().size() == 7);  // t = 0, 0.05, ..., 0.3
  CHECK(snaps.frames().size() == 3);
}

namespace {

// Everything the observers below accumulated, compared exactly.
struct Observed {
  explicit Observed(const SystemParams& p)
      : seg(p, seg_options()), angles(p.restitution.size(), {}), phases(p.restitution.size(), 24, 0.0),
        snaps({0.05, 0.2, 0.35}) {}
  static SegregationOptions seg_options() {
    SegregationOptions o;
    o.interval = 0.1;
    o.relabellings = 19;
    o.early_to = 0.15;
    o.late_from = 0.25;
    return o;
  }
  void attach(Simulation& sim) {
    sim.add_observer(&seg);
    sim.add_observer(&angles);
    sim.add_observer(&phases);
    sim.add_observer(&snaps);
  }
  void save(std::ostream& out) const {
    seg.save(out);
    angles.save(out);
    phases.save(out);
    snaps.save(out);
  }
  void load(std::istream& in) {
    seg.load(in);
    angles.load(in);
    phases.load(in);
    snaps.load(in);
  }
  SegregationObserver seg;
  CollisionAngleObserver angles;
  PlatePhaseObserver phases;
  SnapshotObserver snaps;
};

void require_same(const Observed& a, const Observed& b, std::size_t species) {
  REQUIRE(a.seg.samples().size() == b.seg.samples().size());
  for (std::size_t k = 0; k < a.seg.samples().size(); ++k) {
    const auto &x = a.seg.samples()[k], &y = b.seg.samples()[k];
    CHECK(x.time == y.time);
    CHECK(x.statistic == y.statistic);
    CHECK(x.relabelled_mean == y.relabelled_mean);
    CHECK(x.relabelled_max == y.relabelled_max);
    CHECK((x.length == y.length || (std::isnan(x.length) && std::isnan(y.length))));
  }
  CHECK(a.seg.verdict().p_value == b.seg.verdict().p_value);
  CHECK(a.seg.mobility_counts(false) == b.seg.mobility_counts(false));
  CHECK(a.seg.mobility_counts(true) == b.seg.mobility_counts(true));
  for (std::size_t q = 0; q < a.angles.pairs(); ++q) {
    CHECK(a.angles.counts(q) == b.angles.counts(q));
    CHECK(a.angles.mean_angle(q) == b.angles.mean_angle(q));
  }
  for (std::size_t s = 0; s < species; ++s)
    for (const auto plate : {core::Plate::Bottom, core::Plate::Top})
      CHECK(a.phases.counts(s, plate) == b.phases.counts(s, plate));
  REQUIRE(a.snaps.frames().size() == b.snaps.frames().size());
  for (std::size_t f = 0; f < a.snaps.frames().size(); ++f) {
    const Frame &x = a.snaps.frames()[f], &y = b.snaps.frames()[f];
    CHECK(x.time == y.time);
    REQUIRE(x.beads.size() == y.beads.size());
    for (std::size_t i = 0; i < x.beads.size(); ++i) {
      CHECK(x.beads[i].id == y.beads[i].id);
      CHECK(x.beads[i].x == y.beads[i].x);
      CHECK(x.beads[i].vz == y.beads[i].vz);
    }
  }
}

}  // namespace

TEST_CASE("simulation: a checkpoint resumes bit for bit, observers included", "[simulation][checkpoint]") {
  const bool cube = GENERATE(false, true);
  SystemParams p = cube ? elastic_cube(500, 0.1, 2) : small_paper_bilayer();
  if (!cube) p.drive.amplitude = 0.05;  // some beads ride: their motion state must survive
  const double t1 = cube ? 3.0 : 0.17, t2 = cube ? 6.0 : 0.4;
  INFO((cube ? "cube" : "bilayer"));

  // The uninterrupted run synchronises at t1 too: the run does so at every checkpoint
  // time, written or not (see Simulation::synchronise).
  Simulation whole(p);
  Observed whole_obs(p);
  whole_obs.attach(whole);
  whole.run_until(t1);
  whole.synchronise();
  whole.run_until(t2);

  std::stringstream checkpoint;
  {
    Simulation first(p);
    Observed first_obs(p);
    first_obs.attach(first);
    first.run_until(t1);
    first.synchronise();
    first.save(checkpoint);
    first_obs.save(checkpoint);
  }
  Simulation resumed(p);
  Observed resumed_obs(p);
  resumed.load(checkpoint);
  resumed_obs.load(checkpoint);
  CHECK(resumed.time() == Approx(t1).epsilon(4 * kRound));
  resumed_obs.attach(resumed);
  resumed.run_until(t2);

  INFO(whole.report());
  CHECK(compare_states(whole, resumed).empty());
  CHECK(whole.counters().events() == resumed.counters().events());
  CHECK(whole.counters().ride_starts == resumed.counters().ride_starts);
  if (!cube) CHECK(whole.counters().ride_starts > 0);
  require_same(whole_obs, resumed_obs, p.restitution.size());
  CHECK(resumed.check_invariants().ok());
}

TEST_CASE("simulation: a checkpoint taken without synchronise() resumes bit for bit too", "[simulation][checkpoint]") {
  const SystemParams p = small_paper_bilayer();
  Simulation whole(p);
  whole.run_until(0.13);
  whole.run_until(0.3);
  std::stringstream checkpoint;
  {
    Simulation first(p);
    first.run_until(0.13);
    first.save(checkpoint);
  }
  Simulation resumed(p);
  resumed.load(checkpoint);
  resumed.run_until(0.3);
  CHECK(compare_states(whole, resumed).empty());
}

TEST_CASE("simulation: a checkpoint of another system is refused with a clear message", "[simulation][checkpoint]") {
  std::stringstream checkpoint;
  Simulation big(small_paper_bilayer(10.0, 64));
  big.run_until(0.05);
  big.save(checkpoint);
  Simulation small(small_paper_bilayer(10.0, 50));
  try {
    small.load(checkpoint);
    FAIL("loaded a 64-bead checkpoint into a 50-bead scene");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("64") != std::string::npos);
    CHECK(what.find("50") != std::string::npos);
    CHECK(what.find("beads") != std::string::npos);
  }
  std::stringstream garbage("this is not a checkpoint at all, just some text of some length");
  Simulation other(small_paper_bilayer(10.0, 50));
  CHECK_THROWS_AS(other.load(garbage), std::runtime_error);
}

TEST_CASE("simulation: a checkpoint of the same bead count but other parameters is refused", "[simulation][checkpoint]") {
  const SystemParams p = small_paper_bilayer(10.0, 40);
  std::stringstream checkpoint;
  Simulation sim(p);
  sim.run_until(0.05);
  sim.synchronise();
  sim.save(checkpoint);
  const std::string bytes = checkpoint.str();
  SECTION("the same parameters load") {
    Simulation same(p);
    std::stringstream in(bytes);
    CHECK_NOTHROW(same.load(in));
  }
  SystemParams other = p;
  bool changed = false;
  SECTION("another drive amplitude") { other.drive.amplitude = 0.25, changed = true; }
  SECTION("another restitution") { other.restitution.pair[0][1] = other.restitution.pair[1][0] = 0.6, changed = true; }
  SECTION("another seed") { other.seed = p.seed + 1, changed = true; }
  SECTION("another TC time") { other.tc = 2.0 * p.tc, changed = true; }
  if (changed) {
    Simulation wrong(other);
    std::stringstream in(bytes);
    try {
      wrong.load(in);
      FAIL("loaded a checkpoint written for other parameters");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find("other parameters") != std::string::npos);
    }
  }
}

TEST_CASE("simulation: a truncated checkpoint fails cleanly", "[simulation][checkpoint]") {
  const SystemParams p = small_paper_bilayer(10.0, 40);
  std::stringstream full;
  Simulation sim(p);
  Observed obs(p);
  obs.attach(sim);
  sim.run_until(0.3);
  sim.save(full);
  const std::string whole = full.str();
  std::stringstream observers;
  obs.save(observers);
  const std::string obs_whole = observers.str();
  REQUIRE(whole.size() > 1000);
  std::vector<std::size_t> cuts{0, 1, 4, 7, 8, 16, 30, 100, 1000, whole.size() / 2, whole.size() - 100, whole.size() - 1};
  for (const std::size_t cut : cuts) {
    INFO("simulation checkpoint cut to " << cut << " of " << whole.size() << " bytes");
    std::stringstream part(whole.substr(0, cut));
    Simulation fresh(p);
    CHECK_THROWS_AS(fresh.load(part), std::runtime_error);
  }
  for (const std::size_t cut : {std::size_t(0), std::size_t(5), obs_whole.size() / 3, obs_whole.size() - 1}) {
    INFO("observer checkpoint cut to " << cut << " of " << obs_whole.size() << " bytes");
    std::stringstream part(obs_whole.substr(0, cut));
    Observed fresh(p);
    CHECK_THROWS_AS(fresh.load(part), std::runtime_error);
  }
}

TEST_CASE("simulation: beads crowding into one cell beyond its slots stay exact", "[simulation]") {
  // A cell holds four beads in fixed slots; more wait in a spill list that every scan
  // reads too. Cube cells of side ~1 almost never need it, so make it happen: a box of 4
  // cells of side 1.125 per axis, eight beads at the corners of a cube of side 1.05 inside
  // cell (1, 1, 1), and more at the centres of the other cells that do not touch them.
  SystemParams p = elastic_cube(27, 0.25);
  p.box = 4.5;
  const double side = p.box / 4.0, centre = 1.5 * side, half = 0.525;
  std::vector<InitialBead> beads;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> velocity(-1.0, 1.0);
  auto add = [&](double x, double y, double z) {
    beads.push_back({x, y, z, velocity(rng), velocity(rng), velocity(rng), 0});
  };
  for (const double dz : {-half, half})
    for (const double dy : {-half, half})
      for (const double dx : {-half, half}) add(centre + dx, centre + dy, centre + dz);
  const std::size_t inner = beads.size();
  for (int k = 0; k < 64; ++k) {
    const double x = (k % 4 + 0.5) * side, y = ((k / 4) % 4 + 0.5) * side, z = (k / 16 + 0.5) * side;
    bool clear = true;
    for (std::size_t i = 0; i < inner; ++i) {
      auto image = [&](double d) { return d - p.box * std::round(d / p.box); };
      const double dx = image(x - beads[i].x), dy = image(y - beads[i].y), dz = image(z - beads[i].z);
      clear = clear && dx * dx + dy * dy + dz * dz > 1.05 * 1.05;
    }
    if (clear) add(x, y, z);
  }
  p.counts = {std::int64_t(beads.size())};
  Simulation sim(p, beads);
  REQUIRE(sim.counters().crowded >= 4);  // the centre cell's fifth to eighth beads
  auto energy = [&] {
    double e = 0.0;
    for (std::uint32_t i = 0; i < sim.size(); ++i) {
      const auto b = sim.bead(i);
      e += 0.5 * (b.vx * b.vx + b.vy * b.vy + b.vz * b.vz);
    }
    return e;
  };
  const double e0 = energy();
  for (int k = 1; k <= 20; ++k) {
    REQUIRE(sim.run_until(0.2 * k) == RunStatus::Completed);
    const InvariantReport r = sim.check_invariants();
    INFO(sim.report() << "; " << r.report());
    REQUIRE(r.ok());
    // Overlaps by brute force over every pair: independent of the cells.
    for (std::uint32_t i = 0; i < sim.size(); ++i)
      for (std::uint32_t j = i + 1; j < sim.size(); ++j) {
        const auto a = sim.bead(i), b = sim.bead(j);
        auto image = [&](double d) { return d - p.box * std::round(d / p.box); };
        const double dx = image(b.x - a.x), dy = image(b.y - a.y), dz = image(b.z - a.z);
        REQUIRE(std::sqrt(dx * dx + dy * dy + dz * dz) > 1.0 - 1e-9);
      }
  }
  INFO(sim.report());
  CHECK(sim.counters().pair > 100);
  CHECK(std::abs(energy() / e0 - 1.0) < 1e-12);  // elastic: energy to round-off
}

TEST_CASE("simulation: a given initial configuration is checked", "[simulation]") {
  SystemParams p = elastic_cube(8, 0.05);  // box 4.4: four cells across
  std::vector<InitialBead> beads;
  for (int k = 0; k < 8; ++k) beads.push_back({1.5 * (k % 2), 1.5 * ((k / 2) % 2), 1.5 * (k / 4), 0.1, 0.2, 0.3, 0});
  Simulation ok(p, beads);
  CHECK(ok.size() == 8);
  CHECK(ok.bead(3).x == beads[3].x);
  CHECK(ok.bead(3).vz == 0.3);
  auto refused = [&](std::vector<InitialBead> b, const std::string& says) {
    try {
      Simulation sim(p, b);
      FAIL("accepted a bad configuration");
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(says) != std::string::npos);
    }
  };
  auto overlapping = beads;
  overlapping[5].x = overlapping[4].x + 0.5;
  overlapping[5].y = overlapping[4].y;
  overlapping[5].z = overlapping[4].z;
  refused(overlapping, "overlaps bead 5");
  auto too_few = beads;
  too_few.pop_back();
  refused(too_few, "7 beads");
  auto bad_species = beads;
  bad_species[2].species = 3;
  refused(bad_species, "initial bead 2: species 3");
  auto not_finite = beads;
  not_finite[6].vy = std::numeric_limits<double>::quiet_NaN();
  refused(not_finite, "initial bead 6");
  SystemParams bilayer = small_paper_bilayer(10.0, 2);
  refused({{1, 1, 0.2, 0, 0, 0, 0}, {5, 5, 0.7, 0, 0, 0, 1}}, "");  // cube params: 2 beads, not 8
  std::vector<InitialBead> above = {{1, 1, 0.2, 0, 0, 0, 0}, {5, 5, 0.7, 0, 0, 0, 1}};
  try {
    Simulation sim(bilayer, above);
    FAIL("accepted a bead above the top plate");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("initial bead 1: z = 0.7") != std::string::npos);
  }
}
