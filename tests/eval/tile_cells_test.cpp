// Which tile cell a surface point belongs to, for the tile-seam measure.

#include <gtest/gtest.h>

#include "eval/tile_seams.h"

using namespace utx;

namespace {

scene::Box3 box(double x0, double y0, double x1, double y1) { return {{x0, y0, -5}, {x1, y1, 5}}; }

TEST(BoxCells, OverlappingBoxesMeetOnTheMidlineOfTheirSharedBand) {
  // Cells [0, 10] and [10, 20] in x, each grown by 1.
  const eval::BoxCells cells({box(-1, -1, 11, 11), box(9, -1, 21, 11)});
  EXPECT_EQ(cells.cell(9.5, 5), 0);
  EXPECT_EQ(cells.cell(9.99, 5), 0);
  EXPECT_EQ(cells.cell(10.01, 5), 1);
  EXPECT_EQ(cells.cell(10.5, 5), 1);
  EXPECT_EQ(cells.cell(2, 0.5), 0);  // near the y side, far from the cut: still the box it is in
}

TEST(BoxCells, FourBoxesSplitTheirCornerAlongBothCellLines) {
  const eval::BoxCells cells({box(-1, -1, 11, 11), box(9, -1, 21, 11), box(-1, 9, 11, 21), box(9, 9, 21, 21)});
  EXPECT_EQ(cells.cell(9.6, 9.8), 0);
  EXPECT_EQ(cells.cell(10.4, 9.8), 1);
  EXPECT_EQ(cells.cell(9.8, 10.4), 2);
  EXPECT_EQ(cells.cell(10.2, 10.4), 3);
}

TEST(BoxCells, APointOutsideEveryBoxBelongsToTheNearestAndNoBoxesToNone) {
  const eval::BoxCells cells({box(0, 0, 10, 10), box(20, 0, 30, 10)});
  EXPECT_EQ(cells.cell(13, 5), 0);
  EXPECT_EQ(cells.cell(17, 12), 1);
  EXPECT_EQ(cells.cell(-3, -3), 0);
  EXPECT_EQ(eval::BoxCells({}).cell(1, 1), -1);
}

TEST(CellGrid, PointsBeyondTheGridBelongToItsEdgeCells) {
  const eval::CellGrid grid{0, 0, 10, 2, 2};
  EXPECT_EQ(grid.cell(5, 5), 0);
  EXPECT_EQ(grid.cell(15, 5), 1);
  EXPECT_EQ(grid.cell(5, 15), 2);
  EXPECT_EQ(grid.cell(25, 25), 3);
  EXPECT_EQ(grid.cell(-5, 15), 2);
}

}  // namespace
