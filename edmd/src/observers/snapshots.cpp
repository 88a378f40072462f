#include "syncseg/edmd/observers/snapshots.hpp"

#include <algorithm>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {

SnapshotObserver::SnapshotObserver(std::vector<double> times) : times_(std::move(times)) {
  for (double t : times_) core::require_non_negative("observe.snapshots.times", t);
  if (!std::is_sorted(times_.begin(), times_.end()))
    throw core::ParameterError("observe.snapshots.times", times_.empty() ? 0.0 : times_.front(), "ascending times");
}

double SnapshotObserver::next_sample() const {
  return next_ < times_.size() ? times_[next_] : core::kInf;
}

void SnapshotObserver::on_sample(const Simulation& sim) {
  Frame f;
  f.time = sim.sample_time(times_[next_]);
  f.beads.reserve(sim.size());
  for (std::uint32_t i = 0; i < sim.size(); ++i) f.beads.push_back(sim.bead(i));
  std::sort(f.beads.begin(), f.beads.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  frames_.push_back(std::move(f));
  ++next_;
}

void SnapshotObserver::save(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.put(std::uint64_t(next_));
  out.put(std::uint64_t(frames_.size()));
  for (const auto& f : frames_) {
    out.put(f.time);
    out.put_vector(f.beads);
  }
}

void SnapshotObserver::load(std::istream& stream) {
  BinaryReader in(stream);
  std::uint64_t next = 0, n = 0;
  in.get(next);
  in.get(n);
  if (n > times_.size() || next > times_.size()) throw std::runtime_error("checkpoint: snapshot frames do not match the scene");
  next_ = std::size_t(next);
  frames_.resize(std::size_t(n));
  for (auto& f : frames_) {
    in.get(f.time);
    in.get_vector(f.beads);
  }
}

}  // namespace syncseg::edmd
