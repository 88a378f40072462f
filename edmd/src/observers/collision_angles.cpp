#include "syncseg/edmd/observers/collision_angles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {

void CollisionAngleOptions::validate() const {
  if (bins < 2) throw core::ParameterError("observe.collision_angles.bins", bins, ">= 2");
  core::require_non_negative("observe.collision_angles.start", start);
}

CollisionAngleObserver::CollisionAngleObserver(std::size_t species, CollisionAngleOptions options)
    : species_(species), options_(options) {
  options_.validate();
  const std::size_t pairs = species * (species + 1) / 2;
  counts_.assign(pairs, std::vector<std::int64_t>(std::size_t(options_.bins), 0));
  eff_sum_.assign(pairs, std::vector<double>(std::size_t(options_.bins), 0.0));
  eff_n_ = counts_;
  held_ = counts_;
  angle_sum_.assign(pairs, 0.0);
}

std::size_t CollisionAngleObserver::pair_index(std::size_t a, std::size_t b) const noexcept {
  if (a > b) std::swap(a, b);
  return a * species_ - a * (a - 1) / 2 + (b - a);
}

double CollisionAngleObserver::bin_centre(int k) const noexcept {
  return (k + 0.5) * 0.5 * core::kPi / options_.bins;
}

void CollisionAngleObserver::on_pair(const PairCollision& c) {
  if (c.time < options_.start) return;
  const std::size_t p = pair_index(c.species_i, c.species_j);
  const double theta = std::asin(std::min(1.0, std::abs(c.normal[2])));
  const int k = std::clamp(int(theta / (0.5 * core::kPi) * options_.bins), 0, options_.bins - 1);
  ++counts_[p][std::size_t(k)];
  angle_sum_[p] += theta;
  if (c.held) {
    ++held_[p][std::size_t(k)];
    return;
  }
  const auto horizontal = [](const double* v) { return v[0] * v[0] + v[1] * v[1]; };
  const double before = horizontal(c.vi_before) + horizontal(c.vj_before);
  const double after = horizontal(c.vi_after) + horizontal(c.vj_after);
  if (before > 0.0) {
    eff_sum_[p][std::size_t(k)] += after / before;
    ++eff_n_[p][std::size_t(k)];
  }
}

std::vector<double> CollisionAngleObserver::effective_restitution(std::size_t pair) const {
  std::vector<double> out(std::size_t(options_.bins));
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = eff_n_[pair][k] ? eff_sum_[pair][k] / double(eff_n_[pair][k]) : core::kNaN;
  return out;
}

std::int64_t CollisionAngleObserver::total(std::size_t pair) const {
  std::int64_t n = 0;
  for (auto c : counts_[pair]) n += c;
  return n;
}

std::int64_t CollisionAngleObserver::total_held(std::size_t pair) const {
  std::int64_t n = 0;
  for (auto c : held_[pair]) n += c;
  return n;
}

double CollisionAngleObserver::mean_angle(std::size_t pair) const {
  const std::int64_t n = total(pair);
  return n ? angle_sum_[pair] / double(n) : core::kNaN;
}

void CollisionAngleObserver::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  for (std::size_t p = 0; p < counts_.size(); ++p) {
    out.put_vector(counts_[p]);
    out.put_vector(eff_sum_[p]);
    out.put_vector(eff_n_[p]);
    out.put_vector(held_[p]);
  }
  out.put_vector(angle_sum_);
}

void CollisionAngleObserver::load(std::istream& stream) {
  BinaryReader in(stream);
  const std::size_t bins = std::size_t(options_.bins), pairs = counts_.size();
  for (std::size_t p = 0; p < pairs; ++p) {
    in.get_vector_sized(counts_[p], {bins}, "collision-angle histogram");
    in.get_vector_sized(eff_sum_[p], {bins}, "effective-restitution sums");
    in.get_vector_sized(eff_n_[p], {bins}, "effective-restitution counts");
    in.get_vector_sized(held_[p], {bins}, "held-collision histogram");
  }
  in.get_vector_sized(angle_sum_, {pairs}, "collision-angle sums");
}

}  // namespace syncseg::edmd
