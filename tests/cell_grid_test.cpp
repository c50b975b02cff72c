// The neighbour grid's cell lists, against a plain set per cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cell_grid.hpp"
#include "random.hpp"

namespace granmix {
namespace {

std::vector<std::uint32_t> members(const CellGrid& grid, Cell cell) {
  std::vector<std::uint32_t> out;
  for (std::int32_t j = grid.first(grid.index(cell)); j != CellGrid::kEmpty; j = grid.next(static_cast<std::uint32_t>(j)))
    out.push_back(static_cast<std::uint32_t>(j));
  return out;
}

TEST(CellGrid, APeriodicAxisGetsAtLeastThreeCellsAWalledOneMayHaveFewer) {
  // edge 7.9 with a wished cell edge of 2.7: floor gives 2 cells
  const CellGrid grid({0.0, 0.0, 0.0}, {7.9, 7.9, 7.9}, {true, true, false}, 2.7, 10);
  EXPECT_EQ(grid.count()[0], 3);
  EXPECT_EQ(grid.count()[1], 3);
  EXPECT_EQ(grid.count()[2], 2);
  EXPECT_DOUBLE_EQ(grid.width()[0], 7.9 / 3);
}

TEST(CellGrid, ListsHoldExactlyTheirParticlesAfterRandomMoves) {
  const std::size_t n = 200;
  // 4 x 4 x 4 cells of edge 2.5
  CellGrid grid({0.0, 0.0, 0.0}, {10.0, 10.0, 10.0}, {true, true, false}, 2.5, n);
  Random rng(11);
  auto random_cell = [&] {
    auto c = [&] { return static_cast<int>(rng.uniform() * 4.0); };
    return CellGrid::pack(c(), c(), c());
  };
  std::vector<Cell> cell_of(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_of[i] = random_cell();
    grid.insert(i, cell_of[i]);
  }
  for (int step = 0; step < 5000; ++step) {
    // as a crossing does: out of one list (head, middle or tail), into another
    const auto i = static_cast<std::uint32_t>(rng.uniform() * n);
    grid.remove(i, cell_of[i]);
    cell_of[i] = random_cell();
    grid.insert(i, cell_of[i]);
  }
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z) {
        const Cell cell = CellGrid::pack(x, y, z);
        std::vector<std::uint32_t> expected;
        for (std::uint32_t i = 0; i < n; ++i)
          if (cell_of[i] == cell) expected.push_back(i);
        std::vector<std::uint32_t> listed = members(grid, cell);
        std::sort(listed.begin(), listed.end());
        ASSERT_EQ(listed, expected) << "cell " << x << " " << y << " " << z;
      }
}

TEST(CellGrid, RemovalKeepsTheOrderOfTheOthers) {
  CellGrid grid({0.0, 0.0, 0.0}, {10.0, 10.0, 10.0}, {true, true, true}, 2.5, 4);
  const Cell cell = CellGrid::pack(1, 2, 3);
  for (std::uint32_t i = 0; i < 4; ++i) grid.insert(i, cell);  // listed 3 2 1 0
  grid.remove(2, cell);
  EXPECT_EQ(members(grid, cell), (std::vector<std::uint32_t>{3, 1, 0}));
  grid.remove(3, cell);
  EXPECT_EQ(members(grid, cell), (std::vector<std::uint32_t>{1, 0}));
  grid.remove(0, cell);
  EXPECT_EQ(members(grid, cell), (std::vector<std::uint32_t>{1}));
}

}  // namespace
}  // namespace granmix
