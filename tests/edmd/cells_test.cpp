// CellGrid, with known answers: which cell a position falls in, neighbourhoods across the
// periodic boundaries, the union of two beads' neighbourhoods, cell exit times, slots and
// spill, Morton order, and the checks a loaded grid must pass.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

#include "syncseg/edmd/cells.hpp"
#include "syncseg/edmd/serialize.hpp"

using namespace syncseg::edmd;

namespace {

std::vector<std::uint32_t> beads_in(const CellGrid& g, int c) {
  std::vector<std::uint32_t> out;
  g.for_each_in(c, [&](std::uint32_t k) { out.push_back(k); });
  std::sort(out.begin(), out.end());
  return out;
}

std::set<int> neighbourhood_of(const CellGrid& g, std::uint32_t i) {
  int cells[CellGrid::kMaxNeighbourhood];
  const int n = g.neighbourhood(i, cells);
  return std::set<int>(cells, cells + n);
}

}  // namespace

TEST_CASE("cells: floor(L) cells per axis, at least one diameter wide", "[cells]") {
  const CellGrid square(2, 10.5, 0);
  CHECK(square.per_axis() == 10);
  CHECK(square.side() == 1.05);
  CHECK(square.cell_count() == 100);
  const CellGrid cube(3, 4.0, 0);
  CHECK(cube.per_axis() == 4);
  CHECK(cube.side() == 1.0);
  CHECK(cube.cell_count() == 64);
}

TEST_CASE("cells: a position falls in the cell floor(x / side), clamped into the box", "[cells]") {
  CellGrid g(2, 10.5, 3);
  g.place(0, 0.0, 1.05, 0.3);  // z is not an axis of the bilayer's grid
  CHECK(g.coord(0, 0) == 0);
  CHECK(g.coord(0, 1) == 1);
  CHECK(g.coord(0, 2) == 0);
  CHECK(g.cell_of(0) == g.index(0, 1, 0));
  g.place(1, 10.5, -1e-12, 0.0);  // a rounding outside the box: the edge cells
  CHECK(g.coord(1, 0) == 9);
  CHECK(g.coord(1, 1) == 0);
  CellGrid cube(3, 5.0, 1);
  cube.place(0, 4.99, 2.5, 1.0);
  CHECK(cube.cell_of(0) == cube.index(4, 2, 1));
  CHECK(cube.index(4, 2, 1) == (1 * 5 + 2) * 5 + 4);
}

TEST_CASE("cells: neighbourhoods wrap across the periodic boundaries", "[cells]") {
  CellGrid g(2, 5.0, 2);
  g.place(0, 0.5, 4.5, 0.0);  // cell (0, 4): a corner
  const std::set<int> corner = neighbourhood_of(g, 0);
  CHECK(corner.size() == 9);
  for (const int x : {4, 0, 1})
    for (const int y : {3, 4, 0}) CHECK(corner.count(g.index(x, y, 0)) == 1);
  CellGrid cube(3, 4.0, 1);
  cube.place(0, 3.5, 0.5, 3.5);  // (3, 0, 3)
  const std::set<int> cells = neighbourhood_of(cube, 0);
  CHECK(cells.size() == 27);
  for (const int x : {2, 3, 0})
    for (const int y : {3, 0, 1})
      for (const int z : {2, 3, 0}) CHECK(cells.count(cube.index(x, y, z)) == 1);
}

TEST_CASE("cells: the union of two adjacent beads' neighbourhoods, with membership", "[cells]") {
  for (const int dims : {2, 3}) {
    CellGrid g(dims, 6.0, 2);
    g.place(0, 5.5, 2.5, 2.5);  // (5, 2, 2)
    g.place(1, 0.5, 3.5, 2.5);  // (0, 3, 2): across the x boundary, one up in y
    int cells[CellGrid::kUnionCells];
    const std::vector<CellGrid::UnionCell>* table = nullptr;
    const int n = g.pair_union(0, 1, cells, table);
    REQUIRE(table != nullptr);
    REQUIRE(table->size() == std::size_t(n));
    const std::set<int> a = neighbourhood_of(g, 0), b = neighbourhood_of(g, 1);
    std::set<int> both = a;
    both.insert(b.begin(), b.end());
    CHECK(std::set<int>(cells, cells + n) == both);
    CHECK(std::size_t(n) == both.size());  // each cell once
    CHECK(n == (dims == 2 ? 9 + 9 - 4 : 27 + 27 - 12));  // diagonal neighbours share 2 x 2 (x 3) cells
    for (int k = 0; k < n; ++k) {
      const std::uint8_t mask = (*table)[std::size_t(k)].mask;
      CHECK(bool(mask & 1) == (a.count(cells[k]) == 1));
      CHECK(bool(mask & 2) == (b.count(cells[k]) == 1));
    }
  }
}

TEST_CASE("cells: exit times along each axis, the earliest first, ties to the lower axis", "[cells]") {
  CellGrid g(3, 4.0, 1);
  g.place(0, 1.25, 2.5, 3.0);  // cell (1, 2, 3) of side 1
  const double pos[3] = {1.25, 2.5, 3.0};
  {
    const double vel[3] = {0.5, -2.0, 0.0};  // x leaves at 1.5 time units, y at 0.25
    const CellGrid::Exit e = g.next_exit(0, 10.0, pos, vel);
    CHECK(e.time == 10.25);
    CHECK(e.axis == 1);
    CHECK(e.direction == -1);
  }
  {
    const double vel[3] = {3.0, 2.0, 0.0};  // x: 0.75 / 3 = 0.25, y: 0.5 / 2 = 0.25
    const CellGrid::Exit e = g.next_exit(0, 0.0, pos, vel);
    CHECK(e.time == 0.25);
    CHECK(e.axis == 0);
    CHECK(e.direction == 1);
  }
  {
    const double still[3] = {0.0, 0.0, 0.0};
    CHECK(g.next_exit(0, 1.0, pos, still).time == kNever);
  }
  CellGrid square(2, 4.0, 1);  // the bilayer's grid ignores z
  square.place(0, 1.25, 2.5, 0.0);
  const double vel[3] = {0.0, 0.0, 100.0};
  CHECK(square.next_exit(0, 0.0, pos, vel).time == kNever);
}

TEST_CASE("cells: a step wraps the coordinate and says which way the position must", "[cells]") {
  CellGrid g(2, 4.0, 1);
  g.place(0, 3.5, 0.5, 0.0);
  CHECK(g.step(0, 0, 1) == -1);  // out through x = L: back to cell 0, x - L
  CHECK(g.coord(0, 0) == 0);
  CHECK(g.step(0, 1, -1) == 1);  // out through y = 0: to cell 3, y + L
  CHECK(g.coord(0, 1) == 3);
  CHECK(g.step(0, 1, -1) == 0);
  CHECK(g.coord(0, 1) == 2);
}

TEST_CASE("cells: four slots per cell, then spill, read by every scan", "[cells]") {
  CellGrid g(2, 4.0, 7);
  for (std::uint32_t i = 0; i < 7; ++i) {
    g.place(i, 1.5, 1.5, 0.0);
    CHECK(g.insert(i) == (i < std::uint32_t(CellGrid::kSlots)));
  }
  const int c = g.index(1, 1, 0);
  CHECK(g.spilled() == 3);
  CHECK(g.in_slots(std::size_t(c)) == CellGrid::kSlots);
  CHECK(beads_in(g, c) == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6});
  std::uint32_t gathered[CellGrid::kSlots + CellGrid::kMaxSpillFast];
  CHECK(g.gather(c, gathered) == 7);
  CHECK(g.lists_consistent(7));
  g.remove(1);  // a spilled bead takes the freed slot
  CHECK(g.spilled() == 2);
  CHECK(g.in_slots(std::size_t(c)) == CellGrid::kSlots);
  CHECK(beads_in(g, c) == std::vector<std::uint32_t>{0, 2, 3, 4, 5, 6});
  g.remove(6);
  g.remove(5);
  CHECK(g.spilled() == 0);
  CHECK(g.gather(c, gathered) == 4);
  CHECK(beads_in(g, c) == std::vector<std::uint32_t>{0, 2, 3, 4});
  CHECK_FALSE(g.lists_consistent(7));  // beads 1, 5 and 6 are in no list
}

TEST_CASE("cells: Morton order of the cells, and renumbering", "[cells]") {
  CellGrid g(2, 4.0, 4);
  g.place(0, 3.5, 3.5, 0.0);  // (3, 3): Morton key 15
  g.place(1, 0.5, 1.5, 0.0);  // (0, 1): 2
  g.place(2, 1.5, 0.5, 0.0);  // (1, 0): 1
  g.place(3, 1.5, 0.5, 0.0);  // (1, 0): 1, after bead 2
  for (std::uint32_t i = 0; i < 4; ++i) g.insert(i);
  const std::vector<std::uint32_t> order = g.cell_order();
  CHECK(order == std::vector<std::uint32_t>{2, 3, 1, 0});
  CHECK(g.renumber(order) == 0);
  CHECK(g.cell_of(0) == g.index(1, 0, 0));
  CHECK(g.cell_of(3) == g.index(3, 3, 0));
  CHECK(beads_in(g, g.index(1, 0, 0)) == std::vector<std::uint32_t>{0, 1});
  CHECK(g.lists_consistent(4));
}

TEST_CASE("cells: a saved grid loads back, one that does not fit is told apart", "[cells]") {
  CellGrid g(3, 5.0, 3);
  g.place(0, 0.5, 0.5, 0.5);
  g.place(1, 4.5, 0.5, 2.5);
  g.place(2, 4.5, 0.5, 2.5);
  for (std::uint32_t i = 0; i < 3; ++i) g.insert(i);
  BinaryWriter out;
  g.save(out);
  CellGrid back(3, 5.0, 3);
  BinaryReader in(out.bytes());
  back.load(in);
  CHECK(in.done());
  CHECK(back.fits(3));
  CHECK(back.lists_consistent(3));
  CHECK(back.in_range(2));
  CHECK(beads_in(back, back.index(4, 0, 2)) == std::vector<std::uint32_t>{1, 2});
  CHECK_FALSE(back.fits(4));  // another bead count
  CellGrid other(3, 6.0, 3);  // another box: other cells
  BinaryReader again(out.bytes());
  other.load(again);
  CHECK_FALSE(other.fits(3));
}
