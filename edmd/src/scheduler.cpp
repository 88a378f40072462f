#include "syncseg/edmd/scheduler.hpp"

#include <limits>

namespace syncseg::edmd {
namespace {
constexpr std::size_t kArity = 4;
}

void Scheduler::reset(std::size_t beads) {
  heap_.resize(beads);
  slot_.resize(beads);
  for (std::size_t i = 0; i < beads; ++i) {
    heap_[i] = {std::numeric_limits<double>::infinity(), std::uint32_t(i)};
    slot_[i] = std::uint32_t(i);
  }
}

void Scheduler::set(std::uint32_t i, double time) noexcept {
  const std::size_t k = slot_[i];
  const double old = heap_[k].time;
  heap_[k].time = time;
  if (time < old) sift_up(k);
  else sift_down(k);
}

void Scheduler::shift(double dt) noexcept {
  for (auto& e : heap_) e.time -= dt;
}

std::size_t Scheduler::bytes() const noexcept {
  return heap_.capacity() * sizeof(Entry) + slot_.capacity() * sizeof(std::uint32_t);
}

void Scheduler::sift_up(std::size_t k) noexcept {
  const Entry item = heap_[k];
  while (k > 0) {
    const std::size_t parent = (k - 1) / kArity;
    if (!before(item, heap_[parent])) break;
    heap_[k] = heap_[parent];
    slot_[heap_[k].bead] = std::uint32_t(k);
    k = parent;
  }
  heap_[k] = item;
  slot_[item.bead] = std::uint32_t(k);
}

void Scheduler::sift_down(std::size_t k) noexcept {
  const Entry item = heap_[k];
  const std::size_t n = heap_.size();
  while (true) {
    const std::size_t first = kArity * k + 1;
    if (first >= n) break;
    std::size_t best = first;
    const std::size_t last = first + kArity < n ? first + kArity : n;
    for (std::size_t c = first + 1; c < last; ++c)
      if (before(heap_[c], heap_[best])) best = c;
    if (!before(heap_[best], item)) break;
    heap_[k] = heap_[best];
    slot_[heap_[k].bead] = std::uint32_t(k);
    k = best;
  }
  heap_[k] = item;
  slot_[item.bead] = std::uint32_t(k);
}

}  // namespace syncseg::edmd
