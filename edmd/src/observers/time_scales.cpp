#include "syncseg/edmd/observers/time_scales.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "syncseg/core/params.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A plate's index in BeadTrack's arrays.
int plate_index(core::Plate p) noexcept { return p == core::Plate::Top ? 1 : 0; }
}  // namespace

void TimeScaleOptions::validate() const {
  core::require_non_negative("time_scales.start", start);
  core::require_positive("time_scales.interval", interval);
  if (!(lock_tolerance > 0.0 && lock_tolerance < 0.5))
    throw core::ParameterError("time_scales.lock_tolerance", lock_tolerance,
                               "in (0, 0.5) periods (a return must be told from a period-2 one)");
}

double SpeciesTimeScales::mean_free_time() const noexcept {
  return collisions > 0 ? double(beads) * window / double(collisions) : kInfinity;
}

double SpeciesTimeScales::return_time() const noexcept {
  return recoveries > 0 ? recovering_time / double(recoveries) : kInfinity;
}

double SpeciesTimeScales::knock_off_fraction() const noexcept {
  return collisions > 0 ? double(knocked_by_collision) / double(collisions) : kNaN;
}

double SpeciesTimeScales::locked_fraction() const noexcept {
  return impacts > 0 ? double(locked_impacts) / double(impacts) : kNaN;
}

double SpeciesTimeScales::locked_phase() const noexcept {
  if (locked_bottom == 0) return kNaN;
  const double a = std::atan2(phase_sin, phase_cos);
  return a < 0.0 ? a + 2.0 * std::numbers::pi : a;
}

double SpeciesTimeScales::locked_phase_spread() const noexcept {
  if (locked_bottom == 0) return kNaN;
  return 1.0 - std::hypot(phase_cos, phase_sin) / double(locked_bottom);
}

double enskog_mean_free_time(std::size_t s, const std::vector<double>& density, const std::vector<double>& temperature,
                             double area_fraction) {
  if (s >= density.size() || density.size() != temperature.size())
    throw std::invalid_argument("enskog_mean_free_time: species out of range or sizes differ");
  if (!(area_fraction >= 0.0 && area_fraction < 1.0)) return kNaN;
  const double contact = (1.0 - 7.0 * area_fraction / 16.0) / ((1.0 - area_fraction) * (1.0 - area_fraction));
  double rate = 0.0;
  for (std::size_t t = 0; t < density.size(); ++t)
    rate += 2.0 * density[t] * contact * std::sqrt(std::numbers::pi * (temperature[s] + temperature[t]) / 2.0);
  return rate > 0.0 ? 1.0 / rate : kInfinity;
}

TimeScaleObserver::TimeScaleObserver(const SystemParams& params, TimeScaleOptions options) : options_(options) {
  options_.validate();
  period_ = 1.0 / params.drive.frequency;
  next_ = options_.start;
  const auto n = std::size_t(params.total());
  species_of_.assign(n, 0);
  tracks_.assign(n, {});
  totals_.assign(params.counts.size(), {});
  for (std::size_t s = 0; s < params.counts.size(); ++s) totals_[s].beads = params.counts[s];
  temperature_sum_.assign(params.counts.size(), 0.0);
}

void TimeScaleObserver::on_pair(const PairCollision& c) {
  for (const auto& [id, species] : {std::pair{c.i, c.species_i}, std::pair{c.j, c.species_j}}) {
    tracks_[id].collided = c.time;
    species_of_[id] = species;
    if (c.time >= options_.start) ++totals_[species].collisions;
  }
}

void TimeScaleObserver::on_plate(const PlateImpact& p) {
  BeadTrack& b = tracks_[p.i];
  species_of_[p.i] = p.species;
  const int here = plate_index(p.plate), other = 1 - here;
  const double previous = b.last_impact[here];
  const double previous_any = std::max(b.last_impact[0], b.last_impact[1]);
  const bool returned = b.other_impacts[here] == 1 &&
                        std::abs(p.time - previous - period_) <= options_.lock_tolerance * period_;
  b.last_impact[here] = p.time;
  b.other_impacts[here] = 0;
  ++b.other_impacts[other];
  const bool counted = p.time >= options_.start;
  SpeciesTimeScales& s = totals_[p.species];
  if (returned) {
    if (b.in_episode && counted) {
      ++s.recoveries;
      s.recovering_time += p.time - b.episode_start;
      s.completed_time += p.time - b.episode_start;
    }
    b.in_episode = 0;
    b.locked = 1;
  } else if (b.locked) {  // knocked off: the episode runs from its cause
    const bool by_collision = b.collided > previous_any;
    b.episode_start = by_collision ? b.collided : previous_any;
    b.in_episode = b.episode_start >= options_.start ? 1 : 0;  // one begun before the window is not timed
    b.locked = 0;
    if (b.in_episode && counted) {
      ++s.knocked_off;
      if (by_collision) ++s.knocked_by_collision;
    }
  }
  if (!counted) return;
  ++s.impacts;
  if (returned) {
    ++s.locked_impacts;
    if (p.plate == core::Plate::Bottom) {
      ++s.locked_bottom;
      s.phase_cos += std::cos(p.phase);
      s.phase_sin += std::sin(p.phase);
    }
  }
}

void TimeScaleObserver::on_sample(const Simulation& sim) {
  std::vector<double> sum(totals_.size(), 0.0);
  std::vector<std::int64_t> count(totals_.size(), 0);
  for (std::uint32_t i = 0; i < sim.size(); ++i) {
    const Simulation::BeadView v = sim.bead(i);
    sum[v.species] += 0.5 * (v.vx * v.vx + v.vy * v.vy);
    ++count[v.species];
  }
  for (std::size_t s = 0; s < totals_.size(); ++s)
    if (count[s] > 0) {
      temperature_sum_[s] += sum[s] / double(count[s]);
      ++totals_[s].temperature_samples;
    }
  // Indices advanced, not times: start + k·interval does not drift.
  const double k = std::round((next_ - options_.start) / options_.interval) + 1.0;
  next_ = options_.start + k * options_.interval;
}

std::vector<SpeciesTimeScales> TimeScaleObserver::species(double now) const {
  std::vector<SpeciesTimeScales> out = totals_;
  for (std::size_t id = 0; id < tracks_.size(); ++id)
    if (tracks_[id].in_episode) out[species_of_[id]].recovering_time += now - tracks_[id].episode_start;
  for (std::size_t s = 0; s < out.size(); ++s) {
    out[s].window = std::max(0.0, now - options_.start);
    if (out[s].temperature_samples > 0) out[s].temperature = temperature_sum_[s] / double(out[s].temperature_samples);
  }
  return out;
}

void TimeScaleObserver::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.put(next_);
  out.put_vector(species_of_);
  out.put_vector(tracks_);
  out.put_vector(totals_);
  out.put_vector(temperature_sum_);
}

void TimeScaleObserver::load(std::istream& stream) {
  BinaryReader in(stream);
  in.get(next_);
  const std::size_t beads = tracks_.size(), species = totals_.size();
  in.get_vector_sized(species_of_, {beads}, "time-scale species");
  in.get_vector_sized(tracks_, {beads}, "time-scale bead tracks");
  in.get_vector_sized(totals_, {species}, "time-scale totals");
  in.get_vector_sized(temperature_sum_, {species}, "time-scale temperatures");
}

}  // namespace syncseg::edmd
