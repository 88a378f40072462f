#pragma once
// Collision angles (the paper's Fig. 4): histograms of θ, the angle between the horizontal
// plane and the line of centres, for each pair of species (A-A, B-B, A-B, ...), and the
// effective horizontal restitution ε_eff(θ) = (horizontal kinetic energy of the pair after)
// / (before), averaged per θ bin (the inset). Only collisions at times >= `start` count.
// A collision with a bead riding a plate (PairCollision::held) counts in θ's histogram, and
// apart per bin, but not in ε_eff: the plate takes part of its impulse, so its energy ratio
// is not the two-bead law the inset shows.

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

struct CollisionAngleOptions {
  int bins = 45;         ///< over θ in [0, π/2]
  double start = 0.0;    ///< ignore collisions before this time
  void validate() const;
};

class CollisionAngleObserver : public Observer {
 public:
  CollisionAngleObserver(std::size_t species, CollisionAngleOptions options);
  bool wants_pairs() const override { return true; }
  void on_pair(const PairCollision& c) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  /// Index of the unordered species pair (a <= b) in the tables below.
  std::size_t pair_index(std::size_t a, std::size_t b) const noexcept;
  std::size_t pairs() const noexcept { return counts_.size(); }
  int bins() const noexcept { return options_.bins; }
  double bin_centre(int k) const noexcept;
  const std::vector<std::int64_t>& counts(std::size_t pair) const { return counts_[pair]; }
  /// Of counts(pair), the collisions with a bead held by its plate, per bin.
  const std::vector<std::int64_t>& held(std::size_t pair) const { return held_[pair]; }
  std::int64_t total_held(std::size_t pair) const;
  /// Mean ε_eff per θ bin over the free (not held) collisions (NaN where none had
  /// horizontal energy to compare).
  std::vector<double> effective_restitution(std::size_t pair) const;
  /// Mean θ of a pair class.
  double mean_angle(std::size_t pair) const;
  std::int64_t total(std::size_t pair) const;

 private:
  std::size_t species_;
  CollisionAngleOptions options_;
  std::vector<std::vector<std::int64_t>> counts_;
  std::vector<std::vector<std::int64_t>> held_;
  std::vector<std::vector<double>> eff_sum_;
  std::vector<std::vector<std::int64_t>> eff_n_;
  std::vector<double> angle_sum_;
};

}  // namespace syncseg::edmd
