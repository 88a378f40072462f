// Checkpoints: the whole state in the one serializer's format, and its checks on load.
#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "syncseg/edmd/serialize.hpp"
#include "simulation_internal.hpp"

namespace syncseg::edmd {
namespace {

constexpr std::uint32_t kCheckpointMagic = 0x53594e43;  // "SYNC"
constexpr std::uint32_t kCheckpointVersion = 6;  // 2: the parameters' fingerprint; 3: cell slots;
                                                 // 4: riding beads held in pair collisions (new dynamics);
                                                 // 5: held collisions counted; 6: no TC across the gap

}  // namespace

void Simulation::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.put(kCheckpointMagic);
  out.put(kCheckpointVersion);
  out.put(fingerprint(params_));
  const std::uint64_t n = beads_.size();
  out.put(n);
  out.put(epoch_);
  out.put(now_);
  out.put(counters_);
  out.put_vector(beads_);
  out.put_vector(counter_);
  out.put_vector(id_);
  out.put_vector(species_);
  out.put_vector(motion_);
  grid_.save(out);
  out.put_vector(pending_);
  out.put_vector(last_plate_);
  std::ostringstream rng;
  rng << rng_;
  out.put_string(rng.str());
  if (!stream) throw std::runtime_error("checkpoint: write failed");
}

void Simulation::load(std::istream& stream) {
  BinaryReader in(stream);
  const auto magic = in.get<std::uint32_t>();
  const auto version = in.get<std::uint32_t>();
  if (magic != kCheckpointMagic || version != kCheckpointVersion)
    throw std::runtime_error("checkpoint: not a syncseg checkpoint of this version");
  const auto written_for = in.get<std::uint64_t>();
  const auto n = in.get<std::uint64_t>();
  if (n != beads_.size())
    throw std::runtime_error("checkpoint: " + std::to_string(n) + " beads, the scene has " + std::to_string(beads_.size()));
  if (written_for != fingerprint(params_))
    throw std::runtime_error("checkpoint: written for other parameters (one of " + field_names() +
                             " differs from the scene's)");
  in.get(epoch_);
  in.get(now_);
  in.get(counters_);
  in.get_vector(beads_);
  in.get_vector(counter_);
  in.get_vector(id_);
  in.get_vector(species_);
  in.get_vector(motion_);
  riding_ = std::count_if(motion_.begin(), motion_.end(), [](Motion m) { return m != Motion::Flying; });
  grid_.load(in);
  in.get_vector(pending_);
  in.get_vector(last_plate_);
  // Every array must match the scene (or the run would read past their ends).
  if (beads_.size() != n || counter_.size() != n || id_.size() != n || species_.size() != n ||
      motion_.size() != n || !grid_.fits(n) || pending_.size() != n || last_plate_.size() != n)
    throw std::runtime_error("checkpoint: corrupt (its arrays do not match the scene's " + std::to_string(n) +
                             " beads and " + std::to_string(grid_.cell_count()) + " cells)");
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool ok = species_[i] < n_species_ && std::uint8_t(motion_[i]) <= std::uint8_t(Motion::RidingTop) &&
                    std::uint8_t(last_plate_[i]) <= std::uint8_t(Motion::RidingTop) &&
                    (pending_[i].partner == kNoPartner || pending_[i].partner < n) && grid_.in_range(i);
    if (!ok) throw std::runtime_error("checkpoint: corrupt (bead " + std::to_string(i) + " does not fit the scene)");
  }
  if (!grid_.lists_consistent(n)) throw std::runtime_error("checkpoint: corrupt cell lists");
  const auto len = in.get<std::uint64_t>();
  if (len > 1 << 20) throw std::runtime_error("checkpoint: corrupt generator state");
  std::istringstream rng(in.get_bytes(std::size_t(len)));
  rng >> rng_;
  if (!rng) throw std::runtime_error("checkpoint: truncated");
  queue_.reset(n);
  for (std::uint32_t i = 0; i < n; ++i) schedule(i);
}

}  // namespace syncseg::edmd
