#pragma once
// Particle snapshots at chosen times (the paper's Fig. 5): every bead's species, position,
// velocity and id. Kept in memory (a few frames); tools/ writes them as extended XYZ and PNG.

#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

struct Frame {
  double time = 0.0;
  std::vector<Simulation::BeadView> beads;  ///< sorted by id
};

class SnapshotObserver : public Observer {
 public:
  /// `times` absolute, ascending; times already past are taken at the first sample.
  explicit SnapshotObserver(std::vector<double> times);
  double next_sample() const override;
  void on_sample(const Simulation& sim) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  const std::vector<Frame>& frames() const noexcept { return frames_; }

 private:
  std::vector<double> times_;
  std::size_t next_ = 0;
  std::vector<Frame> frames_;
};

}  // namespace syncseg::edmd
