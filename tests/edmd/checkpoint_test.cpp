// Checkpoints (Simulation::save / load) resume bit for bit where the smooth-bead cases of
// simulation_test.cpp cannot tell: rough beads (the tangential kicks draw from the
// generator, whose state the checkpoint must carry), a thin gap with TC active (TC reads
// each bead's last plate, `last_plate_`, to leave bounces across the gap alone) and three
// species. Each case is checkpointed at several times; every resumed run must end in the
// uninterrupted run's state, with its counters, and see the same events after the resume.
// (Each case fails when load() drops the generator's state or the last plates: checked
// by breaking load() by hand, 2026-12-18.)
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;
using edmd::test::compare_states;

namespace {

// Every pair collision and plate impact, as the numbers an observer sees.
struct EventRecord {
  double time, v0, v1, v2;
  std::uint32_t i, j;
  bool tc;
  bool operator==(const EventRecord&) const = default;
};

// Throws once it has seen more than `budget` events: a resume that goes wrong by bouncing
// for ever (TC across a thin gap) fails instead of hanging.
struct Recorder : Observer {
  explicit Recorder(std::size_t budget = std::size_t(-1)) : budget(budget) {}
  bool wants_pairs() const override { return true; }
  bool wants_plates() const override { return true; }
  void on_pair(const PairCollision& c) override {
    events.push_back({c.time, c.vi_after[0], c.vi_after[1], c.vi_after[2], c.i, c.j, c.tc_acted});
    spend();
  }
  void on_plate(const PlateImpact& p) override {
    events.push_back({p.time, p.v_before, p.v_after, p.phase, p.i, std::uint32_t(p.plate), p.tc_acted});
    spend();
  }
  void spend() const {
    if (events.size() > budget) throw std::runtime_error("event budget exhausted: the resumed run spins");
  }
  std::size_t budget;
  std::vector<EventRecord> events;
};

// Counters has no padding (13 int64, static_assert'ed in simulation.hpp): bytes compare
// every field, a counter added later included.
bool same_counters(const Counters& a, const Counters& b) { return std::memcmp(&a, &b, sizeof(Counters)) == 0; }

SystemParams three_species(double box, std::int64_t per_species) {
  SystemParams p = edmd::test::small_paper_bilayer(box, 3 * per_species);
  p.restitution.species = {"A", "B", "C"};
  p.restitution.plate = {0.3, 0.6, 0.9};
  p.restitution.pair = {{0.3, 0.4, 0.5}, {0.4, 0.6, 0.7}, {0.5, 0.7, 0.9}};
  p.counts = {per_species, per_species, per_species};
  return p;
}

struct Case {
  const char* name;
  SystemParams params;
  std::vector<double> checkpoints;  // times to checkpoint at (the whole run synchronises there too)
  double t_end;
  std::int64_t min_pairs;           // pair collisions (kicks) the whole run must have
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    // Rough beads, three species, the paper's gap: many kicks between checkpoints.
    SystemParams p = three_species(10.0, 20);
    p.roughness = 1.0;
    out.push_back({"rough beads, three species", p, {0.05, 0.2, 0.45}, 0.6, 1000});
  }
  {
    // A thin gap: flights across it last ~H/v, far shorter than tc, so TC's choice at
    // every impact hangs on the bead's last plate (checkpoints from the first bounces
    // on); rough and three species as well, dilute (packed into a thin gap, beads press
    // on one another in long TC chains: slow).
    SystemParams p = three_species(12.0, 10);
    p.room = 1e-7;
    p.roughness = 0.5;
    out.push_back({"thin gap H = 1e-7 with TC, rough beads, three species", p, {1e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.03}, 0.05, 5});
  }
  return out;
}

// Runs to `until`, synchronising at each of `checkpoints` in (from, until) on the way, as
// the tools' runs do at every checkpoint time whether or not they write it.
void run_through(Simulation& sim, const std::vector<double>& checkpoints, double from, double until) {
  for (const double t : checkpoints)
    if (t > from && t < until) {
      REQUIRE(sim.run_until(t) == RunStatus::Completed);
      sim.synchronise();
    }
  REQUIRE(sim.run_until(until) == RunStatus::Completed);
}

}  // namespace

TEST_CASE("checkpoint: rough beads, a thin gap with TC and three species resume bit for bit", "[checkpoint]") {
  for (const Case& c : cases()) {
    INFO(c.name);
    Simulation whole(c.params);
    Recorder whole_log;
    whole.add_observer(&whole_log);
    std::vector<std::size_t> events_before;  // the whole run's event count at each checkpoint
    double t = 0.0;
    for (const double tk : c.checkpoints) {
      run_through(whole, c.checkpoints, t, tk);
      whole.synchronise();
      events_before.push_back(whole_log.events.size());
      t = tk;
    }
    run_through(whole, c.checkpoints, t, c.t_end);
    INFO(whole.report());
    // What the case is for: kicks drawn, TC acting (on plates: the thin gap's bounces).
    CHECK(whole.counters().pair >= c.min_pairs);
    CHECK(whole.counters().contact_failures == 0);
    CHECK(whole.check_invariants().ok());
    CHECK(whole.counters().tc_plate + whole.counters().tc_pair > 0);
    if (c.params.room < 1e-3) CHECK(whole.counters().tc_plate > 0);

    for (std::size_t k = 0; k < c.checkpoints.size(); ++k) {
      const double tk = c.checkpoints[k];
      INFO("checkpoint at t = " << tk);
      std::stringstream checkpoint;
      {
        Simulation first(c.params);
        run_through(first, c.checkpoints, 0.0, tk);
        first.synchronise();
        first.save(checkpoint);
      }
      Simulation resumed(c.params);
      resumed.load(checkpoint);
      // Ten times the whole run's events: far more than a correct resume sees.
      Recorder log(10 * whole_log.events.size());
      resumed.add_observer(&log);
      run_through(resumed, c.checkpoints, tk, c.t_end);
      CHECK(compare_states(whole, resumed).empty());
      CHECK(same_counters(whole.counters(), resumed.counters()));
      const std::vector<EventRecord> after(whole_log.events.begin() + std::ptrdiff_t(events_before[k]),
                                           whole_log.events.end());
      CHECK(after.size() == log.events.size());
      CHECK(after == log.events);
    }
  }
}
