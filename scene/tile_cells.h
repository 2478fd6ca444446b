#pragma once
// Tile cells: the part of the x/y plane whose surface each tile delivers. Tiles overlap (their
// meshes share a band along every border, so processing sees context across it); their cells do
// not, so a textured result holds every piece of the surface once. tiles.json gives each tile's
// cell, or none for all of them; then the cells are derived from the boxes (docs/scene-format.md).

#include <limits>
#include <string>
#include <vector>

#include "scene/mesh.h"

namespace utx::scene {

// An axis-aligned rectangle in x/y, unbounded where a side is infinite (a side on the scene's
// outer edge: what lies beyond it belongs to this tile). Half-open, [min, max), so a point on the
// line between two cells belongs to the one above it in x or y, never to both.
struct TileCell {
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  double min_x = -kUnbounded, min_y = -kUnbounded, max_x = kUnbounded, max_y = kUnbounded;

  bool contains(double x, double y) const { return x >= min_x && x < max_x && y >= min_y && y < max_y; }
  bool unbounded() const { return min_x == -kUnbounded && min_y == -kUnbounded && max_x == kUnbounded && max_y == kUnbounded; }
  // The cell moved by (-dx, -dy) (into a local frame); infinite sides stay infinite.
  TileCell shifted(double dx, double dy) const { return {min_x - dx, min_y - dy, max_x - dx, max_y - dy}; }
  bool operator==(const TileCell&) const = default;
};

// How a tiling's neighbours relate in their shared band.
enum class TileOverlap {
  // Each tile's mesh was made on its own (separate reconstructions, or jittered as synth does):
  // in the band the two surfaces differ, so a delivered tile is cut at its cell's lines.
  Independent,
  // The band holds exact copies of the neighbour's faces (`utexgen tile`): the tile whose cell
  // holds a face's centroid delivers it whole.
  Copied,
};

// The tile of a point by the tiles' boxes alone, which overlap: the tile whose box the point lies
// deepest inside in x and y. Two boxes grown alike from neighbouring cells then meet on the
// midline of their shared band, which is the cell line. A point outside every box belongs to the
// nearest one; ties go to the lower index. (eval's seam measure uses it point by point.)
class BoxCells {
 public:
  explicit BoxCells(std::vector<Box3> boxes);
  int cell(double x, double y) const;  // -1 without boxes

 private:
  std::vector<Box3> boxes_;
};

// BoxCells's rule as rectangles: each side of a tile's cell is the midline of the band its box
// shares with the box that overlaps it across that side along the longest stretch (the tile beside
// it, not one across a corner), and unbounded where no box does. Midlines closer than half the
// narrowest band become one line (their median), so rows of boxes widened a little differently
// still share their cell lines. On a grid of boxes grown alike this is BoxCells's rule inside the
// scene; check_cells says whether the result is usable.
std::vector<TileCell> cells_from_boxes(const std::vector<Box3>& boxes);

// Checks that cells, given or derived, can deliver each face once: no two cells overlap, and the
// cells together cover every tile's box in x/y (a part of a box no cell covers would be dropped by
// every tile). Adds one problem per pair or box, naming the tiles.
void check_cells(const std::vector<TileCell>& cells, const std::vector<Box3>& boxes, const std::vector<std::string>& ids,
                 std::vector<std::string>& problems);

}  // namespace utx::scene
