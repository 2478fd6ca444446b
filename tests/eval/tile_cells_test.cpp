// Which tile cell a surface point belongs to, for the tile-seam measure (synth's grid; the rule
// by boxes is scene::BoxCells, tests/scene/tile_cells_test.cpp).

#include <gtest/gtest.h>

#include "eval/tile_seams.h"

using namespace utx;

namespace {

TEST(CellGrid, PointsBeyondTheGridBelongToItsEdgeCells) {
  const eval::CellGrid grid{0, 0, 10, 2, 2};
  EXPECT_EQ(grid.cell(5, 5), 0);
  EXPECT_EQ(grid.cell(15, 5), 1);
  EXPECT_EQ(grid.cell(5, 15), 2);
  EXPECT_EQ(grid.cell(25, 25), 3);
  EXPECT_EQ(grid.cell(-5, 15), 2);
}

}  // namespace
