#include "syncseg/edmd/observers/plate_phases.hpp"

#include <algorithm>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {

PlatePhaseObserver::PlatePhaseObserver(std::size_t species, int bins, double start) : bins_(bins), start_(start) {
  if (bins < 2) throw core::ParameterError("observe.plate_phases.bins", bins, ">= 2");
  core::require_non_negative("observe.plate_phases.start", start);
  counts_.assign(2 * species, std::vector<std::int64_t>(std::size_t(bins), 0));
}

void PlatePhaseObserver::on_plate(const PlateImpact& p) {
  if (p.time < start_) return;
  const int k = std::clamp(int(p.phase / core::kTwoPi * bins_), 0, bins_ - 1);
  ++counts_[2 * p.species + (p.plate == core::Plate::Top ? 1 : 0)][std::size_t(k)];
}

void PlatePhaseObserver::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  for (const auto& c : counts_) out.put_vector(c);
}

void PlatePhaseObserver::load(std::istream& stream) {
  BinaryReader in(stream);
  for (auto& c : counts_) {
    const std::size_t bins = c.size();
    in.get_vector_sized(c, {bins}, "plate-phase histogram");
  }
}

}  // namespace syncseg::edmd
