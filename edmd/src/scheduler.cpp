#include "syncseg/edmd/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "syncseg/core/constants.hpp"

namespace syncseg::edmd {
namespace {
constexpr std::size_t kArity = 4;
// Keys per bucket at a rebuild: the heap stays a few entries deep.
constexpr std::size_t kKeysPerBucket = 16;
// The calendar spans this many median lead times: with roughly exponential leads, ~94 %
// of the keys fall inside it; the rest wait in the overflow array until the next rebuild.
constexpr double kHorizonLeads = 4.0;
// A heap this large after as many updates as there are beads means the calendar no
// longer fits the keys (or there is none yet): lay it out anew.
constexpr std::size_t kLargeHeap = 64;
// A bucket that once took a crowd of keys (beads in phase with the plates hit them together)
// gives its memory back at the next layout if it holds more than this many entries' room.
constexpr std::size_t kKeptCapacity = 4 * kKeysPerBucket;
}  // namespace

void Scheduler::reset(std::size_t beads) {
  place_.resize(beads);
  heap_.clear();
  for (auto& b : buckets_) b.clear();
  overflow_.clear();
  never_.clear();
  buckets_in_use_ = 0;
  current_ = 0;
  updates_since_rebuild_ = 0;
  for (std::size_t i = 0; i < beads; ++i) bin_push(kNeverBin, {core::kInf, std::uint32_t(i)});
}

std::uint32_t Scheduler::bin_of(double time) const noexcept {
  if (time == core::kInf) return kNeverBin;
  if (buckets_in_use_ == 0) return kHeap;
  const double x = (time - origin_) * inverse_width_;  // monotone in time: the order is kept
  if (!(x < double(buckets_in_use_))) return kOverflow;
  if (x < double(current_ + 1)) return kHeap;  // the current bucket, or (never in a run) earlier
  return std::uint32_t(x);
}

const std::vector<Scheduler::Entry>& Scheduler::bin(std::uint32_t b) const noexcept {
  if (b == kOverflow) return overflow_;
  if (b == kNeverBin) return never_;
  return buckets_[b];
}

std::vector<Scheduler::Entry>& Scheduler::bin(std::uint32_t b) noexcept {
  return const_cast<std::vector<Entry>&>(std::as_const(*this).bin(b));
}

void Scheduler::bin_push(std::uint32_t b, Entry e) noexcept {
  auto& v = bin(b);
  place_[e.bead] = {b, std::uint32_t(v.size())};
  v.push_back(e);
}

void Scheduler::bin_erase(std::uint32_t b, std::uint32_t pos) noexcept {
  auto& v = bin(b);
  const Entry last = v.back();
  v.pop_back();
  if (pos < v.size()) {
    v[pos] = last;
    place_[last.bead].pos = pos;
  }
}

void Scheduler::set(std::uint32_t i, double time) noexcept {
  const Place p = place_[i];
  const std::uint32_t target = bin_of(time);
  if (p.bin == kHeap) {
    if (target == kHeap) {
      heap_update(p.pos, time);
    } else {
      heap_erase(p.pos);
      bin_push(target, {time, i});
    }
  } else {
    bin_erase(p.bin, p.pos);
    if (target == kHeap) heap_push({time, i});
    else bin_push(target, {time, i});
  }
  if (heap_.empty()) advance();
  if (++updates_since_rebuild_ >= place_.size() && heap_.size() > kLargeHeap) rebuild();
}

std::uint32_t Scheduler::top() const noexcept {
  if (!heap_.empty()) return heap_[0].bead;
  // Every key is infinite: the lowest index.
  std::uint32_t best = 0xffffffffu;
  for (const Entry& e : never_) best = std::min(best, e.bead);
  return never_.empty() ? 0 : best;
}

double Scheduler::top_time() const noexcept { return heap_.empty() ? core::kInf : heap_[0].time; }

double Scheduler::time(std::uint32_t i) const noexcept {
  const Place p = place_[i];
  return p.bin == kHeap ? heap_[p.pos].time : bin(p.bin)[p.pos].time;
}

void Scheduler::shift(double dt) noexcept {
  for (auto& e : heap_) e.time -= dt;
  for (std::size_t b = current_ + 1; b < buckets_in_use_; ++b)
    for (auto& e : buckets_[b]) e.time -= dt;
  for (auto& e : overflow_) e.time -= dt;
  rebuild();  // the buckets are laid out on the shifted keys
}

void Scheduler::advance() noexcept {
  while (heap_.empty()) {
    if (current_ + 1 < buckets_in_use_) {
      ++current_;
      if (buckets_[current_].empty()) continue;
      heap_.swap(buckets_[current_]);
      heapify();
    } else {
      if (!overflow_.empty()) rebuild();  // the calendar ran out
      return;
    }
  }
}

void Scheduler::rebuild() noexcept {
  std::vector<Entry> all;  // every finite key, for the new layout
  all.reserve(place_.size() - never_.size());
  all.insert(all.end(), heap_.begin(), heap_.end());
  heap_.clear();
  for (std::size_t b = 0; b < buckets_in_use_; ++b) {
    all.insert(all.end(), buckets_[b].begin(), buckets_[b].end());
    buckets_[b].clear();
  }
  all.insert(all.end(), overflow_.begin(), overflow_.end());
  overflow_.clear();
  for (auto& b : buckets_)
    if (b.capacity() > kKeptCapacity) std::vector<Entry>().swap(b);
  if (overflow_.capacity() > kKeptCapacity + all.size() / 8) std::vector<Entry>().swap(overflow_);
  if (heap_.capacity() > kKeptCapacity + all.size() / 8) std::vector<Entry>().swap(heap_);
  updates_since_rebuild_ = 0;
  current_ = 0;
  buckets_in_use_ = 0;
  if (never_.capacity() > 2 * never_.size() + 64) never_.shrink_to_fit();  // all of them after reset()
  const std::size_t m = all.size();  // finite keys only: infinite ones stay in never_
  if (m == 0) return;
  double earliest = core::kInf;
  for (const Entry& e : all) earliest = std::min(earliest, e.time);
  auto median = all.begin() + std::ptrdiff_t(m / 2);
  std::nth_element(all.begin(), median, all.end(),
                   [](const Entry& a, const Entry& b) { return a.time < b.time; });
  const double lead = median->time - earliest;
  const std::size_t buckets = std::max<std::size_t>(1, m / kKeysPerBucket);
  const double inverse = double(buckets) / (kHorizonLeads * lead);
  if (buckets > 1 && lead > 0.0 && std::isfinite(inverse) && std::isfinite(earliest)) {
    buckets_in_use_ = buckets;
    if (buckets_.size() < buckets) buckets_.resize(buckets);
    origin_ = earliest;
    inverse_width_ = inverse;
  }
  for (const Entry& e : all) {
    const std::uint32_t b = bin_of(e.time);
    if (b == kHeap) heap_.push_back(e);
    else bin_push(b, e);
  }
  heapify();
  if (heap_.empty()) advance();
}

void Scheduler::heapify() noexcept {
  for (std::size_t k = 0; k < heap_.size(); ++k) place_[heap_[k].bead] = {kHeap, std::uint32_t(k)};
  if (heap_.size() < 2) return;
  for (std::size_t k = (heap_.size() - 2) / kArity + 1; k-- > 0;) sift_down(k);
}

void Scheduler::heap_push(Entry e) noexcept {
  heap_.push_back(e);
  sift_up(heap_.size() - 1);
}

void Scheduler::heap_erase(std::size_t k) noexcept {
  const Entry last = heap_.back();
  heap_.pop_back();
  if (k == heap_.size()) return;
  const Entry removed = heap_[k];
  put(k, last);
  if (before(last, removed)) sift_up(k);
  else sift_down(k);
}

void Scheduler::heap_update(std::size_t k, double time) noexcept {
  const double old = heap_[k].time;
  heap_[k].time = time;
  if (time < old) sift_up(k);
  else sift_down(k);
}

std::size_t Scheduler::bytes() const noexcept {
  std::size_t total = place_.capacity() * sizeof(Place) + buckets_.capacity() * sizeof(std::vector<Entry>);
  total += (heap_.capacity() + overflow_.capacity() + never_.capacity()) * sizeof(Entry);
  for (const auto& b : buckets_) total += b.capacity() * sizeof(Entry);
  return total;
}

void Scheduler::sift_up(std::size_t k) noexcept {
  const Entry item = heap_[k];
  while (k > 0) {
    const std::size_t parent = (k - 1) / kArity;
    if (!before(item, heap_[parent])) break;
    put(k, heap_[parent]);
    k = parent;
  }
  put(k, item);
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
    put(k, heap_[best]);
    k = best;
  }
  put(k, item);
}

}  // namespace syncseg::edmd
