#include "syncseg/core/bounce_engine.hpp"

#include "syncseg/core/constants.hpp"
#include "syncseg/core/riding.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>


namespace syncseg::core {
namespace {

// Nudging a lift-off instant until the plate really lets go: steps double from 1e-18
// periods, so 64 of them reach any offset rounding can cause (the lift-off instant is a
// sum of fractions, good to ~1e-16 periods, and near g = Γω² the acceleration's sign is
// decided only to ~1e-16/cos α rad) while overshooting by at most the last step.

}  // namespace

const char* to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::Completed: return "completed";
    case RunStatus::RidingForever: return "riding for ever (plate acceleration never exceeds g)";
    case RunStatus::ContactFailure: return "contact solver gave up";
    case RunStatus::EventLimit: return "event limit reached";
    case RunStatus::Stuck: return "stuck at one instant";
  }
  return "?";
}

std::string RunSummary::report() const {
  std::ostringstream out;
  out << to_string(status) << ": " << impacts << " impacts, " << accumulations << " accumulations, "
      << liftoffs << " lift-offs; largest contact-time error bound " << max_time_error << " periods";
  return out.str();
}

void ChatterOptions::validate() const {
  require_in_closed("chatter.accumulation_window", accumulation_window, 0.0, 1e-3);
}

void BounceOptions::validate() const {
  contact.validate();
  chatter.validate();
  if (max_events_per_period < 4)
    throw ParameterError("max_events_per_period", double(max_events_per_period), ">= 4");
  if (max_events_at_one_instant < 2)
    throw ParameterError("max_events_at_one_instant", max_events_at_one_instant, ">= 2");
}

BounceEngine::BounceEngine(const BeadPlateParams& params, BounceOptions options)
    : params_(params), options_(options), solver_(params, options.contact), plates_(PlateMotion::of(params)) {
  options_.validate();
}

double BounceEngine::separating_acceleration(Plate plate, double phase) const noexcept {
  return core::separating_acceleration(plates_, params_.gravity, plate, phase);
}

bool BounceEngine::liftoff_time(Plate plate, const Instant& from, Instant& lift) const {
  double ahead = 0.0;
  if (!liftoff_advance(plates_, params_.gravity, plate, from.phase(), ahead)) return false;
  lift = from.plus_periods(ahead / kTwoPi);
  // Rounding may leave the plate still pressing by a hair: step forward until it lets go,
  // so that the flight that follows starts with a non-negative separating acceleration.
  lift = nudge_to_release(
      plates_, params_.gravity, plate, lift, [](const Instant& t) { return t.phase(); },
      [](const Instant& t, double periods) { return t.plus_periods(periods); });
  return true;
}

BeadState BounceEngine::flying(double z, double v, Instant t) const {
  const double lo = plates_.contact_height(Plate::Bottom, t.phase());
  const double hi = plates_.contact_height(Plate::Top, t.phase());
  if (!std::isfinite(z) || z < lo || z > hi) {
    std::ostringstream range;
    range.precision(17);
    range << "[" << lo << ", " << hi << "] (between the plates at that phase)";
    throw ParameterError("z", z, range.str());
  }
  require_finite("v", v);
  BeadState s;
  s.time = t;
  s.z = z;
  s.v = v;
  return s;
}

BeadState BounceEngine::state_at(const BeadState& from, const Instant& t) const {
  BeadState s = from;
  s.time = t;
  if (from.motion == Motion::Flying) {
    const double dt = periods_between(from.time, t) * params_.drive.period();
    s.z = from.z + from.v * dt - 0.5 * params_.gravity * dt * dt;
    s.v = from.v - params_.gravity * dt;
  } else {
    s.z = plates_.contact_height(from.plate, t.phase());
    s.v = plates_.velocity(t.phase());
  }
  return s;
}

BounceEvent BounceEngine::impact(BeadState& state, Plate plate, const Instant& t, double v_before,
                                 double time_error) const {
  const double phase = t.phase();
  const double u = plates_.velocity(phase);
  const double eps = params_.restitution;
  const PlateRebound rebound = plate_rebound(plate, v_before, u, eps);
  const double v_after = rebound.v_after;

  state.time = t;
  state.z = plates_.contact_height(plate, phase);
  state.v = v_after;
  state.motion = Motion::Flying;

  // An accumulating (chattering) sequence: flights 2·leave·ε^k/|a| sum to 2·leave/(|a|(1-ε)).
  const double a = separating_acceleration(plate, phase);
  {
    const double remaining = accumulation_time(rebound.leave, a, eps);
    if (remaining <= options_.chatter.accumulation_window * params_.drive.period()) {
      const Instant end = t.plus_periods(remaining / params_.drive.period());
      if (separating_acceleration(plate, end.phase()) < 0.0) {
        state.motion = Motion::Chattering;
        state.plate = plate;
        state.accumulation = end;
      }
    }
  }
  BounceEvent ev;
  ev.kind = EventKind::Impact;
  ev.plate = plate;
  ev.time = t;
  ev.z = state.z;
  ev.v_before = v_before;
  ev.v_after = v_after;
  ev.plate_velocity = u;
  ev.time_error = time_error;
  return ev;
}

RunStatus BounceEngine::step(BeadState& state, const Instant& until, BounceObserver* observer,
                             RunSummary& summary) const {
  if (!(state.time < until)) return RunStatus::Completed;
  const double period = params_.drive.period();
  auto move_to = [&](const Instant& t) {
    if (observer) observer->on_segment(state, t);
    state = state_at(state, t);
  };
  auto emit = [&](const BounceEvent& ev) {
    if (observer) observer->on_event(ev);
  };
  // Accumulation and lift-off: the bead moves with the plate, so its velocity is the plate's.
  auto emit_riding_event = [&](EventKind kind) {
    BounceEvent ev;
    ev.kind = kind;
    ev.plate = state.plate;
    ev.time = state.time;
    ev.z = state.z;
    ev.v_before = ev.v_after = ev.plate_velocity = state.v;
    emit(ev);
  };

  switch (state.motion) {
    case Motion::Flying: {
      const Contact c = solver_.first_contact({state.z, state.v, state.time.phase()});
      if (c.status == ContactStatus::Exhausted) return RunStatus::ContactFailure;
      const double remaining = periods_between(state.time, until) * period;
      if (c.status == ContactStatus::Never || c.time >= remaining) {
        move_to(until);
        return RunStatus::Completed;
      }
      const Instant t = state.time.plus_periods(c.time / period);
      if (observer) observer->on_segment(state, t);
      const double v_before = state.v - params_.gravity * c.time;
      const BounceEvent ev = impact(state, c.plate, t, v_before, c.time_error / period);
      ++summary.impacts;
      summary.max_time_error = std::max(summary.max_time_error, ev.time_error);
      emit(ev);
      return RunStatus::Completed;
    }
    case Motion::Chattering: {
      if (until < state.accumulation) {
        move_to(until);
        return RunStatus::Completed;
      }
      move_to(state.accumulation);
      state.motion = Motion::Riding;
      ++summary.accumulations;
      emit_riding_event(EventKind::Accumulation);
      return RunStatus::Completed;
    }
    case Motion::Riding: {
      Instant lift;
      if (!liftoff_time(state.plate, state.time, lift)) {
        move_to(until);
        return RunStatus::RidingForever;
      }
      if (until < lift || until == lift) {
        move_to(until);
        return RunStatus::Completed;
      }
      move_to(lift);
      state.motion = Motion::Flying;
      ++summary.liftoffs;
      emit_riding_event(EventKind::LiftOff);
      return RunStatus::Completed;
    }
  }
  return RunStatus::Completed;
}

RunSummary BounceEngine::run(BeadState& state, double periods, BounceObserver* observer) const {
  RunSummary summary;
  require_non_negative("periods", periods);
  const Instant until = state.time.plus_periods(periods);
  const double max_events = double(options_.max_events_per_period) * std::ceil(periods) + 1000.0;
  Instant last = state.time;
  int same_instant = 0;
  while (state.time < until) {
    const RunStatus st = step(state, until, observer, summary);
    if (st != RunStatus::Completed) {
      summary.status = st;
      break;
    }
    if (double(summary.impacts + summary.accumulations + summary.liftoffs) > max_events) {
      summary.status = RunStatus::EventLimit;
      break;
    }
    if (state.time == last) {
      if (++same_instant > options_.max_events_at_one_instant) {
        summary.status = RunStatus::Stuck;
        break;
      }
    } else {
      same_instant = 0;
      last = state.time;
    }
  }
  return summary;
}

std::vector<BounceEvent> BounceEngine::events(BeadState& state, double periods, RunSummary* summary) const {
  struct Collect : BounceObserver {
    std::vector<BounceEvent> out;
    void on_event(const BounceEvent& ev) override { out.push_back(ev); }
  } collect;
  const RunSummary s = run(state, periods, &collect);
  if (summary) *summary = s;
  return std::move(collect.out);
}

ReturnMapResult BounceEngine::return_map(double velocity, double phase, double max_periods) const {
  ReturnMapResult result;
  const Instant t0 = Instant::from_phase(phase);
  if (!(velocity < plates_.velocity(t0.phase()))) {
    result.status = ReturnMapResult::Status::NotApproaching;
    return result;
  }
  BeadState state;
  impact(state, Plate::Bottom, t0, velocity, 0.0);
  if (state.motion != Motion::Flying) {
    result.status = ReturnMapResult::Status::NonSmooth;
    return result;
  }
  struct Watch : BounceObserver {
    bool got = false;
    BounceEvent last;
    void on_event(const BounceEvent& ev) override {
      got = true;
      last = ev;
    }
  } watch;
  RunSummary summary;
  const Instant until = t0.plus_periods(max_periods);
  while (state.time < until) {
    watch.got = false;
    const RunStatus st = step(state, until, &watch, summary);
    if (st != RunStatus::Completed || !watch.got) break;
    result.time_error = std::max(result.time_error, watch.last.time_error);
    const bool bottom_impact = watch.last.kind == EventKind::Impact && watch.last.plate == Plate::Bottom;
    if (!bottom_impact && (watch.last.kind != EventKind::Impact || state.motion != Motion::Flying)) {
      result.status = ReturnMapResult::Status::NonSmooth;
      return result;
    }
    if (!bottom_impact) {
      ++result.top_impacts;
      continue;
    }
    result.velocity = watch.last.v_before;
    result.phase = phase + kTwoPi * periods_between(t0, watch.last.time);
    return result;
  }
  result.status = ReturnMapResult::Status::NoReturn;
  return result;
}

}  // namespace syncseg::core
