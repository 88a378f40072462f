#pragma once
// The event queue: one key per bead (the time of its earliest pending event), in an
// indexed 4-ary min-heap whose entries carry their keys, so a sift compares contiguous
// memory (ties broken by bead index: runs are deterministic). Updating a bead's key is
// O(log N). Events that became stale because a partner changed course are not searched
// for and removed: they are recognised by the partner's collision counter when they come
// up (lazy invalidation).

#include <cstdint>
#include <vector>

namespace syncseg::edmd {

class Scheduler {
 public:
  void reset(std::size_t beads);
  /// Set bead i's key and restore the heap.
  void set(std::uint32_t i, double time) noexcept;
  std::uint32_t top() const noexcept { return heap_[0].bead; }
  double top_time() const noexcept { return heap_[0].time; }
  double time(std::uint32_t i) const noexcept { return heap_[slot_[i]].time; }
  std::size_t size() const noexcept { return heap_.size(); }
  /// Shift every key by -dt (the simulation clock's rebase); the order is unchanged.
  void shift(double dt) noexcept;
  std::size_t bytes() const noexcept;

 private:
  struct Entry {
    double time;
    std::uint32_t bead;
  };
  static bool before(const Entry& a, const Entry& b) noexcept {
    return a.time < b.time || (a.time == b.time && a.bead < b.bead);
  }
  void sift_up(std::size_t k) noexcept;
  void sift_down(std::size_t k) noexcept;

  std::vector<Entry> heap_;
  std::vector<std::uint32_t> slot_;  // slot_[i]: position of bead i in heap_
};

}  // namespace syncseg::edmd
