#pragma once
// Plate phases at bead-plate impacts, per species and plate (the many-bead Fig. 3).

#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd {

class PlatePhaseObserver : public Observer {
 public:
  PlatePhaseObserver(std::size_t species, int bins, double start);
  bool wants_plates() const override { return true; }
  void on_plate(const PlateImpact& p) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  int bins() const noexcept { return bins_; }
  /// counts(species, plate)[bin], bins over [0, 2π)
  const std::vector<std::int64_t>& counts(std::size_t species, core::Plate plate) const {
    return counts_[2 * species + (plate == core::Plate::Top ? 1 : 0)];
  }

 private:
  int bins_;
  double start_;
  std::vector<std::vector<std::int64_t>> counts_;
};

}  // namespace syncseg::edmd
