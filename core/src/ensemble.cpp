#include "syncseg/core/ensemble.hpp"

#include <algorithm>
#include <random>

#include "syncseg/core/random.hpp"

namespace syncseg::core {
namespace {

// Periods per engine.run() call: progress is reported between calls. A few hundred
// calls per bead keep the overhead (one extra contact solve per call) negligible.
constexpr std::int64_t kChunksPerBead = 256;

bool is_failure(RunStatus s) noexcept {
  return s != RunStatus::Completed && s != RunStatus::RidingForever;
}

void merge(RunSummary& total, const RunSummary& part) {
  total.impacts += part.impacts;
  total.accumulations += part.accumulations;
  total.liftoffs += part.liftoffs;
  total.max_time_error = std::max(total.max_time_error, part.max_time_error);
  if (total.status == RunStatus::Completed) total.status = part.status;
}

// Forwards one bead's segments and events to the ensemble observers: samples at fixed
// instants k T / n inside each segment (from engine.state_at), events of the window.
class BeadRecorder : public BounceObserver {
 public:
  BeadRecorder(const BounceEngine& engine, BeadTag tag, const std::vector<EnsembleObserver*>& observers,
               std::int64_t first_cycle, std::int64_t end_cycle)
      : engine_(engine), tag_(tag), window_start_{first_cycle, 0.0} {
    for (EnsembleObserver* o : observers) {
      if (!o) continue;
      event_observers_.push_back(o);
      const std::int64_t n = o->samples_per_period();
      if (n > 0) samplers_.push_back({o, n, first_cycle * n, end_cycle * n});
    }
  }

  void on_segment(const BeadState& from, const Instant& until) override {
    for (Sampler& s : samplers_) {
      for (; s.next <= s.last; ++s.next) {
        const Instant t = s.instant(s.next);
        if (!(t < until)) break;
        if (t < from.time) continue;  // cannot happen: segments are contiguous from t = 0
        s.observer->on_sample(tag_, t, engine_.state_at(from, t).z);
      }
    }
  }

  void on_event(const BounceEvent& event) override {
    if (event.time < window_start_) return;
    for (EnsembleObserver* o : event_observers_) o->on_event(tag_, event);
  }

  /// The window's last sample sits exactly at the end of the run, where no segment starts.
  void finish(const BeadState& final_state) {
    for (Sampler& s : samplers_)
      if (s.next <= s.last && s.instant(s.next) == final_state.time) {
        s.observer->on_sample(tag_, final_state.time, final_state.z);
        ++s.next;
      }
  }

 private:
  struct Sampler {
    EnsembleObserver* observer;
    std::int64_t per_period;
    std::int64_t next, last;  // sample indices k, t = k T / n
    Instant instant(std::int64_t k) const {
      return {k / per_period, double(k % per_period) / double(per_period)};
    }
  };
  const BounceEngine& engine_;
  BeadTag tag_;
  Instant window_start_;
  std::vector<EnsembleObserver*> event_observers_;
  std::vector<Sampler> samplers_;
};

}  // namespace

std::int64_t EnsembleSpec::bead_count() const noexcept {
  std::int64_t n = 0;
  for (const auto& s : species) n += s.beads;
  return n;
}

BeadPlateParams EnsembleSpec::params_of(std::size_t s) const {
  BeadPlateParams p = plates;
  p.restitution = species.at(s).restitution;
  return p;
}

void EnsembleSpec::validate() const {
  if (species.empty()) throw ParameterError("species.count", 0.0, ">= 1 species");
  for (std::size_t s = 0; s < species.size(); ++s) {
    params_of(s).validate();
    if (species[s].beads < 1)
      throw ParameterError("species." + species[s].name + ".beads", double(species[s].beads), ">= 1");
  }
  engine.validate();
  require_non_negative("initial.speed", initial_speed);
  if (transient_periods < 0) throw ParameterError("run.transient", double(transient_periods), ">= 0");
  if (recorded_periods < 1) throw ParameterError("run.periods", double(recorded_periods), ">= 1");
}

std::vector<InitialCondition> initial_conditions(std::uint64_t seed, std::int64_t count, double room, double speed) {
  std::mt19937_64 rng(seed);
  std::vector<InitialCondition> out;
  out.reserve(std::size_t(std::max<std::int64_t>(count, 0)));
  for (std::int64_t i = 0; i < count; ++i) {
    InitialCondition ic;
    // (u + 2^-54) lies strictly inside (0, 1): never exactly on a plate.
    ic.z = room * (uniform01(rng) + 0x1.0p-54);
    ic.v = speed * (2.0 * uniform01(rng) - 1.0);
    out.push_back(ic);
  }
  return out;
}

const BeadResult* EnsembleResult::first_failure() const noexcept {
  for (const auto& b : beads)
    if (is_failure(b.summary.status)) return &b;
  return nullptr;
}

EnsembleResult run_ensemble(const EnsembleSpec& spec, const std::vector<EnsembleObserver*>& observers,
                            const std::function<void(double)>& progress) {
  spec.validate();
  const std::int64_t total = spec.total_periods();
  const std::int64_t chunk = std::max<std::int64_t>(1, total / kChunksPerBead);
  const auto starts = initial_conditions(spec.seed, spec.bead_count(), spec.plates.room, spec.initial_speed);

  EnsembleResult result;
  std::int64_t bead = 0;
  double bead_periods_done = 0.0;
  for (std::size_t s = 0; s < spec.species.size(); ++s) {
    const BounceEngine engine(spec.params_of(s), spec.engine);
    for (std::int64_t k = 0; k < spec.species[s].beads; ++k, ++bead) {
      BeadResult r;
      r.tag = {bead, s};
      r.start = starts[std::size_t(bead)];
      BeadState state = engine.flying(r.start.z, r.start.v);
      BeadRecorder recorder(engine, r.tag, observers, spec.transient_periods, total);
      for (std::int64_t done = 0; done < total;) {
        const std::int64_t step = std::min(chunk, total - done);
        merge(r.summary, engine.run(state, double(step), &recorder));
        done += step;
        if (progress) progress(bead_periods_done + double(done));
        if (is_failure(r.summary.status)) break;
      }
      recorder.finish(state);
      r.final_state = state;
      bead_periods_done += double(total);
      result.beads.push_back(r);
    }
  }
  return result;
}

SpeciesTally::SpeciesTally(const EnsembleSpec& spec)
    : last_cycle_(spec.total_periods() - 1), tallies_(spec.species.size()) {}

void SpeciesTally::on_event(const BeadTag& bead, const BounceEvent& event) {
  if (event.kind != EventKind::Impact) return;
  Tally& t = tallies_[bead.species];
  ++t.impacts;
  if (event.plate == Plate::Bottom && event.time.cycle == last_cycle_) t.last_period_bottom.add(event.phase());
}

PhaseSpreadByPeriod::PhaseSpreadByPeriod(const EnsembleSpec& spec)
    : first_cycle_(spec.transient_periods),
      periods_(spec.recorded_periods),
      species_(spec.species.size()),
      sums_(std::size_t(spec.recorded_periods) * spec.species.size()) {}

void PhaseSpreadByPeriod::on_event(const BeadTag& bead, const BounceEvent& event) {
  if (event.kind != EventKind::Impact || event.plate != Plate::Bottom) return;
  const std::int64_t period = event.time.cycle - first_cycle_;
  if (period < 0 || period >= periods_) return;  // the final instant belongs to no period
  sums_[std::size_t(period) * species_ + bead.species].add(event.phase());
}

}  // namespace syncseg::core
