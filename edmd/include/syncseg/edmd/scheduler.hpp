#pragma once
// The event queue: one key per bead (the time of its earliest pending event), ordered by
// time with ties broken by bead index (runs are deterministic).
//
// A calendar of time buckets in front of a small indexed 4-ary heap. The heap holds only
// the keys of the current bucket (a few beads); later buckets are unsorted arrays, where
// a key is put or taken in O(1) without touching the rest; keys beyond the calendar's
// horizon wait in an overflow array, and infinite keys in a never array. When the heap
// runs dry, the next non-empty bucket is heapified; when the calendar runs out, it is
// rebuilt around the keys then pending (bucket width from their median lead time). A
// bucket is a monotone function of the key, so the order popped is exactly the (time,
// bead) order a single heap gives: only the memory touched differs (a heap of 10^6 keys
// costs ~10 dependent cache misses per update). Events that became stale because a
// partner changed course are not searched for and removed: they are recognised by the
// partner's collision counter when they come up (lazy invalidation).

#include <cstdint>
#include <vector>

namespace syncseg::edmd {

class Scheduler {
 public:
  /// `beads` keys, all infinite.
  void reset(std::size_t beads);
  /// Set bead i's key.
  void set(std::uint32_t i, double time) noexcept;
  /// The bead with the earliest key (the lowest index among equal keys).
  std::uint32_t top() const noexcept;
  double top_time() const noexcept;
  double time(std::uint32_t i) const noexcept;
  /// Up to `max` beads whose keys come soon after the top's (the heap's entries after its
  /// root, all in the current bucket; not in order), for prefetching their data.
  std::size_t upcoming(std::uint32_t* out, std::size_t max) const noexcept {
    std::size_t n = 0;
    for (std::size_t k = 1; k < heap_.size() && n < max; ++k) out[n++] = heap_[k].bead;
    return n;
  }
  /// Start loading bead i's place in the queue, which its next set() reads.
  void prefetch(std::uint32_t i) const noexcept { __builtin_prefetch(&place_[i]); }
  /// Then (once the place has loaded) its entry in a bucket and the bucket's last entry,
  /// which set() moves into the hole.
  void prefetch_entry(std::uint32_t i) const noexcept {
    const Place p = place_[i];
    if (p.bin >= buckets_.size()) return;  // the heap, the overflow, the never array
    const std::vector<Entry>& b = buckets_[p.bin];
    if (p.pos >= b.size()) return;
    __builtin_prefetch(&b[p.pos]);
    __builtin_prefetch(&b.back());
  }
  std::size_t size() const noexcept { return place_.size(); }
  /// Shift every key by -dt (the simulation clock's rebase); the order is unchanged.
  void shift(double dt) noexcept;
  /// Re-lay the calendar around the keys now pending (also done by shift() and when the
  /// calendar runs out, and after as many updates as there are beads if the heap holds
  /// too many keys, e.g. after reset()).
  void rebuild() noexcept;
  std::size_t bytes() const noexcept;

 private:
  struct Entry {
    double time;
    std::uint32_t bead;
  };
  struct Place {
    std::uint32_t bin;  ///< a bucket index, or kHeap, kOverflow, kNeverBin
    std::uint32_t pos;  ///< index within it
  };
  static constexpr std::uint32_t kHeap = 0xffffffffu;
  static constexpr std::uint32_t kOverflow = 0xfffffffeu;
  static constexpr std::uint32_t kNeverBin = 0xfffffffdu;

  static bool before(const Entry& a, const Entry& b) noexcept {
    return a.time < b.time || (a.time == b.time && a.bead < b.bead);
  }
  std::uint32_t bin_of(double time) const noexcept;
  std::vector<Entry>& bin(std::uint32_t b) noexcept;  // a bucket, the overflow or the never array
  const std::vector<Entry>& bin(std::uint32_t b) const noexcept;
  void bin_push(std::uint32_t b, Entry e) noexcept;
  void bin_erase(std::uint32_t b, std::uint32_t pos) noexcept;
  void heap_push(Entry e) noexcept;
  void heap_erase(std::size_t k) noexcept;
  void heap_update(std::size_t k, double time) noexcept;
  void heapify() noexcept;
  void advance() noexcept;  // refill an empty heap from the next bucket (or rebuild)
  void sift_up(std::size_t k) noexcept;
  void sift_down(std::size_t k) noexcept;
  void put(std::size_t k, Entry e) noexcept {
    heap_[k] = e;
    place_[e.bead] = {kHeap, std::uint32_t(k)};
  }

  std::vector<Place> place_;             // per bead
  std::vector<Entry> heap_;              // the current bucket
  std::vector<std::vector<Entry>> buckets_;
  std::vector<Entry> overflow_, never_;
  std::size_t buckets_in_use_ = 0;       // 0: no calendar (every finite key in the heap)
  std::size_t current_ = 0;              // the bucket the heap holds
  double origin_ = 0.0, inverse_width_ = 0.0;
  std::size_t updates_since_rebuild_ = 0;
};

}  // namespace syncseg::edmd
