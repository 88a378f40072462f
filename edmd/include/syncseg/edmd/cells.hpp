#pragma once
// The cell grid of the event-driven simulator: x-y cells for the bilayer (its gap is
// thinner than two beads, so no z cells), x-y-z cells for the periodic cube. Cells are at
// least one diameter wide (floor(L) per axis), so a bead can touch only beads of the 3 x 3
// (x 3) cells around its own, and it must be rescanned only when it crosses into another.
//
// Each cell holds its beads in kSlots fixed slots (16 bytes) and a count: a scan copies
// the slots of every cell it needs without branching on how many beads each holds (cells
// of the cube hold 0.5 on average, so linked lists mispredict at almost every cell). Beads
// beyond a cell's slots (rare: a cube cell of side ~1 holds at most 8 hard spheres, and 5
// or more with probability ~1e-4) wait in a spill list, and the cell's count carries a flag
// so that scans read them too.
//
// Beads are numbered 0..n-1 by the caller; the grid keeps each one's cell coordinates. The
// member functions the event loop calls are defined here, inline: they are its hot path.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "syncseg/edmd/kernels.hpp"

namespace syncseg::edmd {

class BinaryReader;
class BinaryWriter;

class CellGrid {
 public:
  static constexpr int kSlots = 4;
  static constexpr std::uint8_t kSpilled = 0x80;    ///< flag in a count: the cell has beads in spill
  static constexpr std::size_t kMaxSpillFast = 64;  ///< beyond this, scans should take the general path
  static constexpr int kMaxNeighbourhood = 27;      ///< cells around a bead's, its own included (3D)
  static constexpr int kUnionCells = 54;            ///< cells around either of two beads in adjacent cells (3D)

  struct Spilled {
    std::int32_t cell;
    std::uint32_t bead;
  };
  /// A cell of the union of two beads' neighbourhoods, as an offset from the first bead's.
  struct UnionCell {
    std::int8_t dx, dy, dz;
    std::uint8_t mask;  ///< bit 0: in the first bead's neighbourhood, bit 1: in the second's
  };
  /// When and how a bead leaves its cell: the earliest exit over the grid's axes.
  struct Exit {
    double time = kNever;
    std::uint8_t axis = 0;
    std::int8_t direction = 0;  ///< +1 or -1 along `axis`
  };

  CellGrid() = default;
  /// An empty grid of floor(box) cells per axis over [0, box)^dims (dims 2 or 3), with
  /// room for `beads` beads' coordinates (all in cell 0 until placed).
  CellGrid(int dims, double box, std::size_t beads);

  int dims() const noexcept { return dims_; }
  int per_axis() const noexcept { return n_; }
  double side() const noexcept { return size_; }
  std::size_t cell_count() const noexcept { return std::size_t(n_) * n_ * (dims_ == 3 ? n_ : 1); }
  std::size_t spilled() const noexcept { return spill_.size(); }

  int index(int cx, int cy, int cz) const noexcept { return (cz * n_ + cy) * n_ + cx; }
  int wrap(int c) const noexcept { return c < 0 ? c + n_ : (c >= n_ ? c - n_ : c); }
  int coord(std::uint32_t i, int axis) const noexcept { return coord_[3 * std::size_t(i) + std::size_t(axis)]; }
  int cell_of(std::uint32_t i) const noexcept {
    return index(coord_[3 * i], coord_[3 * i + 1], dims_ == 3 ? coord_[3 * i + 2] : 0);
  }
  /// Beads in cell c's slots (the spilled ones not counted).
  int in_slots(std::size_t c) const noexcept { return count_[c] & ~kSpilled; }

  /// Sets bead i's cell from its position (inside the box; a rounding outside is clamped).
  /// It is not in the cell's list until insert().
  void place(std::uint32_t i, double x, double y, double z) noexcept {
    const double pos[3] = {x, y, z};
    for (int a = 0; a < dims_; ++a) coord_[3 * i + a] = std::clamp(int(std::floor(pos[a] / size_)), 0, n_ - 1);
  }
  /// Adds bead i to its cell's list; false when it had to wait in spill (the cell was full).
  bool insert(std::uint32_t i) {
    const std::size_t c = std::size_t(cell_of(i));
    const int m = in_slots(c);
    if (m < kSlots) {
      slots_[c * kSlots + std::size_t(m)] = i;
      ++count_[c];
      return true;
    }
    spill_.push_back({std::int32_t(c), i});
    count_[c] |= kSpilled;
    return false;
  }
  void remove(std::uint32_t i) {
    const std::size_t c = std::size_t(cell_of(i));
    std::uint32_t* s = &slots_[c * kSlots];
    const int m = in_slots(c);
    bool found = false;
    for (int k = 0; k < m && !found; ++k) {
      if (s[k] != i) continue;
      found = true;
      s[k] = s[m - 1];
      --count_[c];
      if (count_[c] & kSpilled)  // a waiting bead takes the slot
        for (auto it = spill_.begin(); it != spill_.end(); ++it)
          if (std::size_t(it->cell) == c) {
            s[in_slots(c)] = it->bead;
            ++count_[c];
            spill_.erase(it);
            break;
          }
    }
    if (!found)
      for (auto it = spill_.begin(); it != spill_.end(); ++it)
        if (std::size_t(it->cell) == c && it->bead == i) {
          spill_.erase(it);
          break;
        }
    if (count_[c] & kSpilled) {
      const bool more = std::any_of(spill_.begin(), spill_.end(), [c](const Spilled& x) { return std::size_t(x.cell) == c; });
      if (!more) count_[c] &= std::uint8_t(~kSpilled);
    }
  }
  /// Moves bead i (already removed from its cell's list) one cell along `axis` in
  /// `direction` (+1 or -1), periodically; returns the wrap its coordinate along that axis
  /// needs: -1 when it left the box through the top (position - box), +1 through the
  /// bottom (position + box), 0 else. It is not in the new cell's list until insert().
  int step(std::uint32_t i, int axis, int direction) noexcept {
    int& c = coord_[3 * i + std::size_t(axis)];
    c += direction;
    if (c >= n_) {
      c = 0;
      return -1;
    }
    if (c < 0) {
      c = n_ - 1;
      return 1;
    }
    return 0;
  }

  void prefetch(int c) const noexcept {
    __builtin_prefetch(&slots_[std::size_t(c) * kSlots]);
    __builtin_prefetch(&count_[std::size_t(c)]);
  }
  void prefetch_coord(std::uint32_t i) const noexcept { __builtin_prefetch(&coord_[3 * std::size_t(i)]); }
  /// Copies cell c's beads to `out` (which must have room for kSlots plus every spilled
  /// bead) and returns how many there are. The kSlots slots are copied whatever the count.
  int gather(int c, std::uint32_t* out) const noexcept {
    const std::size_t cell = std::size_t(c);
    std::memcpy(out, &slots_[cell * kSlots], sizeof(std::uint32_t) * kSlots);
    int m = in_slots(cell);
    if (count_[cell] & kSpilled) [[unlikely]]
      for (const Spilled& x : spill_)
        if (std::size_t(x.cell) == cell) out[m++] = x.bead;
    return m;
  }
  template <class F>
  void for_each_in(int c, F&& f) const {
    const std::size_t cell = std::size_t(c);
    const std::uint32_t* s = &slots_[cell * kSlots];
    for (int k = 0; k < in_slots(cell); ++k) f(s[k]);
    if (count_[cell] & kSpilled)
      for (const Spilled& x : spill_)
        if (std::size_t(x.cell) == cell) f(x.bead);
  }

  /// The cells around bead i's, its own included (9 in 2D, 27 in 3D), into `cells`
  /// (room for kMaxNeighbourhood); returns their count.
  int neighbourhood(std::uint32_t i, int* cells) const noexcept {
    const int cx = coord_[3 * i], cy = coord_[3 * i + 1], cz = coord_[3 * i + 2];
    const int xs[3] = {wrap(cx - 1), cx, wrap(cx + 1)};
    const int ys[3] = {wrap(cy - 1), cy, wrap(cy + 1)};
    int n = 0;
    if (dims_ == 2) {
      for (const int y : ys)
        for (const int x : xs) cells[n++] = index(x, y, 0);
    } else {
      const int zs[3] = {wrap(cz - 1), cz, wrap(cz + 1)};
      for (const int z : zs)
        for (const int y : ys)
          for (const int x : xs) cells[n++] = index(x, y, z);
    }
    return n;
  }
  /// The cells of the union of the neighbourhoods of beads i and j (in the same or
  /// adjacent cells) into `cells` (room for kUnionCells), their slots prefetched; `table`
  /// tells each one's membership. Returns their count.
  int pair_union(std::uint32_t i, std::uint32_t j, int* cells, const std::vector<UnionCell>*& table) const noexcept {
    const int ci[3] = {coord_[3 * i], coord_[3 * i + 1], coord_[3 * i + 2]};
    int d[3] = {0, 0, 0};
    for (int ax = 0; ax < dims_; ++ax) {
      int off = coord_[3 * j + ax] - ci[ax];
      if (off > 1) off -= n_;
      if (off < -1) off += n_;
      d[ax] = std::clamp(off, -1, 1);  // colliding beads sit in the same or adjacent cells
    }
    // Offsets from i's cell with a membership mask, tabulated once per offset d of j's
    // cell (27 in 3D, 9 in 2D).
    table = &union_offsets_[std::size_t((d[2] + 1) * 9 + (d[1] + 1) * 3 + (d[0] + 1))];
    int n = 0;
    for (const UnionCell& u : *table) {
      const int c = index(wrap(ci[0] + u.dx), wrap(ci[1] + u.dy), dims_ == 3 ? wrap(ci[2] + u.dz) : 0);
      prefetch(c);  // all in flight together (at N = 10^6 they miss the cache)
      cells[n++] = c;
    }
    return n;
  }
  /// When bead i, at `pos` moving at `vel` at time t (straight along the grid's axes),
  /// leaves its cell: the earliest axis (the first of equal times).
  Exit next_exit(std::uint32_t i, double t, const double* pos, const double* vel) const noexcept {
    Exit e;
    for (int a = 0; a < dims_; ++a) {
      const int c = coord_[3 * i + a];
      const double at = t + cell_exit_time(pos[a], vel[a], c * size_, (c + 1) * size_);
      if (at < e.time) {
        e.time = at;
        e.axis = std::uint8_t(a);
        e.direction = std::int8_t(vel[a] > 0.0 ? 1 : -1);
      }
    }
    return e;
  }

  /// The beads in Z-order (Morton order) of their cells, ties in bead order: stored so,
  /// a 3 x 3 (x 3) block of cells lies in a few nearby stretches of memory.
  std::vector<std::uint32_t> cell_order() const;
  /// Renumbers the beads (new bead k is old bead order[k]) and lists them again in that
  /// order; returns how many had to wait in spill.
  std::size_t renumber(const std::vector<std::uint32_t>& order);

  /// Coordinates, slots, counts and spill, in that order (each size-prefixed).
  void save(BinaryWriter& out) const;
  /// What save() wrote; check fits() and lists_consistent() before use.
  void load(BinaryReader& in);
  /// The arrays are sized for `beads` beads and this grid's cells.
  bool fits(std::size_t beads) const noexcept;
  /// Bead i's coordinates lie in the grid (unused axes 0).
  bool in_range(std::uint32_t i) const noexcept;
  /// Every one of `beads` beads is listed exactly once, in the cell its coordinates name.
  bool lists_consistent(std::size_t beads) const;

  std::size_t bytes() const noexcept;

 private:
  int dims_ = 2;
  int n_ = 3;          // cells per axis
  double size_ = 1.0;  // cell side
  std::vector<std::uint32_t> slots_;  // kSlots per cell; the first in_slots(c) are cell c's beads
  std::vector<std::uint8_t> count_;   // beads in the slots, | kSpilled if more wait in spill
  std::vector<Spilled> spill_;        // beads of full cells
  std::vector<std::int32_t> coord_;   // 3 per bead
  std::vector<std::vector<UnionCell>> union_offsets_;  // by the partner's cell offset
};

}  // namespace syncseg::edmd
