// The one-bead engine: invariants over random runs, energy conservation, the return map,
// extreme parameters.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/impact.hpp"

using namespace syncseg::core;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Rounding allowed on positions and velocities: 256 ulps of the size of the terms that
// make them up (heights H + Γ, flight displacements, plate speeds Γω, g·T).
constexpr double kUlps = 256.0;
// Whole-run energy drift bound for the elastic case: ~1300 impacts x 8 ulps each.
constexpr double kEnergyDriftBound = 1e-11;
// The parabola evaluated by state_at vs the same formula here: a few roundings of O(1) terms.
constexpr double kParabolaRel = 1e-14;

// Checks every segment and event of a run against the engine's invariants.
class InvariantChecker : public BounceObserver {
 public:
  InvariantChecker(const BeadPlateParams& p, const BounceEngine& e) : p_(p), e_(e), m_(PlateMotion::of(p)) {}

  void on_segment(const BeadState& from, const Instant& until) override {
    ++segments;
    if (until < from.time) fail("segment ends before it starts");
    if (from.time < last_) fail("segment starts before the previous event");
    const double dt = periods_between(from.time, until) * p_.drive.period();
    for (const double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const Instant t = from.time.plus_periods(periods_between(from.time, until) * f);
      const BeadState s = e_.state_at(from, t);
      if (!std::isfinite(s.z) || !std::isfinite(s.v)) fail("NaN inside a segment");
      const double phi = t.phase();
      const double lo = m_.contact_height(Plate::Bottom, phi), hi = m_.contact_height(Plate::Top, phi);
      const double tol = kUlps * kEps *
                         (p_.room + m_.amplitude + std::abs(from.v) * dt + p_.gravity * dt * dt + m_.amplitude * m_.omega * dt);
      if (s.z < lo - tol || s.z > hi + tol) {
        std::ostringstream o;
        o.precision(17);
        o << "bead outside the plates: z = " << s.z << " not in [" << lo << ", " << hi << "] at t = " << t.periods()
          << " (" << to_string(from.motion) << ")";
        fail(o.str());
      }
      if (from.motion != Motion::Flying && s.z != m_.contact_height(from.plate, phi))
        fail("a chattering or riding bead is not on its plate");
    }
  }

  void on_event(const BounceEvent& ev) override {
    ++events;
    if (ev.time < last_) fail("event time decreased");
    last_ = ev.time;
    if (!std::isfinite(ev.z) || !std::isfinite(ev.v_before) || !std::isfinite(ev.v_after) ||
        !std::isfinite(ev.plate_velocity))
      fail("NaN in an event");
    const double phi = ev.phase();
    const double u = m_.velocity(phi);
    const double vtol = kUlps * kEps * (std::abs(ev.v_before) + m_.amplitude * m_.omega + p_.gravity * p_.drive.period());
    if (std::abs(ev.z - m_.contact_height(ev.plate, phi)) > 4 * kEps * (p_.room + m_.amplitude))
      fail("event not at the plate");
    if (ev.kind == EventKind::Impact) {
      ++impacts;
      if (ev.plate_velocity != u) fail("impact plate velocity is not the plate's");
      const double approach = ev.plate == Plate::Bottom ? u - ev.v_before : ev.v_before - u;
      if (approach < -vtol) fail("impact while receding from the plate");
      const double expected = approach > 0 ? plate_impact_velocity(ev.v_before, u, p_.restitution) : u;
      if (std::abs(ev.v_after - expected) > vtol) fail("impact law violated");
      const double leave = ev.plate == Plate::Bottom ? ev.v_after - u : u - ev.v_after;
      if (leave < 0) fail("bead leaves an impact into the plate");
    } else {
      if (ev.v_before != ev.v_after || std::abs(ev.v_before - u) > vtol) fail("ride event off the plate's velocity");
      // Relative acceleration of the bead away from the plate.
      const double away = (ev.plate == Plate::Bottom ? 1.0 : -1.0) * (-p_.gravity - m_.acceleration(phi));
      const double atol = kUlps * kEps * (p_.gravity + p_.drive.peak_acceleration());
      if (ev.kind == EventKind::Accumulation && away > atol) fail("accumulation where the plate does not press");
      if (ev.kind == EventKind::LiftOff && away < -atol) fail("lift-off while the plate still presses");
    }
  }

  void fail(const std::string& what) {
    if (problem.empty()) problem = what;
  }

  std::string problem;
  long segments = 0, events = 0, impacts = 0;

 private:
  BeadPlateParams p_;
  const BounceEngine& e_;
  PlateMotion m_;
  Instant last_{std::numeric_limits<std::int64_t>::min(), 0.0};
};

std::string describe(const BeadPlateParams& p, double z, double v) {
  std::ostringstream o;
  o.precision(17);
  o << "Gamma=" << p.drive.amplitude << " f=" << p.drive.frequency << " H=" << p.room << " g=" << p.gravity
    << " eps=" << p.restitution << " z0=" << z << " v0=" << v;
  return o.str();
}

}  // namespace

// Largest contact-time error bound expected over a run with chattering, in periods (see its use).
constexpr double kChatterTimeErrorBound = 1e-6;

TEST_CASE("engine: invariants over random long runs") {
  std::mt19937_64 rng(77);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto logU = [&](double a, double b) { return std::exp(U(std::log(a), std::log(b))); };
  long total_events = 0, riding_forever = 0;
  for (int run = 0; run < 160; ++run) {
    BeadPlateParams p;
    p.drive.amplitude = U(0.01, 0.5);
    p.drive.frequency = logU(5, 500);
    p.room = logU(0.05, 2.0);
    p.gravity = run % 4 == 0 ? 0.0 : 980.0;
    const double e = U(0, 1);
    p.restitution = run % 7 == 0 ? 0.0 : run % 7 == 1 ? 1.0 : e;
    const BounceEngine engine(p);
    const PlateMotion m = PlateMotion::of(p);
    const double phase = U(0, kTwoPi);
    const double z = U(m.contact_height(Plate::Bottom, phase), m.contact_height(Plate::Top, phase));
    const double v = U(-3, 3) * m.amplitude * m.omega;
    BeadState state = engine.flying(z, v, Instant::from_phase(phase, run));
    const Instant start = state.time;
    InvariantChecker check(p, engine);
    const double periods = 1000;
    const RunSummary summary = engine.run(state, periods, &check);
    INFO("run " << run << ": " << describe(p, z, v) << "\n" << summary.report());
    REQUIRE(check.problem == "");
    REQUIRE(check.impacts == summary.impacts);
    REQUIRE(check.events == summary.impacts + summary.accumulations + summary.liftoffs);
    if (p.gravity_ratio() >= 1.0 && summary.status == RunStatus::RidingForever) {
      ++riding_forever;
      REQUIRE(state.motion == Motion::Riding);
    } else {
      REQUIRE(summary.status == RunStatus::Completed);
    }
    // The run ends exactly at the requested end.
    REQUIRE(state.time == start.plus_periods(periods));
    // The contact-time error bounds include the gap's rounding over the approach speed: the
    // slow last impacts of a chattering sequence (before it is summed) are near-grazing,
    // with errors of order sqrt(rounding / curvature), ~1e-8 periods; far below a period.
    REQUIRE(summary.max_time_error < kChatterTimeErrorBound);
    total_events += check.events;
  }
  INFO("events " << total_events << ", riding for ever " << riding_forever);
  REQUIRE(total_events > 10000);
}

TEST_CASE("engine: elastic bead between still plates conserves z·g + v²/2") {
  // Γ = 0, ε = 1: E = g z + v²/2 is invariant. Each impact recomputes v from a contact
  // time good to a few ulps, so E drifts by at most a few ulps per impact.
  constexpr double kUlpsPerImpact = 8.0;
  for (const double g : {980.0, 0.0}) {
    for (const double v0 : {-17.0, 0.0, 3.0, 40.0}) {
      if (g == 0.0 && v0 == 0.0) continue;
      BeadPlateParams p;
      p.drive.amplitude = 0.0;
      p.restitution = 1.0;
      p.gravity = g;
      const BounceEngine engine(p);
      BeadState s = engine.flying(0.3, v0);
      const double e0 = g * 0.3 + 0.5 * v0 * v0;
      RunSummary sum;
      const auto events = engine.events(s, 2000, &sum);
      INFO("g=" << g << " v0=" << v0 << ": " << sum.report());
      REQUIRE(sum.status == RunStatus::Completed);
      REQUIRE(events.size() > 100);
      double worst = 0.0;
      for (std::size_t k = 0; k < events.size(); ++k) {
        const BounceEvent& ev = events[k];
        REQUIRE(ev.kind == EventKind::Impact);
        REQUIRE(ev.z == (ev.plate == Plate::Bottom ? 0.0 : p.room));
        const double tol = kUlpsPerImpact * kEps * double(k + 1) * e0;
        for (const double v : {ev.v_before, ev.v_after}) {
          const double e = g * ev.z + 0.5 * v * v;
          worst = std::max(worst, std::abs(e - e0) / e0);
          REQUIRE(std::abs(e - e0) <= tol);
        }
        REQUIRE(ev.v_after == -ev.v_before);
        // Impacts alternate between plates only when the bead reaches the top.
        if (k > 0 && g * p.room > e0) REQUIRE(ev.plate == Plate::Bottom);
      }
      INFO("worst relative energy error " << worst << " over " << events.size() << " impacts");
      CHECK(worst < kEnergyDriftBound);
    }
  }
}

TEST_CASE("engine: return_map agrees with a manual run of events()") {
  // Relative tolerance: the two start from a post-impact velocity rounded differently
  // ((1+ε)u - εV vs u + ε(u - V)), amplified over one period by the map's Jacobian (~10).
  constexpr double kMapRel = 1e-11;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> U(0, 1);
  int ok = 0, nonsmooth = 0;
  for (int i = 0; i < 400; ++i) {
    BeadPlateParams p;
    p.drive.amplitude = 0.05 + 0.15 * U(rng);
    p.drive.frequency = 20 + 60 * U(rng);
    p.restitution = U(rng);
    p.room = 0.2 + 0.8 * U(rng);
    const BounceEngine engine(p);
    const PlateMotion m = PlateMotion::of(p);
    const double phase = kTwoPi * U(rng);
    const double u = m.velocity(phase);
    const double V = u - 1.0 - 3.0 * m.amplitude * m.omega * U(rng);  // approaching by at least 1
    const ReturnMapResult r = engine.return_map(V, phase);
    // Manual: the bead leaves the bottom plate with the impact law's velocity.
    BeadState s = engine.flying(m.contact_height(Plate::Bottom, phase), plate_impact_velocity(V, u, p.restitution),
                                Instant::from_phase(phase));
    const Instant t0 = s.time;
    const auto events = engine.events(s, 64.0);
    int tops = 0;
    const BounceEvent* next = nullptr;
    bool smooth = true;
    for (const auto& ev : events) {
      if (ev.kind != EventKind::Impact) {
        smooth = false;
        break;
      }
      if (ev.plate == Plate::Top) {
        ++tops;
        continue;
      }
      next = &ev;
      break;
    }
    INFO("case " << i << " V=" << V << " phase=" << phase << " eps=" << p.restitution);
    if (!smooth) {
      ++nonsmooth;
      REQUIRE(r.status == ReturnMapResult::Status::NonSmooth);
      continue;
    }
    REQUIRE(next != nullptr);
    REQUIRE(r.ok());
    ++ok;
    REQUIRE(r.top_impacts == tops);
    REQUIRE(r.velocity == Approx(next->v_before).epsilon(kMapRel).margin(kMapRel * m.amplitude * m.omega));
    const double manual_phase = phase + kTwoPi * periods_between(t0, next->time);
    REQUIRE(r.phase == Approx(manual_phase).epsilon(kMapRel));
    REQUIRE(r.phase > phase);
    REQUIRE(r.velocity < m.velocity(r.phase));  // the next bottom impact approaches too
  }
  INFO(ok << " smooth, " << nonsmooth << " non-smooth");
  REQUIRE(ok > 200);
  // Receding velocities are refused.
  const BounceEngine engine{BeadPlateParams{}};
  const double u = PlateMotion::of(BeadPlateParams{}).velocity(1.0);
  REQUIRE(engine.return_map(u + 1.0, 1.0).status == ReturnMapResult::Status::NotApproaching);
  REQUIRE(engine.return_map(u, 1.0).status == ReturnMapResult::Status::NotApproaching);
}

TEST_CASE("engine: splitting a run gives the same events") {
  // A flight interrupted at `until` restarts from its interpolated state: the same events
  // to rounding (the Fig. 1 orbit is stable, so rounding does not grow).
  constexpr double kPhaseTol = 1e-9;
  // Heights differ by the same rounding, times speeds <= 3Γω over the period: 1e-9 diameters is ample.
  constexpr double kHeightTol = 1e-9;
  BeadPlateParams p;
  const BounceEngine engine(p);
  BeadState whole = engine.flying(0.2, 5.0);
  BeadState split = whole;
  const auto a = engine.events(whole, 30.0);
  std::vector<BounceEvent> b;
  for (int i = 0; i < 60; ++i) {
    const auto part = engine.events(split, 0.5);
    b.insert(b.end(), part.begin(), part.end());
  }
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].kind == b[i].kind);
    REQUIRE(a[i].plate == b[i].plate);
    REQUIRE(periods_between(a[i].time, b[i].time) == Approx(0.0).margin(kPhaseTol));
  }
  REQUIRE(whole.time == split.time);
  REQUIRE(whole.z == Approx(split.z).margin(kHeightTol));
}

TEST_CASE("engine: run and step bookkeeping") {
  BeadPlateParams p;
  const BounceEngine engine(p);
  BeadState s = engine.flying(0.25, 0.0);
  // Zero periods: nothing happens.
  const BeadState before = s;
  RunSummary none = engine.run(s, 0.0);
  CHECK(none.status == RunStatus::Completed);
  CHECK(none.impacts == 0);
  CHECK(s.time == before.time);
  CHECK(s.z == before.z);
  // One step from rest at z = 0.25 with g = 980 falls to the bottom plate: the first event
  // is a bottom impact no later than the free-fall time to the plate's lowest point.
  RunSummary sum;
  const Instant far = s.time.plus_periods(10);
  REQUIRE(engine.step(s, far, nullptr, sum) == RunStatus::Completed);
  CHECK(sum.impacts == 1);
  CHECK(s.z == PlateMotion::of(p).contact_height(Plate::Bottom, s.time.phase()));  // set exactly at impact
  CHECK(s.time.periods() * p.drive.period() <= std::sqrt(2 * (0.25 + 0.1) / 980.0));
  CHECK(s.time.periods() * p.drive.period() >= std::sqrt(2 * (0.25 - 0.1) / 980.0));
  // state_at on a flight is the parabola.
  BeadState f = engine.flying(0.3, 2.0);
  const BeadState g = engine.state_at(f, f.time.plus_periods(0.25));
  const double dt = 0.25 * p.drive.period();
  CHECK(g.z == Approx(0.3 + 2.0 * dt - 490.0 * dt * dt).epsilon(kParabolaRel));
  CHECK(g.v == Approx(2.0 - 980.0 * dt).epsilon(kParabolaRel));
  CHECK(std::string(to_string(RunStatus::RidingForever)).find("riding") != std::string::npos);
  CHECK(sum.report().find("1 impacts") != std::string::npos);
}

TEST_CASE("engine: extreme parameters finish with a sensible status and no NaN") {
  struct Case {
    std::string name;
    BeadPlateParams p;
    double periods;
    std::vector<RunStatus> allowed;
  };
  std::vector<Case> cases;
  const std::vector<RunStatus> completed{RunStatus::Completed};
  auto base = [] { return BeadPlateParams{}; };
  for (const double eps : {0.0, 1e-12, 1e-6, 1 - 1e-6, 1 - 1e-12, 1.0}) {
    BeadPlateParams p = base();
    p.restitution = eps;
    cases.push_back({"eps=" + std::to_string(eps), p, 200, completed});
  }
  for (const double ratio : {0.5, 0.999, 1 - 1e-9, 1.0, 1 + 1e-9, 3.0}) {
    for (const double eps : {0.0, 0.5, 0.9}) {
      BeadPlateParams p = base();
      p.restitution = eps;
      p.drive.amplitude = p.gravity / (ratio * p.drive.omega() * p.drive.omega());
      std::vector<RunStatus> allowed = completed;
      if (p.gravity_ratio() >= 1.0) allowed.push_back(RunStatus::RidingForever);
      cases.push_back({"ratio=" + std::to_string(ratio) + " eps=" + std::to_string(eps), p, 300, allowed});
    }
  }
  for (const double eps : {0.0, 0.5, 1.0}) {
    BeadPlateParams p = base();
    p.room = 1e-6;  // the bead is squeezed: an elastic one bounces ~10^6 times a period
    p.restitution = eps;
    cases.push_back({"H=1e-6 eps=" + std::to_string(eps), p, 3, {RunStatus::Completed, RunStatus::EventLimit}});
  }
  for (const double eps : {0.0, 0.5, 1.0}) {
    BeadPlateParams p = base();
    p.drive.frequency = 1e5;
    p.restitution = eps;
    cases.push_back({"f=1e5 eps=" + std::to_string(eps), p, 2e4, completed});
    BeadPlateParams q = base();
    q.gravity = 0.0;
    q.restitution = eps;
    cases.push_back({"g=0 eps=" + std::to_string(eps), q, 200, completed});
  }
  BounceOptions o;
  o.max_events_per_period = 20000;  // keeps the squeezed cases short
  for (const auto& c : cases) {
    const BounceEngine engine(c.p, o);
    const PlateMotion m = PlateMotion::of(c.p);
    for (const double v0 : {0.0, 2.0 * m.amplitude * m.omega + 1.0}) {
      BeadState s = engine.flying(0.5 * c.p.room, -v0);
      InvariantChecker check(c.p, engine);
      const RunSummary sum = engine.run(s, c.periods, &check);
      INFO(c.name << " v0=" << -v0 << ": " << sum.report() << " " << check.problem);
      REQUIRE(std::find(c.allowed.begin(), c.allowed.end(), sum.status) != c.allowed.end());
      REQUIRE(check.problem == "");
      REQUIRE(std::isfinite(s.z));
      REQUIRE(std::isfinite(s.v));
      if (sum.status == RunStatus::EventLimit)
        REQUIRE(check.events <= o.max_events_per_period * std::int64_t(std::ceil(c.periods)) + 1001);
    }
  }
}
