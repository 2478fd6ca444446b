#include "scene/tile_cells.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace utx::scene {

BoxCells::BoxCells(std::vector<Box3> boxes) : boxes_(std::move(boxes)) {}

int BoxCells::cell(double x, double y) const {
  // Depth inside a box in x and y: the distance to its nearest side, negative outside.
  int best = -1;
  double best_depth = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box3& b = boxes_[i];
    if (b.empty()) continue;
    const double dx = std::min(x - b.min.x(), b.max.x() - x), dy = std::min(y - b.min.y(), b.max.y() - y);
    // Outside, the distance to the box, so that the nearest box wins.
    const double depth = dx >= 0 && dy >= 0 ? std::min(dx, dy) : -std::hypot(std::min(dx, 0.0), std::min(dy, 0.0));
    if (depth > best_depth) best_depth = depth, best = static_cast<int>(i);
  }
  return best;
}

namespace {

// Cells may overlap, or leave uncovered, this share of a box's side: derived from boxes measured
// on meshes (their bounds rather than grown cells), neighbouring lines differ by rounding.
constexpr double kLineTolerance = 1e-6;

// Length of the shared part of [a0, a1] and [b0, b1] (negative when apart).
double shared_length(double a0, double a1, double b0, double b1) { return std::min(a1, b1) - std::max(a0, b0); }

// Snaps each value to the median of its cluster: sorted values less than `tolerance` apart.
void snap_lines(std::vector<double*>& sides, double tolerance) {
  std::sort(sides.begin(), sides.end(), [](const double* a, const double* b) { return *a < *b; });
  for (std::size_t first = 0; first < sides.size();) {
    std::size_t end = first + 1;
    while (end < sides.size() && *sides[end] - *sides[end - 1] < tolerance) ++end;
    const double median = *sides[first + (end - first - 1) / 2];
    for (std::size_t k = first; k < end; ++k) *sides[k] = median;
    first = end;
  }
}

}  // namespace

std::vector<TileCell> cells_from_boxes(const std::vector<Box3>& boxes) {
  std::vector<TileCell> cells(boxes.size());
  // Per axis: the narrowest band two boxes share across a side.
  double narrowest_band[2] = {TileCell::kUnbounded, TileCell::kUnbounded};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box3& a = boxes[i];
    // Per axis (0: x, 1: y) and direction (0: the max side, 1: the min side): the line found so
    // far and the length of the side along which its box meets this one.
    std::optional<double> line[2][2];
    double line_shared[2][2] = {{0, 0}, {0, 0}};
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      if (j == i) continue;
      const Box3& b = boxes[j];
      for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        const double shared = shared_length(a.min[other], a.max[other], b.min[other], b.max[other]);
        if (shared <= 0) continue;
        // b reaches across a's max side: it starts inside a (or where a ends) and ends beyond it.
        const bool across_max = b.min[axis] > a.min[axis] && b.min[axis] <= a.max[axis] && b.max[axis] > a.max[axis];
        const bool across_min = b.max[axis] < a.max[axis] && b.max[axis] >= a.min[axis] && b.min[axis] < a.min[axis];
        for (int side = 0; side < 2; ++side) {
          if (!(side == 0 ? across_max : across_min)) continue;
          // The same sum in both tiles, so neighbouring cells share the line exactly.
          const double midline = side == 0 ? 0.5 * (a.max[axis] + b.min[axis]) : 0.5 * (b.max[axis] + a.min[axis]);
          narrowest_band[axis] = std::min(narrowest_band[axis], side == 0 ? a.max[axis] - b.min[axis] : b.max[axis] - a.min[axis]);
          // The neighbour sharing the longest stretch of the side gives the line (the one beside,
          // not the one across a corner).
          if (!line[axis][side] || shared > line_shared[axis][side])
            line[axis][side] = midline, line_shared[axis][side] = shared;
        }
      }
    }
    TileCell& c = cells[i];
    if (line[0][1]) c.min_x = *line[0][1];
    if (line[0][0]) c.max_x = *line[0][0];
    if (line[1][1]) c.min_y = *line[1][1];
    if (line[1][0]) c.max_y = *line[1][0];
  }
  // Boxes widened to their meshes' faces (synth's, `utexgen tile`'s mesh bounds) give one cell line
  // slightly different midlines in different rows, which would leave slivers to two cells or to
  // none where the rows meet. The midlines of one line lie within its band; distinct lines of a
  // tiling lie a tile apart.
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double*> sides;
    for (TileCell& c : cells)
      for (double* v : axis == 0 ? std::array{&c.min_x, &c.max_x} : std::array{&c.min_y, &c.max_y})
        if (std::isfinite(*v)) sides.push_back(v);
    snap_lines(sides, 0.5 * narrowest_band[axis]);
  }
  return cells;
}

void check_cells(const std::vector<TileCell>& cells, const std::vector<Box3>& boxes, const std::vector<std::string>& ids,
                 std::vector<std::string>& problems) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!(cells[i].min_x < cells[i].max_x && cells[i].min_y < cells[i].max_y))
      problems.push_back("tile '" + ids[i] + "': its cell is empty (min is not below max)");
    for (std::size_t j = i + 1; j < cells.size(); ++j) {
      const TileCell &a = cells[i], &b = cells[j];
      const double tolerance_x = kLineTolerance * std::max(boxes[i].max.x() - boxes[i].min.x(), 1e-3);
      const double tolerance_y = kLineTolerance * std::max(boxes[i].max.y() - boxes[i].min.y(), 1e-3);
      if (shared_length(a.min_x, a.max_x, b.min_x, b.max_x) > tolerance_x &&
          shared_length(a.min_y, a.max_y, b.min_y, b.max_y) > tolerance_y)
        problems.push_back("tiles '" + ids[i] + "' and '" + ids[j] + "': their cells overlap");
    }
  }
  // Cells are disjoint (checked above), so the areas they cover of a box add up.
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box3& box = boxes[i];
    const double area = (box.max.x() - box.min.x()) * (box.max.y() - box.min.y());
    if (!(area > 0)) continue;
    double covered = 0;
    for (const TileCell& c : cells) {
      const double w = shared_length(box.min.x(), box.max.x(), c.min_x, c.max_x);
      const double h = shared_length(box.min.y(), box.max.y(), c.min_y, c.max_y);
      if (w > 0 && h > 0) covered += w * h;
    }
    if (covered < area * (1 - kLineTolerance))
      problems.push_back("tile '" + ids[i] + "': the cells cover only " + std::to_string(100.0 * covered / area) +
                         " % of its box; the surface in the rest would be delivered by no tile");
  }
}

}  // namespace utx::scene
