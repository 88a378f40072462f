#include "syncseg/edmd/cells.hpp"

#include <numeric>

#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {

CellGrid::CellGrid(int dims, double box, std::size_t beads) : dims_(dims) {
  // For every offset d of a partner's cell, the cells of the union of the two beads'
  // neighbourhoods, as offsets from the first bead's cell, with membership bits.
  union_offsets_.assign(27, {});
  const int zr = dims_ == 3 ? 1 : 0;
  for (int dz = -zr; dz <= zr; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        auto& table = union_offsets_[std::size_t((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1))];
        for (int oz = std::min(-zr, dz - zr); oz <= std::max(zr, dz + zr); ++oz)
          for (int oy = std::min(-1, dy - 1); oy <= std::max(1, dy + 1); ++oy)
            for (int ox = std::min(-1, dx - 1); ox <= std::max(1, dx + 1); ++ox) {
              const bool near_a = std::abs(ox) <= 1 && std::abs(oy) <= 1 && std::abs(oz) <= zr;
              const bool near_b = std::abs(ox - dx) <= 1 && std::abs(oy - dy) <= 1 && std::abs(oz - dz) <= zr;
              if (near_a || near_b)
                table.push_back({std::int8_t(ox), std::int8_t(oy), std::int8_t(oz),
                                 std::uint8_t((near_a ? 1 : 0) | (near_b ? 2 : 0))});
            }
      }
  n_ = int(std::floor(box));  // side >= 1 diameter: contacts only between neighbouring cells
  size_ = box / n_;
  const std::size_t cells = cell_count();
  slots_.assign(cells * kSlots, 0);
  count_.assign(cells, 0);
  coord_.assign(3 * beads, 0);
}

std::vector<std::uint32_t> CellGrid::cell_order() const {
  const std::size_t n = coord_.size() / 3;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Z-order (Morton) of the cell coordinates: a 3 x 3 (x 3) block of cells then lies in a
  // few nearby stretches of memory, in every direction, not only along x (measured: +50 %
  // collisions per second at N = 10^5 over plain cell order).
  auto spread = [](std::uint64_t v, int dims) {
    std::uint64_t out = 0;
    for (int b = 0; b < 21; ++b) out |= ((v >> b) & 1u) << (dims * b);
    return out;
  };
  std::vector<std::uint64_t> key(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    key[i] = spread(std::uint64_t(coord_[3 * i]), dims_) | (spread(std::uint64_t(coord_[3 * i + 1]), dims_) << 1);
    if (dims_ == 3) key[i] |= spread(std::uint64_t(coord_[3 * i + 2]), 3) << 2;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

std::size_t CellGrid::renumber(const std::vector<std::uint32_t>& order) {
  const std::vector<std::int32_t> old = coord_;
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t a = 0; a < 3; ++a) coord_[3 * k + a] = old[3 * std::size_t(order[k]) + a];
  std::fill(count_.begin(), count_.end(), std::uint8_t(0));
  spill_.clear();
  std::size_t crowded = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (!insert(std::uint32_t(k))) ++crowded;
  return crowded;
}

void CellGrid::save(BinaryWriter& out) const {
  out.put_vector(coord_);
  // Cell contents in order (their order decides ties between equal predictions).
  out.put_vector(slots_);
  out.put_vector(count_);
  out.put_vector(spill_);
}

void CellGrid::load(BinaryReader& in) {
  in.get_vector(coord_);
  in.get_vector(slots_);
  in.get_vector(count_);
  in.get_vector(spill_);
}

bool CellGrid::fits(std::size_t beads) const noexcept {
  const std::size_t cells = cell_count();
  return coord_.size() == 3 * beads && count_.size() == cells && slots_.size() == cells * kSlots &&
         spill_.size() <= beads;
}

bool CellGrid::in_range(std::uint32_t i) const noexcept {
  bool ok = true;
  for (int a = 0; a < 3; ++a) ok = ok && coord_[3 * i + a] >= 0 && coord_[3 * i + a] < (a < dims_ ? n_ : 1);
  return ok;
}

bool CellGrid::lists_consistent(std::size_t beads) const {
  std::vector<std::uint8_t> seen(beads, 0);
  auto place = [&](std::size_t c, std::uint32_t k) {
    if (k >= beads || seen[k] || std::size_t(cell_of(k)) != c) return false;
    seen[k] = 1;
    return true;
  };
  const std::size_t cells = count_.size();
  for (std::size_t c = 0; c < cells; ++c) {
    if (in_slots(c) > kSlots) return false;
    for (int k = 0; k < in_slots(c); ++k)
      if (!place(c, slots_[c * kSlots + std::size_t(k)])) return false;
  }
  for (const Spilled& x : spill_) {
    if (x.cell < 0 || std::size_t(x.cell) >= cells || count_[std::size_t(x.cell)] != (kSlots | kSpilled)) return false;
    if (!place(std::size_t(x.cell), x.bead)) return false;
  }
  return std::count(seen.begin(), seen.end(), std::uint8_t(1)) == std::ptrdiff_t(beads);
}

std::size_t CellGrid::bytes() const noexcept {
  return slots_.size() * sizeof(std::uint32_t) + count_.size() + coord_.size() * sizeof(std::int32_t) +
         spill_.capacity() * sizeof(Spilled);
}

}  // namespace syncseg::edmd
