// The stiff and extreme cases of `syncseg report stability` (see the header). Each case
// runs the libraries' public APIs (core::BounceEngine, ps::find_windows / all_orbits,
// edmd::Simulation with check_invariants) and checks what they did with checks of its own:
// sampled flights for missed contacts, finite states, time order, energy where it is
// conserved, and the invariants.

#include "syncseg/tools/report/stability_cases.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/edmd/params.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/ps_analysis/jacobian.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/ps_analysis/windows.hpp"

namespace syncseg::tools::stability {

const char* to_string(Engine e) noexcept {
  switch (e) {
    case Engine::Core: return "core";
    case Engine::Ps: return "ps";
    case Engine::Edmd: return "edmd";
  }
  return "?";
}

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Pass: return "PASS";
    case Status::Refused: return "REFUSED (as expected)";
    case Status::Fail: return "FAIL";
  }
  return "?";
}

std::string Outcome::report() const {
  std::ostringstream out;
  out.precision(3);
  out << to_string(status) << ": " << message << " [value " << value << ", error " << error << ", condition "
      << condition << ", " << seconds << " s, " << events << " events]";
  return out.str();
}

namespace {

using core::kNaN;
using Clock = std::chrono::steady_clock;

std::string num(double x, int digits = 3) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

Outcome pass(std::string message) {
  Outcome o;
  o.status = Status::Pass;
  o.value = o.error = o.condition = kNaN;
  o.message = std::move(message);
  return o;
}

Outcome fail(std::string message) {
  Outcome o = pass(std::move(message));
  o.status = Status::Fail;
  return o;
}

/// Pass or fail by `ok`, with the same message.
Outcome verdict(bool ok, std::string message) { return ok ? pass(std::move(message)) : fail(std::move(message)); }

/// A case that must be refused: `attempt` must throw core::ParameterError naming `key`, with
/// a message that says what bound it breaks (its allowed range).
template <class Attempt>
Outcome expect_refusal(Attempt&& attempt, const std::string& key) {
  try {
    attempt();
  } catch (const core::ParameterError& e) {
    Outcome o = pass(e.what());
    const bool names_it = e.name() == key && !e.allowed().empty();
    o.status = names_it ? Status::Refused : Status::Fail;
    if (!names_it) o.message = "refused, but naming '" + e.name() + "' rather than '" + key + "': " + e.what();
    return o;
  } catch (const std::exception& e) {
    return fail(std::string("refused without naming the bound: ") + e.what());
  }
  return fail("accepted, but it should have been refused at '" + key + "'");
}

// ---------------------------------------------------------------------------------------------
// core: one bead

/// A missed contact: a flight sampled deeper than this beyond a plate (diameters). Impacts sit
/// at gaps of ~1e-15 (README, core's figures); a crossing the solver missed goes far deeper
/// unless it is a grazing one, which the grazing cases check on their own.
constexpr double kMissTolerance = 1e-9;
/// Interior samples of each flight for the missed-contact check.
constexpr int kSamplesPerFlight = 16;
/// A bead that chatters sums its sequence once it would last under 1e-7 periods (core's
/// accumulation window): with ε ≤ 0.9 that takes ~150 impacts, and a riding bead has one
/// lift-off per period. More than this many events per period means it did neither.
constexpr double kMaxBeadEventsPerPeriod = 1000.0;

/// Watches a one-bead run: samples every flight for a plate crossing, checks every number.
class BeadWatch : public core::BounceObserver {
 public:
  BeadWatch(const core::BounceEngine& engine, bool keep) : engine_(engine), keep_(keep) {}
  void on_segment(const core::BeadState& from, const core::Instant& until) override {
    if (from.motion != core::Motion::Flying) return;
    const double span = core::periods_between(from.time, until);
    for (int k = 1; k < kSamplesPerFlight; ++k) {
      const core::Instant t = from.time.plus_periods(span * k / kSamplesPerFlight);
      const core::BeadState s = engine_.state_at(from, t);
      const auto& plates = engine_.plates();
      const double below = s.z - plates.contact_height(core::Plate::Bottom, t.phase());
      const double above = plates.contact_height(core::Plate::Top, t.phase()) - s.z;
      min_gap = std::min({min_gap, below, above});
      if (!std::isfinite(s.z) || !std::isfinite(s.v)) non_finite = true;
    }
  }
  void on_event(const core::BounceEvent& e) override {
    if (!std::isfinite(e.z) || !std::isfinite(e.v_after) || !std::isfinite(e.v_before)) non_finite = true;
    if (keep_) log.push_back(e);
  }
  double min_gap = core::kInf;
  bool non_finite = false;
  std::vector<core::BounceEvent> log;

 private:
  const core::BounceEngine& engine_;
  bool keep_;
};

struct BeadRun {
  core::RunSummary summary;
  double min_gap = core::kInf;
  bool non_finite = false;
  std::vector<core::BounceEvent> log;
  core::BeadState end;
  std::int64_t events() const { return summary.impacts + summary.accumulations + summary.liftoffs; }
};

BeadRun run_bead(const core::BeadPlateParams& p, double periods, double z0, double v0, core::Instant t0 = {},
                 bool keep = false) {
  const core::BounceEngine engine(p);
  core::BeadState state = engine.flying(z0, v0, t0);
  BeadWatch watch(engine, keep);
  BeadRun run;
  run.summary = engine.run(state, periods, &watch);
  run.min_gap = watch.min_gap;
  run.non_finite = watch.non_finite || !std::isfinite(state.z) || !std::isfinite(state.v);
  run.log = std::move(watch.log);
  run.end = state;
  return run;
}

/// What is wrong with a bead run ("" when nothing): NaN, a missed contact, a stuck or
/// spinning engine, too many events per period. `riding_ok`: riding for ever is expected.
std::string bead_faults(const BeadRun& r, double periods, bool riding_ok) {
  if (r.non_finite) return "a non-finite state";
  if (r.min_gap < -kMissTolerance) return "a missed contact: a flight " + num(-r.min_gap) + " beyond a plate";
  const auto s = r.summary.status;
  if (!(s == core::RunStatus::Completed || (riding_ok && s == core::RunStatus::RidingForever)))
    return std::string("the run ended ") + core::to_string(s);
  if (double(r.events()) > kMaxBeadEventsPerPeriod * periods) return "unbounded events: " + std::to_string(r.events());
  if (r.events() == 0) return "no event at all (the case checks nothing)";
  return "";
}

Outcome bead_outcome(const BeadRun& r, double periods, bool riding_ok) {
  const std::string faults = bead_faults(r, periods, riding_ok);
  Outcome o = verdict(faults.empty(), faults.empty() ? r.summary.report() : faults);
  o.value = double(r.events()) / periods;  // events per period
  o.error = r.summary.max_time_error;
  o.events = r.events();
  return o;
}

core::BeadPlateParams bead_params(double eps, double gamma = 0.1, double f = 50.0, double room = 0.5,
                                  double g = 980.0) {
  core::BeadPlateParams p;
  p.restitution = eps;
  p.drive.amplitude = gamma;
  p.drive.frequency = f;
  p.room = room;
  p.gravity = g;
  return p;
}

/// A bead of the given parameters thrown down from mid-gap, for `periods`: at twice the
/// plates' speed Γω plus the speed of a fall across the gap, so that it meets a plate in the
/// first period at any f, and with g = 0.
Outcome bead_case(const core::BeadPlateParams& p, double periods) {
  core::BeadPlateParams checked = p;
  checked.validate();
  const bool rides = p.gravity > 0.0 && p.drive.peak_acceleration() <= p.gravity;
  const double v0 = -(2.0 * p.drive.amplitude * p.drive.omega() + std::sqrt(2.0 * p.gravity * p.room));
  const BeadRun r = run_bead(p, periods, 0.5 * p.room, v0);
  return bead_outcome(r, periods, rides);
}

/// ε = 1 between standing plates: v²/2 + g z is conserved; its largest relative change.
/// Each flight's time carries ~1e-16 T of rounding, a random walk over the flights: 1e-12 is
/// ~1000× what 200 periods of it gives, and a lost impact or a dissipating law is O(1).
constexpr double kElasticEnergyTolerance = 1e-12;

Outcome bead_energy_case() {
  const core::BeadPlateParams p = bead_params(1.0, 0.0);
  constexpr double kPeriods = 200.0;
  const double z0 = 0.25, v0 = 20.0;
  const double e0 = 0.5 * v0 * v0 + p.gravity * z0;
  const BeadRun r = run_bead(p, kPeriods, z0, v0, {}, true);
  double drift = 0.0;
  for (const auto& e : r.log) drift = std::max(drift, std::abs(0.5 * e.v_after * e.v_after + p.gravity * e.z - e0) / e0);
  const std::string faults = bead_faults(r, kPeriods, false);
  Outcome o = faults.empty() ? verdict(drift <= kElasticEnergyTolerance && r.summary.impacts > 0,
                                       "energy relative drift " + num(drift) + " over " + std::to_string(r.log.size()) +
                                           " impacts (allowed " + num(kElasticEnergyTolerance) + ")")
                             : fail(faults);
  o.value = drift;
  o.error = r.summary.max_time_error;
  o.events = r.events();
  return o;
}

/// A bead launched from the standing bottom plate (Γ = 0, ε = 1) with its apex at H(1 + δ):
/// it must hit the top plate iff δ > 0. The apex from v²/2g is the independent route.
Outcome grazing_case(double delta) {
  const core::BeadPlateParams p = bead_params(1.0, 0.0);
  const double apex = p.room * (1.0 + delta);
  const double v0 = std::sqrt(2.0 * p.gravity * apex);
  constexpr double kPeriods = 4.0;  // the flight up and down takes 2 v0 / g = 3.2 periods
  const BeadRun r = run_bead(p, kPeriods, 0.0, v0, {}, true);
  const bool must_hit = delta > 0.0;
  // The first event after the launch (the launch itself is not an event: the bead starts flying).
  const core::BounceEvent* first = r.log.empty() ? nullptr : &r.log.front();
  std::string faults = r.non_finite ? "a non-finite state" : "";
  if (r.min_gap < -kMissTolerance) faults = "a flight " + num(-r.min_gap) + " beyond a plate";
  if (!first) faults = "no event at all";
  Outcome o = fail(faults);
  if (faults.empty()) {
    const bool hit = first->plate == core::Plate::Top;
    o = verdict(hit == must_hit, std::string(hit ? "touched the top plate" : "missed the top plate") + " (apex " +
                                     (must_hit ? "above" : "below") + " it by " + num(std::abs(apex - p.room)) +
                                     "); least sampled gap " + num(r.min_gap));
  }
  o.value = first ? first->v_before : kNaN;  // the approach speed at the first impact
  o.error = r.summary.max_time_error;
  o.events = r.events();
  return o;
}

/// Late times: the same bead started at t0 = 1e6 periods and at 0 must see the same plate
/// phases (the plates' phase is kept reduced: Instant is whole periods plus a fraction).
/// Tolerance: 8 ulps of 2π, the rounding of a phase computed from a fraction in [0, 1).
constexpr double kLatePhaseTolerance = 8.0 * 8.9e-16;

Outcome late_time_case(std::int64_t cycles) {
  const core::BeadPlateParams p = bead_params(0.5);
  constexpr double kPeriods = 100.0;
  const BeadRun early = run_bead(p, kPeriods, 0.25, 0.0, {}, true);
  const BeadRun late = run_bead(p, kPeriods, 0.25, 0.0, core::Instant{cycles, 0.0}, true);
  if (early.log.size() != late.log.size())
    return fail(std::to_string(early.log.size()) + " events from 0 but " + std::to_string(late.log.size()) + " from t0");
  double worst = 0.0;
  for (std::size_t i = 0; i < early.log.size(); ++i) {
    const double d = std::abs(std::remainder(early.log[i].phase() - late.log[i].phase(), core::kTwoPi));
    worst = std::max(worst, d);
    if (late.log[i].time.cycle - early.log[i].time.cycle != cycles) return fail("event " + std::to_string(i) + " shifted by other than t0");
  }
  // What a plain double t = t0 + τ would keep: ω t's ulp at t0.
  const double naive = std::nextafter(core::kTwoPi * double(cycles), core::kInf) - core::kTwoPi * double(cycles);
  Outcome o = verdict(worst <= kLatePhaseTolerance && !early.log.empty(),
                      "largest phase difference " + num(worst) + " rad over " + std::to_string(early.log.size()) +
                          " events (allowed " + num(kLatePhaseTolerance) + "; a plain ω t there has ulp " + num(naive) +
                          " rad)");
  o.value = worst;
  o.error = std::max(early.summary.max_time_error, late.summary.max_time_error);
  o.events = early.events() + late.events();
  return o;
}

// ---------------------------------------------------------------------------------------------
// ps_analysis: orbits, windows, multipliers

ps::OrbitParams orbit_params(double eps, double f = 50.0, double room = 0.5, double g = 980.0) {
  ps::OrbitParams p;
  p.restitution = eps;
  p.frequency = f;
  p.room = room;
  p.gravity = g;
  return p;
}

/// The stable window must exist with finite ends whose reported errors are finite.
Outcome window_case(const ps::OrbitParams& p) {
  const ps::WindowReport w = ps::find_windows(p);
  if (!w.stable) return fail("no stable window in [1e-4, 1]");
  const auto& s = *w.stable;
  const bool finite = std::isfinite(s.low.gamma) && std::isfinite(s.high.gamma) && std::isfinite(w.max_error);
  Outcome o = verdict(finite && s.low.gamma < s.high.gamma,
                      "stable window " + num(s.low.gamma) + " – " + num(s.high.gamma) + " (" +
                          ps::to_string(s.low.kind) + " … " + ps::to_string(s.high.kind) + ")");
  o.value = s.low.gamma;
  o.error = w.max_error;
  o.events = w.orbit_evaluations;
  return o;
}

/// The orbit at Γ near a window end closest in φ1 to the end's own, among the stable
/// admissible ones if there are any (the primary, not the saddle born with it in a fold),
/// else among all the solutions (past a grazing end the orbit is no longer admissible).
const ps::OrbitInfo* orbit_near(const ps::OrbitSet& set, const ps::WindowEnd& end) {
  const auto closest = [&](auto&& accept) {
    const ps::OrbitInfo* best = nullptr;
    for (const auto& o : set.orbits)
      if (accept(o) && (!best || std::abs(o.orbit.phi1 - end.orbit.phi1) < std::abs(best->orbit.phi1 - end.orbit.phi1)))
        best = &o;
    return best;
  };
  const ps::OrbitInfo* stable = closest([](const ps::OrbitInfo& o) { return o.admissible() && o.stable(); });
  return stable ? stable : closest([](const ps::OrbitInfo&) { return true; });
}

enum class End : std::uint8_t { Fold, PeriodDoubling };

/// At Γ = Γ_end (1 + offset) of species A's stable window (offset < 0 inside the period
/// doubling end, > 0 inside the fold; 0: the end's own orbit): whether the multipliers are
/// flagged ill-conditioned must equal `expect_flag`.
Outcome multiplier_case(End which, double offset, bool expect_flag) {
  const ps::OrbitParams p = orbit_params(0.5);
  const ps::WindowReport w = ps::find_windows(p);
  if (!w.stable) return fail("no stable window for species A");
  const ps::WindowEnd& end = which == End::Fold ? w.stable->low : w.stable->high;
  const ps::BoundaryKind kind = which == End::Fold ? ps::BoundaryKind::Fold : ps::BoundaryKind::PeriodDoubling;
  if (end.kind != kind) return fail(std::string("the window's end is a ") + ps::to_string(end.kind));
  ps::Multipliers m = end.multipliers;
  std::int64_t evaluations = w.orbit_evaluations;
  const double gamma = end.gamma * (1.0 + offset);
  if (offset != 0.0) {
    const ps::OrbitSet set = ps::all_orbits(p, gamma);
    evaluations += set.family_evaluations;
    const ps::OrbitInfo* primary = orbit_near(set, end);
    if (!primary) return fail("no admissible orbit at Γ = " + num(gamma));
    m = primary->multipliers;
  }
  const bool flagged = m.ill_conditioned();
  Outcome o = verdict(flagged == expect_flag && std::isfinite(m.unit_distance),
                      std::string(flagged ? "flagged ill-conditioned" : "not flagged") + ": a multiplier " +
                          num(m.unit_distance) + " from ±1 at Γ = " + num(gamma) + " (λ = " +
                          num(m.lambda[0].real(), 10) + ", " + num(m.lambda[1].real(), 10) +
                          (m.stable() ? ", stable)" : ", unstable)"));
  o.value = m.unit_distance;
  o.error = end.error;
  o.condition = 1.0 / m.unit_distance;
  o.events = evaluations;
  return o;
}

/// The engine's return from an orbit's bottom impact against the orbit itself: its V and φ1
/// carry ~1e-15 of rounding, the contacts ~1e-15 T, and the stable orbit's D is O(1); 1e-9 is
/// 1e6 times that, while an extra contact (past a grazing end) changes the return by O(1).
constexpr double kOrbitReturnTolerance = 1e-9;

/// At Γ = Γ_graze (1 + offset) of the stable window of ε = 0.3 (its upper end is a grazing):
/// core's engine started on the orbit returns to it inside (offset < 0), the flight clearing
/// the plate by a hair; outside, the flight crosses the plate and the engine must see that
/// contact (the return is not the orbit's).
Outcome grazing_orbit_case(double offset) {
  const ps::OrbitParams p = orbit_params(0.3);
  const ps::WindowReport w = ps::find_windows(p);
  if (!w.stable || w.stable->high.kind != ps::BoundaryKind::Grazing)
    return fail("the window of ε = 0.3 does not end in a grazing");
  const ps::WindowEnd& end = w.stable->high;
  const double gamma = end.gamma * (1.0 + offset);
  const ps::OrbitSet set = ps::all_orbits(p, gamma);
  const ps::OrbitInfo* o = orbit_near(set, end);
  if (!o) return fail("no period-1 orbit at Γ = " + num(gamma));
  const core::BounceEngine engine(p.at(gamma));
  const core::ReturnMapResult back = engine.return_map(o->orbit.V, o->orbit.phi1);
  const double dv = std::abs(back.velocity - o->orbit.V) / std::abs(o->orbit.V);
  const double dphi = std::abs(back.phase - o->orbit.phi1 - core::kTwoPi);
  const bool returns = back.ok() && back.top_impacts == 1 && dv <= kOrbitReturnTolerance && dphi <= kOrbitReturnTolerance;
  const bool inside = offset < 0.0;
  const std::string seen = returns ? "the engine returns to the orbit (ΔV/V " + num(dv) + ", Δφ " + num(dphi) + ")"
                                   : std::string("the engine sees another contact (return ") +
                                         (back.ok() ? "smooth but elsewhere" : "not smooth") + ", " +
                                         std::to_string(back.top_impacts) + " top impacts)";
  Outcome out = verdict(returns == inside && o->admissible() == inside,
                        seen + "; least clearance of the orbit's flights " + num(o->admissibility.clearance) +
                            (o->admissible() ? " (admissible)" : " (not admissible)"));
  out.value = o->admissibility.clearance;
  out.error = back.time_error;
  out.events = set.family_evaluations + w.orbit_evaluations;
  return out;
}

// ---------------------------------------------------------------------------------------------
// edmd: many beads

/// Every pair and plate event in time order, with finite numbers.
class EventWatch : public edmd::Observer {
 public:
  bool wants_pairs() const override { return true; }
  bool wants_plates() const override { return true; }
  void on_pair(const edmd::PairCollision& c) override {
    note(c.time);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c.vi_after[k]) || !std::isfinite(c.vj_after[k])) ++non_finite;
    ++pairs;
  }
  void on_plate(const edmd::PlateImpact& p) override {
    note(p.time);
    if (!std::isfinite(p.v_after)) ++non_finite;
    ++plates;
  }
  std::int64_t pairs = 0, plates = 0, backwards = 0, non_finite = 0;

 private:
  void note(double t) {
    if (!(t >= last_)) ++backwards;
    last_ = std::max(last_, t);
  }
  double last_ = -core::kInf;
};

double total_energy(const edmd::Simulation& sim) {
  double e = 0.0;
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    e += 0.5 * (b.vx * b.vx + b.vy * b.vy + b.vz * b.vz) + sim.params().gravity * b.z;
  }
  return e;
}

bool finite_state(const edmd::Simulation& sim) {
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const auto b = sim.bead(i);
    if (!std::isfinite(b.x + b.y + b.z + b.vx + b.vy + b.vz)) return false;
  }
  return true;
}

struct EdmdRun {
  std::string fault;  ///< "" when every check held
  std::int64_t events = 0;
  double max_overlap = 0.0;
  double energy_drift = 0.0;  ///< largest |E - E0| / |E0| at the chunk ends
  double end_time = 0.0;
  edmd::Counters counters;
};

/// Run to `until` in `chunks`, checking after each: the event budget, solver failures, the
/// invariants (overlaps, plate penetrations, missed events), finite states, time order.
EdmdRun run_edmd(edmd::Simulation& sim, double until, int chunks, std::int64_t event_budget) {
  EventWatch watch;
  sim.add_observer(&watch);
  EdmdRun r;
  const double e0 = total_energy(sim);
  const double start = sim.time();
  for (int k = 1; k <= chunks && r.fault.empty(); ++k) {
    const double t = start + (until - start) * k / chunks;
    const std::int64_t left = event_budget - sim.counters().events();
    const auto status = sim.run_until(t, std::uint64_t(std::max<std::int64_t>(left, 1)));
    if (status == edmd::RunStatus::Paused) {
      r.fault = "event budget of " + std::to_string(event_budget) + " spent at t = " + num(sim.time()) + " of " +
                num(until) + " (the run would take too long)";
      break;
    }
    if (status == edmd::RunStatus::Failed) r.fault = "core's contact solver gave up";
    const edmd::InvariantReport inv = sim.check_invariants();
    r.max_overlap = std::max(r.max_overlap, inv.max_overlap);
    if (!inv.ok()) r.fault = inv.report();
    if (!finite_state(sim)) r.fault = "a non-finite bead state";
    if (e0 != 0.0) r.energy_drift = std::max(r.energy_drift, std::abs(total_energy(sim) - e0) / std::abs(e0));
  }
  if (r.fault.empty() && watch.backwards > 0) r.fault = std::to_string(watch.backwards) + " events out of time order";
  if (r.fault.empty() && watch.non_finite > 0) r.fault = "non-finite velocities after a collision";
  r.events = sim.counters().events();
  r.end_time = sim.time();
  r.counters = sim.counters();
  return r;
}

Outcome edmd_outcome(const EdmdRun& r, const std::string& what) {
  Outcome o = verdict(r.fault.empty(), r.fault.empty() ? what + "; invariants hold (deepest overlap " +
                                                             num(r.max_overlap) + ")"
                                                       : r.fault);
  o.value = r.end_time;
  o.error = r.max_overlap;
  o.events = r.events;
  return o;
}

edmd::SystemParams bilayer(double eps, std::int64_t beads, double box = 6.0) {
  edmd::SystemParams p = edmd::paper_bilayer();
  p.restitution.species = {"A"};
  p.restitution.plate = {eps};
  p.restitution.pair = {{eps}};
  p.counts = {beads};
  p.box = box;
  return p;
}

/// Events a default edmd case may take before it counts as spinning: ~3 s at this machine's
/// ~1 M events/s, 10-100× what the runs below need.
constexpr std::int64_t kEdmdBudget = 3'000'000;

Outcome edmd_case(const edmd::SystemParams& p, double periods, const std::string& what) {
  edmd::Simulation sim(p);
  const EdmdRun r = run_edmd(sim, periods * p.period(), 10, kEdmdBudget);
  return edmd_outcome(r, what);
}

/// Elastic beads between standing plates: energy exact to rounding. The bound: the README's
/// 1.6e-13 over 5.7e5 collisions, ×100 for the shorter, fewer-bead runs' different mix.
constexpr double kEdmdEnergyTolerance = 1e-11;

Outcome edmd_energy_case() {
  edmd::SystemParams p = bilayer(1.0, 30, 8.0);
  p.drive.amplitude = 0.0;
  edmd::Simulation sim(p);
  const EdmdRun r = run_edmd(sim, 50 * p.period(), 10, kEdmdBudget);
  if (!r.fault.empty()) return edmd_outcome(r, "");
  Outcome o = verdict(r.energy_drift <= kEdmdEnergyTolerance && r.counters.pair > 0,
                      "energy relative drift " + num(r.energy_drift) + " over " + std::to_string(r.counters.pair) +
                          " collisions (allowed " + num(kEdmdEnergyTolerance) + ")");
  o.value = r.energy_drift;
  o.error = r.max_overlap;
  o.events = r.events;
  return o;
}

/// Bead 0 at rest on the bottom plate at t = 0 (the plate rising: an impact at once), bead 1
/// beside it, on the plate too, closing at speed 1 from 1e-12 away: a pair collision 1e-12
/// after two plate impacts.
Outcome near_simultaneous_case(double lag) {
  edmd::SystemParams p = bilayer(0.5, 2, 6.0);
  std::vector<edmd::InitialBead> beads(2);
  beads[0] = {.x = 2.0, .y = 3.0, .z = 0.0};
  beads[1] = {.x = 3.0 + lag, .y = 3.0, .z = 0.0, .vx = -1.0};
  edmd::Simulation sim(p, beads);
  const EdmdRun r = run_edmd(sim, 10 * p.period(), 10, kEdmdBudget);
  if (!r.fault.empty()) return edmd_outcome(r, "");
  const bool all_seen = r.counters.pair >= 1 && r.counters.bottom >= 2;
  Outcome o = edmd_outcome(r, std::to_string(r.counters.bottom) + " bottom impacts, " + std::to_string(r.counters.pair) +
                                  " pair collisions");
  if (!all_seen) o = fail("missed: " + o.message);
  return o;
}

/// The beads' peak acceleration Γω² at r g: riding below 1, lift-off above.
edmd::SystemParams at_gravity_ratio(double ratio) {
  edmd::SystemParams p = bilayer(0.5, 16, 6.0);
  p.drive.amplitude = ratio * p.gravity / (p.drive.omega() * p.drive.omega());
  return p;
}

/// Events per bead and period above which a riding or chattering bilayer spins: a riding
/// bead has at most a lift-off, a landing and a few chatters per period; 1000 is ~50× that.
constexpr double kMaxEdmdEventsPerBeadPeriod = 1000.0;

Outcome gravity_ratio_edmd_case(double ratio) {
  const edmd::SystemParams p = at_gravity_ratio(ratio);
  constexpr double kPeriods = 20.0;
  edmd::Simulation sim(p);
  const EdmdRun r = run_edmd(sim, kPeriods * p.period(), 10, kEdmdBudget);
  Outcome o = edmd_outcome(r, std::to_string(r.counters.ride_starts) + " ride starts, " +
                                  std::to_string(r.counters.liftoff) + " lift-offs");
  const double per = double(r.events) / (kPeriods * double(p.total()));
  if (o.passed() && per > kMaxEdmdEventsPerBeadPeriod) o = fail("unbounded events: " + num(per) + " per bead and period");
  o.value = per;
  return o;
}

// ---------------------------------------------------------------------------------------------
// The long run: elastic beads between standing plates, energy exact to rounding.

/// Measured: 1.14e-12 over 1e7 events (8e6 collisions, 784 beads) and 1.14e-11 over 1e8: the
/// drift grows linearly (a bias of ~1.4e-19 per collision, not a random walk), so 1e9 events
/// give ~1.1e-10, and 1e-9 holds with 9× to spare, while a loss of one rounding per collision
/// (~1e-16 each, 5e-8 at 1e9) fails it.
constexpr double kLongRunEnergyTolerance = 1e-9;

}  // namespace

Outcome long_run(std::int64_t events) {
  edmd::SystemParams p = bilayer(1.0, 784, 30.0);  // the paper's density on the quarter box
  p.drive.amplitude = 0.0;
  edmd::Simulation sim(p);
  EventWatch watch;
  sim.add_observer(&watch);
  const double e0 = total_energy(sim);
  constexpr int kChunks = 20;  // invariants checked this many times
  double dt = 0.01;            // adapted so that each chunk takes events / kChunks
  double drift = 0.0, overlap = 0.0;
  std::string fault;
  while (sim.counters().events() < events && fault.empty()) {
    const std::int64_t before = sim.counters().events();
    const auto status = sim.run_until(sim.time() + dt);
    if (status != edmd::RunStatus::Completed) fault = "core's contact solver gave up";
    const std::int64_t done = sim.counters().events() - before;
    const double wanted = double(events) / kChunks;
    dt *= std::clamp(wanted / std::max<double>(double(done), 1.0), 0.1, 10.0);
    const edmd::InvariantReport inv = sim.check_invariants();
    overlap = std::max(overlap, inv.max_overlap);
    if (!inv.ok()) fault = inv.report();
    if (!finite_state(sim)) fault = "a non-finite bead state";
    drift = std::max(drift, std::abs(total_energy(sim) - e0) / std::abs(e0));
  }
  if (fault.empty() && watch.backwards > 0) fault = std::to_string(watch.backwards) + " events out of time order";
  if (fault.empty() && drift > kLongRunEnergyTolerance)
    fault = "energy drifted by " + num(drift) + " (allowed " + num(kLongRunEnergyTolerance) + ")";
  Outcome o = verdict(fault.empty(), fault.empty() ? "energy relative drift " + num(drift) + " over " +
                                                         std::to_string(sim.counters().collisions()) +
                                                         " collisions; invariants hold (deepest overlap " + num(overlap) + ")"
                                                   : fault);
  o.value = drift;
  o.error = overlap;
  o.events = sim.counters().events();
  return o;
}

namespace {

std::vector<Case> build_cases() {
  std::vector<Case> list;
  const auto add = [&](std::string group, std::string name, Engine engine, std::string parameters,
                       std::string expectation, double budget, std::function<Outcome()> run, bool full_only = false) {
    list.push_back({std::move(group), std::move(name), engine, std::move(parameters), std::move(expectation), budget,
                    full_only, std::move(run)});
  };
  constexpr double kPeriods = 200.0;
  const std::string paper = "Γ = 0.1, f = 50, H = 0.5, g = 980";

  // Restitution: the ends of [0, 1], plates and pairs.
  for (const double eps : {0.0, 1e-6, 1.0 - 1e-9, 1.0}) {
    const std::string e = num(eps == 1.0 - 1e-9 ? 1e-9 : eps);
    const std::string label = eps == 1.0 - 1e-9 ? "1 - 1e-9" : e;
    add("restitution", "core eps = " + label, Engine::Core, paper + ", 200 periods",
        "any ε in [0, 1] runs: chattering sums in closed form, so events per period stay bounded", 5.0,
        [eps] { return bead_case(bead_params(eps), kPeriods); });
    add("restitution", "edmd eps = " + label, Engine::Edmd, paper + ", 16 beads, L = 6, ε plates = pairs, 50 periods",
        "any ε in [0, 1] runs with invariants intact; ε = 0 presses beads together, resolved by TC chains", 10.0,
        [eps] { return edmd_case(bilayer(eps, 16), 50.0, "ran"); });
  }
  for (const double eps : {0.0, 1e-6, 1.0 - 1e-9})
    add("restitution", "ps windows eps = " + std::string(eps == 1.0 - 1e-9 ? "1 - 1e-9" : num(eps)), Engine::Ps,
        "H = 0.5, f = 50, g = 980",
        "the analytic solver resolves ε ≤ 1 - 1e-11: a stable window with finite ends and errors", 10.0,
        [eps] { return window_case(orbit_params(eps)); });
  add("restitution", "ps windows eps = 1", Engine::Ps, "H = 0.5, f = 50, g = 980",
      "refused: at ε = 1 equation (i) loses V and the orbits are not isolated (ε ≤ 1 - 1e-11)", 1.0,
      [] { return expect_refusal([] { ps::find_windows(orbit_params(1.0)); }, "restitution"); });
  add("restitution", "core eps = 1 energy", Engine::Core, "Γ = 0 (standing plates), ε = 1, 200 periods",
      "v²/2 + g z conserved to rounding (" + num(kElasticEnergyTolerance) + " relative)", 5.0, bead_energy_case);
  add("restitution", "edmd eps = 1 energy", Engine::Edmd, "Γ = 0, ε = 1, 30 beads, L = 8, 50 periods",
      "energy conserved to rounding (" + num(kEdmdEnergyTolerance) + " relative)", 10.0, edmd_energy_case);

  // Drive: Γ → 0 and Γω²/g at 1.
  for (const double gamma : {1e-6, 1e-12, 0.0})
    add("drive", "core Gamma = " + num(gamma), Engine::Core, "ε = 0.5, f = 50, H = 0.5, 200 periods",
        "Γω² < g: the bead settles and rides the bottom plate for ever, in bounded events", 5.0,
        [gamma] { return bead_case(bead_params(0.5, gamma), kPeriods); });
  for (const double ratio : {1.0 - 1e-9, 1.0, 1.0 + 1e-9}) {
    const std::string r = ratio < 1.0 ? "1 - 1e-9" : ratio > 1.0 ? "1 + 1e-9" : "1";
    const std::string what = ratio <= 1.0 ? "riding/chattering: the bead rides for ever (Γω² ≤ g)"
                                          : "lift-off each period, then chattering that ends in riding";
    add("drive", "core Gamma w^2/g = " + r, Engine::Core, "ε = 0.5, f = 50, H = 0.5, 200 periods",
        what + "; events per period bounded", 5.0, [ratio] {
          core::BeadPlateParams p = bead_params(0.5);
          p.drive.amplitude = ratio * p.gravity / (p.drive.omega() * p.drive.omega());
          return bead_case(p, kPeriods);
        });
    add("drive", "edmd Gamma w^2/g = " + r, Engine::Edmd, "ε = 0.5, 16 beads, L = 6, 20 periods",
        what + "; events per bead and period bounded", 10.0, [ratio] { return gravity_ratio_edmd_case(ratio); });
  }

  // Frequency and gap over their ranges.
  for (const double f : {1e-2, 1.0, 1e2, 1e4, 1e5, 1e7, 1e9})
    add("scales", "core f = " + num(f), Engine::Core, "ε = 0.5, Γ = 0.1, H = 0.5, 200 periods",
        "resolved (the fall across the gap spans 2^-32 to 2^32 periods): runs, or rides for ever where Γω² ≤ g", 5.0,
        [f] { return bead_case(bead_params(0.5, 0.1, f), kPeriods); });
  for (const double f : {1e-12, 1e12})
    add("scales", "core f = " + num(f), Engine::Core, "ε = 0.5, Γ = 0.1, H = 0.5",
        "refused (core::require_resolved_fall): the fall spans " + std::string(f < 1 ? "fewer than 2^-32" : "more than 2^32") +
            " periods, beyond what double precision resolves",
        1.0, [f] { return expect_refusal([f] { bead_params(0.5, 0.1, f).validate(); }, f < 1 ? "drive.frequency" : "gravity"); });
  for (const double f : {1e-2, 1e7})
    add("scales", "edmd f = " + num(f), Engine::Edmd, "ε = 0.5, Γ = 0.1, 16 beads, L = 6, " + std::string(f < 1 ? "0.02 periods" : "100 periods"),
        "runs with invariants intact (f = 1e-2: the beads fall and ride; 1e7: Γω²/g = 4e11)", 10.0,
        [f] {
          edmd::SystemParams p = bilayer(0.5, 16);
          p.drive.frequency = f;
          return edmd_case(p, f < 1 ? 0.02 : 100.0, "ran");
        });
  add("scales", "ps windows f = 1e7", Engine::Ps, "ε = 0.5, H = 0.5, g = 980",
      "resolved ((1 - ε) g/(ω²H) = 2.5e-13 ≥ 2e-15): a stable window near the g = 0 limit", 10.0,
      [] { return window_case(orbit_params(0.5, 1e7)); });
  add("scales", "ps windows f = 1e9", Engine::Ps, "ε = 0.5, H = 0.5, g = 980",
      "refused: the orbits crowd within a few ulps of T1 = T/2 ((1 - ε) g/(ω²H) < 2e-15)", 1.0,
      [] { return expect_refusal([] { ps::find_windows(orbit_params(0.5, 1e9)); }, "drive.frequency"); });
  for (const double room : {1e-6, 1e-3, 1.0, 10.0})
    add("scales", "core H = " + num(room), Engine::Core, "ε = 0.5, Γ = 0.1, f = 50, 200 periods",
        "runs: a thin gap chatters to riding, a tall one has long flights", 5.0,
        [room] { return bead_case(bead_params(0.5, 0.1, 50.0, room), kPeriods); });
  add("scales", "edmd H = 1e-6", Engine::Edmd, "ε = 0.5, Γ = 0.1, 16 beads, L = 6, 20 periods",
      "runs with invariants intact: the beads are pressed flat between the plates", 10.0, [] {
        edmd::SystemParams p = bilayer(0.5, 16);
        p.room = 1e-6;
        return edmd_case(p, 20.0, "ran");
      });
  add("scales", "edmd H = 10", Engine::Edmd, "ε = 0.5, Γ = 0.1, 16 beads",
      "refused: the simulator's 2D cell grid needs a single layer, H < 1", 1.0, [] {
        edmd::SystemParams p = bilayer(0.5, 16);
        p.room = 10.0;
        return expect_refusal([p] { p.validate(); }, "gap.H");
      });
  add("scales", "core g = 0", Engine::Core, "ε = 0.5, Γ = 0.1, f = 50, H = 0.5, 200 periods",
      "runs: no gravity, the bead bounces between the plates", 5.0,
      [] { return bead_case(bead_params(0.5, 0.1, 50.0, 0.5, 0.0), kPeriods); });
  add("scales", "edmd g = 0", Engine::Edmd, "ε = 0.5, Γ = 0.1, 16 beads, L = 6, 50 periods",
      "runs with invariants intact", 10.0, [] {
        edmd::SystemParams p = bilayer(0.5, 16);
        p.gravity = 0.0;
        return edmd_case(p, 50.0, "ran");
      });
  add("scales", "ps windows g = 0", Engine::Ps, "ε = 0.5, H = 0.5, f = 50",
      "the exact limit: a stable window (its ends equal the closed forms, windows_test)", 10.0,
      [] { return window_case(orbit_params(0.5, 50.0, 0.5, 0.0)); });

  // Grazing and late times (one bead).
  for (const double delta : {1e-9, -1e-9, 1e-12, -1e-12})
    add("grazing", "core apex at H(1 " + std::string(delta > 0 ? "+ " : "- ") + num(std::abs(delta)) + ")", Engine::Core,
        "Γ = 0, ε = 1, f = 50, H = 0.5, launched from the bottom plate",
        delta > 0 ? "hits the top plate at grazing incidence (the solver may not miss it)"
                  : "misses the top plate by a hair (the solver may not invent an impact)",
        5.0, [delta] { return grazing_case(delta); });
  for (const double offset : {-1e-9, 1e-9})
    add("grazing", "ps grazing end (1 " + std::string(offset < 0 ? "- " : "+ ") + "1e-9) in core", Engine::Ps,
        "ε = 0.3, H = 0.5, f = 50: the stable window's upper end is a grazing; core's engine from the orbit",
        offset < 0 ? "inside: the flight clears the plate by a hair and the engine returns to the orbit"
                   : "outside: the orbit's flight crosses a plate and the engine sees the contact",
        10.0, [offset] { return grazing_orbit_case(offset); });
  add("late-times", "core t0 = 1e6 periods", Engine::Core, "paper's species A, 100 periods from t0 and from 0",
      "the same impact phases to rounding (" + num(kLatePhaseTolerance) + " rad): the plates' phase is kept reduced", 5.0,
      [] { return late_time_case(1'000'000); });
  add("late-times", "core t0 = 1e12 periods", Engine::Core, "paper's species A, 100 periods from t0 and from 0",
      "the same: Instant keeps whole periods apart (a plain ω t would keep 3 digits)", 5.0,
      [] { return late_time_case(1'000'000'000'000); });

  // Multipliers near ±1.
  add("multipliers", "ps period doubling end (1 - 1e-9)", Engine::Ps, "species A, paper, Γ = Γ_pd (1 - 1e-9)",
      "λ ≈ -1 + O(1e-9): the tool says the orbit is ill-conditioned", 10.0,
      [] { return multiplier_case(End::PeriodDoubling, -1e-9, true); });
  add("multipliers", "ps fold end's own orbit", Engine::Ps, "species A, paper, Γ = Γ_fold",
      "λ = +1 to the end's accuracy: ill-conditioned, and said so", 10.0,
      [] { return multiplier_case(End::Fold, 0.0, true); });
  add("multipliers", "ps fold end (1 + 1e-9)", Engine::Ps, "species A, paper, Γ = Γ_fold (1 + 1e-9)",
      "at a fold 1 - λ ∝ √(Γ - Γ_fold): ~1e-4 at 1e-9, outside the 1e-6 flag: not flagged", 10.0,
      [] { return multiplier_case(End::Fold, 1e-9, false); });
  add("multipliers", "ps period doubling end (1 - 1e-3)", Engine::Ps, "species A, paper, Γ = Γ_pd (1 - 1e-3)",
      "well inside the window: not flagged", 10.0, [] { return multiplier_case(End::PeriodDoubling, -1e-3, false); });

  // Contacts and packing.
  for (const double lag : {1e-12, 0.0})
    add("contacts", "edmd plate and pair within " + num(lag), Engine::Edmd,
        "two beads on the bottom plate at t = 0, closing at speed 1 from " + num(lag) + " apart",
        "both plate impacts and the pair collision are processed, in order, without overlap", 5.0,
        [lag] { return near_simultaneous_case(lag); });
  add("contacts", "edmd densest placement", Engine::Edmd, "ε = 0.5, L = 6.5, 36 = floor(L)^2 beads, 50 periods",
      "the placement's limit (a square lattice of floor(L)^2): accepted, runs with invariants intact", 10.0,
      [] { return edmd_case(bilayer(0.5, 36, 6.5), 50.0, "ran"); });
  add("contacts", "edmd beyond the placement", Engine::Edmd, "ε = 0.5, L = 6.5, 37 beads",
      "refused: more than floor(L)^2 beads (what the placement and cell grid hold)", 1.0,
      [] { return expect_refusal([] { bilayer(0.5, 37, 6.5).validate(); }, "beads"); });
  add("contacts", "edmd hexagonal packing", Engine::Edmd, "ε = 0.5, L = 6.5, 48 beads (area fraction 0.9069 · L²/(π/4))",
      "refused: the densest single layer is beyond floor(L)^2", 1.0,
      [] { return expect_refusal([] { bilayer(0.5, 48, 6.5).validate(); }, "beads"); });
  for (const std::int64_t n : {std::int64_t{0}, std::int64_t{1}, std::int64_t{2}}) {
    if (n == 0)
      add("contacts", "edmd N = 0", Engine::Edmd, "ε = 0.5, L = 6",
          "refused: a run needs at least one bead", 1.0,
          [] { return expect_refusal([] { bilayer(0.5, 0).validate(); }, "beads"); });
    else
      add("contacts", "edmd N = " + std::to_string(n), Engine::Edmd, paper + ", ε = 0.5, L = 6, 100 periods",
          "runs with invariants intact", 5.0, [n] { return edmd_case(bilayer(0.5, n), 100.0, "ran"); });
  }

  // The long runs.
  add("long", "edmd 1e7 events", Engine::Edmd, "784 elastic beads, L = 30, standing plates",
      "energy to rounding (" + num(kLongRunEnergyTolerance) + "), invariants at 20 checks", 120.0,
      [] { return long_run(kLongRunEvents); });
  add("long", "edmd 1e9 events", Engine::Edmd, "784 elastic beads, L = 30, standing plates",
      "energy to rounding (" + num(kLongRunEnergyTolerance) + "), invariants at 20 checks",
      4 * 3600.0,  // 1e9 events at 1e6/s take ~17 min; under a shared machine's load 2e5/s, 83 min
      [] { return long_run(kFullLongRunEvents); }, true);
  return list;
}

}  // namespace

const std::vector<Case>& cases() {
  static const std::vector<Case> list = build_cases();
  return list;
}

std::vector<const Case*> cases_in(const std::string& group, bool include_full_only) {
  std::vector<const Case*> found;
  for (const auto& c : cases())
    if (c.group == group && (include_full_only || !c.full_only)) found.push_back(&c);
  return found;
}

Outcome run_case(const Case& c, double budget_scale) {
  const auto t0 = Clock::now();
  Outcome o;
  try {
    o = c.run();
  } catch (const core::ParameterError& e) {
    o = fail(std::string("refused where it should run: ") + e.what());
  } catch (const std::exception& e) {
    o = fail(std::string("failed: ") + e.what());
  }
  // Every case that runs measures its value and error: NaN there is a failure (a refusal
  // measures nothing, and its NaNs are shown as "-").
  if (o.status == Status::Pass && (std::isnan(o.value) || std::isnan(o.error))) {
    const std::int64_t events = o.events;
    o = fail("a NaN result: " + o.message);
    o.events = events;
  }
  o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const double budget = c.time_budget * budget_scale;
  if (o.passed() && o.seconds > budget)
    o.status = Status::Fail, o.message = "over its time budget of " + num(budget) + " s: " + o.message;
  return o;
}

}  // namespace syncseg::tools::stability
