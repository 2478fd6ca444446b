// Tile cells: BoxCells's point rule (eval's seam measure), the cells derived from boxes, their
// checks, and tiles.json's "cell" and "overlap".

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scene/tile_cells.h"
#include "scene/tiles_json.h"
#include "tests/scene/temp_dir.h"

using namespace utx;

namespace {

scene::Box3 box(double x0, double y0, double x1, double y1) { return {{x0, y0, -5}, {x1, y1, 5}}; }

TEST(BoxCells, OverlappingBoxesMeetOnTheMidlineOfTheirSharedBand) {
  // Cells [0, 10] and [10, 20] in x, each grown by 1.
  const scene::BoxCells cells({box(-1, -1, 11, 11), box(9, -1, 21, 11)});
  EXPECT_EQ(cells.cell(9.5, 5), 0);
  EXPECT_EQ(cells.cell(9.99, 5), 0);
  EXPECT_EQ(cells.cell(10.01, 5), 1);
  EXPECT_EQ(cells.cell(10.5, 5), 1);
  EXPECT_EQ(cells.cell(2, 0.5), 0);  // near the y side, far from the cut: still the box it is in
}

TEST(BoxCells, FourBoxesSplitTheirCornerAlongBothCellLines) {
  const scene::BoxCells cells({box(-1, -1, 11, 11), box(9, -1, 21, 11), box(-1, 9, 11, 21), box(9, 9, 21, 21)});
  EXPECT_EQ(cells.cell(9.6, 9.8), 0);
  EXPECT_EQ(cells.cell(10.4, 9.8), 1);
  EXPECT_EQ(cells.cell(9.8, 10.4), 2);
  EXPECT_EQ(cells.cell(10.2, 10.4), 3);
}

TEST(BoxCells, APointOutsideEveryBoxBelongsToTheNearestAndNoBoxesToNone) {
  const scene::BoxCells cells({box(0, 0, 10, 10), box(20, 0, 30, 10)});
  EXPECT_EQ(cells.cell(13, 5), 0);
  EXPECT_EQ(cells.cell(17, 12), 1);
  EXPECT_EQ(cells.cell(-3, -3), 0);
  EXPECT_EQ(scene::BoxCells({}).cell(1, 1), -1);
}

std::vector<std::string> ids(std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back("t" + std::to_string(i));
  return out;
}

TEST(CellsFromBoxes, AGridOfGrownBoxesGivesTheCellsTheyWereGrownFromUnboundedOutside) {
  // Cells [0, 10] x [0, 10] in a 2 x 2 grid, each grown by 1.
  const std::vector<scene::Box3> boxes{box(-1, -1, 11, 11), box(9, -1, 21, 11), box(-1, 9, 11, 21), box(9, 9, 21, 21)};
  const std::vector<scene::TileCell> cells = scene::cells_from_boxes(boxes);
  const double inf = scene::TileCell::kUnbounded;
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0], (scene::TileCell{-inf, -inf, 10, 10}));
  EXPECT_EQ(cells[1], (scene::TileCell{10, -inf, inf, 10}));
  EXPECT_EQ(cells[2], (scene::TileCell{-inf, 10, 10, inf}));
  EXPECT_EQ(cells[3], (scene::TileCell{10, 10, inf, inf}));
  std::vector<std::string> problems;
  scene::check_cells(cells, boxes, ids(4), problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
  // The rectangles agree with the point rule away from the scene's outer edge (there a point's
  // depth in both boxes is its distance to that edge, a tie).
  const scene::BoxCells rule(boxes);
  for (double x = 1.25; x < 19; x += 0.5)
    for (double y = 1.25; y < 19; y += 0.5) {
      int in = -1;
      for (int c = 0; c < 4; ++c)
        if (cells[c].contains(x, y)) in = c;
      EXPECT_EQ(in, rule.cell(x, y)) << x << ", " << y;
    }
}

TEST(CellsFromBoxes, RowsWidenedDifferentlyShareOneCellLine) {
  // The x line between the columns comes out at 10.1 in the lower row and 9.9 in the upper one;
  // unsnapped, cells 0 and 3 would overlap and cells 1 and 2 leave a gap where the rows meet.
  const std::vector<scene::Box3> boxes{box(-1, -1, 11.2, 11.1), box(9, -1, 21, 10.9), box(-1, 8.8, 10.8, 21),
                                       box(9, 9, 21, 21)};
  const std::vector<scene::TileCell> cells = scene::cells_from_boxes(boxes);
  EXPECT_EQ(cells[0].max_x, cells[2].max_x);
  EXPECT_EQ(cells[1].min_x, cells[3].min_x);
  EXPECT_EQ(cells[0].max_x, cells[1].min_x);
  EXPECT_EQ(cells[0].max_y, cells[1].max_y);
  EXPECT_EQ(cells[2].min_y, cells[3].min_y);
  std::vector<std::string> problems;
  scene::check_cells(cells, boxes, ids(4), problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(CellsFromBoxes, ASingleBoxDeliversEverything) {
  const std::vector<scene::TileCell> cells = scene::cells_from_boxes({box(0, 0, 10, 10)});
  EXPECT_TRUE(cells[0].unbounded());
}

TEST(CheckCells, OverlappingCellsAndABoxNoCellCoversAreNamed) {
  const std::vector<scene::Box3> boxes{box(-1, -1, 11, 11), box(9, -1, 21, 11)};
  std::vector<std::string> problems;
  scene::check_cells({{-1, -1, 10.5, 11}, {10, -1, 21, 11}}, boxes, ids(2), problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("'t0' and 't1': their cells overlap"), std::string::npos) << problems[0];
  problems.clear();
  scene::check_cells({{-1, -1, 9.5, 11}, {10, -1, 21, 11}}, boxes, ids(2), problems);
  ASSERT_EQ(problems.size(), 2u);  // both boxes reach into the gap [9.5, 10)
  EXPECT_NE(problems[0].find("tile 't0': the cells cover only"), std::string::npos) << problems[0];
}

const std::filesystem::path kFile = "scene/tiles.json";

std::string two_tiles(const std::string& cell0, const std::string& cell1, const std::string& extra = "") {
  auto tile = [](const std::string& id, double x0, double x1, const std::string& cell) {
    return "{\"id\": \"" + id + "\", \"mesh\": \"m.ply\", \"box\": {\"min\": [" + std::to_string(x0) +
           ", -1, 0], \"max\": [" + std::to_string(x1) + ", 11, 1]}" + (cell.empty() ? "" : ", \"cell\": " + cell) + "}";
  };
  return "{" + extra + "\"tiles\": [" + tile("a", -1, 11, cell0) + ", " + tile("b", 9, 21, cell1) + "]}";
}

TEST(TilesJsonCells, CellsAreReadWithNullForUnboundedAndDerivedWhenAbsent) {
  std::vector<std::string> problems;
  auto tiles = scene::parse_tiles_json(
      two_tiles(R"({"min": [null, null], "max": [10, null]})", R"({"min": [10, null], "max": [null, null]})",
                R"("overlap": "copied", )"),
      kFile, problems);
  ASSERT_TRUE(problems.empty()) << problems.front();
  const double inf = scene::TileCell::kUnbounded;
  EXPECT_EQ(tiles[0].cell, (scene::TileCell{-inf, -inf, 10, inf}));
  EXPECT_EQ(tiles[1].cell, (scene::TileCell{10, -inf, inf, inf}));
  EXPECT_EQ(tiles[0].overlap, scene::TileOverlap::Copied);

  tiles = scene::parse_tiles_json(two_tiles("", ""), kFile, problems);
  ASSERT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(tiles[0].cell, (scene::TileCell{-inf, -inf, 10, inf}));
  EXPECT_EQ(tiles[1].cell, (scene::TileCell{10, -inf, inf, inf}));
  EXPECT_EQ(tiles[0].overlap, scene::TileOverlap::Independent);
}

TEST(TilesJsonCells, BadCellsNameTheFileAndTheTile) {
  const std::string good = R"({"min": [10, null], "max": [null, null]})";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {two_tiles(R"({"min": [0, 0]})", good), "tiles[0] (tile 'a'): \"cell\" must be"},
      {two_tiles(R"({"min": ["x", 0], "max": [1, 1]})", good), "tiles[0] (tile 'a'): \"cell\" must be"},
      {two_tiles(R"({"min": [null, null], "max": [10, null]})", ""), "1 of 2 tiles have a \"cell\""},
      {two_tiles(R"({"min": [null, null], "max": [12, null]})", good), "'a' and 'b': their cells overlap"},
      {two_tiles(R"({"min": [null, null], "max": [9.5, null]})", good), "tile 'a': the cells cover only"},
      {two_tiles(R"({"min": [null, null], "max": [10, null]})", good, R"("overlap": "shared", )"),
       "\"overlap\" must be \"copied\" or \"independent\""},
  };
  for (const Case& c : cases) {
    std::vector<std::string> problems;
    scene::parse_tiles_json(c.text, kFile, problems);
    ASSERT_FALSE(problems.empty()) << c.text;
    EXPECT_NE(problems[0].find(kFile.string()), std::string::npos) << problems[0];
    EXPECT_NE(problems[0].find(c.expected), std::string::npos) << problems[0];
  }
}

TEST(TilesJsonCells, WrittenCellsAndOverlapReadBack) {
  const scene::testing::TempDir temp;
  const std::filesystem::path dir = temp.path();
  std::vector<scene::Tile> tiles(2);
  tiles[0].id = "a", tiles[1].id = "b";
  tiles[0].mesh_path = dir / "a.ply", tiles[1].mesh_path = dir / "b.ply";
  tiles[0].box = box(-1, -1, 11, 11), tiles[1].box = box(9, -1, 21, 11);
  const double inf = scene::TileCell::kUnbounded;
  tiles[0].cell = {-inf, -inf, 10, inf}, tiles[1].cell = {10, -inf, inf, inf};
  for (auto& t : tiles) t.overlap = scene::TileOverlap::Copied;
  scene::write_tiles_json(tiles, dir / "tiles.json");
  const std::vector<scene::Tile> back = scene::read_tiles_json(dir / "tiles.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].cell, tiles[0].cell);
  EXPECT_EQ(back[1].cell, tiles[1].cell);
  EXPECT_EQ(back[1].overlap, scene::TileOverlap::Copied);
}

}  // namespace
