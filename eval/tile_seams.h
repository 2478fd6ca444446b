#pragma once
// The colour step across tile borders, as a camera sees it: which tile cell each pixel's surface
// point lies in, and the signed colour difference of the result against the reference across
// every border line (eval's `seams`, docs/eval.md). Truth mode places the cells by synth's grid
// and follows the truth surface; held-out mode places them by the tiles' boxes and follows the
// result's own surface.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/compare.h"
#include "scene/camera.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "scene/tile_cells.h"

namespace utx::eval {

// The tile cell of a surface point, by its x and y; -1 for none.
using CellOf = std::function<int(double x, double y)>;

// A regular grid of square cells (synth's `tile_grid`); points beyond it belong to the nearest cell.
struct CellGrid {
  double origin_x = 0, origin_y = 0, size = 1;
  int nx = 1, ny = 1;
  int cell(double x, double y) const;
};

// The cells of any tiling, from its tiles' boxes (the rule tiles.json's cells are derived by).
using scene::BoxCells;

// At each pixel centre: the cell of the surface point seen there (-1: nothing), and whether it
// joins its right (+x) and lower (+y) neighbour's point on one continuous surface. Pixels on either
// side of an occlusion edge (a facade in front of the ground behind it) are not joined: a colour
// step there is the scene, not a tile seam, even where the two points lie in different cells.
struct SurfacePixels {
  int width = 0;
  std::vector<int> cells;
  std::vector<std::uint8_t> joined_x, joined_y;

  // (dx, dy) is (1, 0) or (0, 1).
  bool joined(int x, int y, int dx) const {
    const std::size_t p = static_cast<std::size_t>(y) * width + x;
    return dx != 0 ? joined_x[p] : joined_y[p];
  }
  // Every step of `steps` pixels from (x, y) along (dx, dy) stays on one surface.
  bool connected(int x, int y, int steps, int dx, int dy) const {
    for (int k = 0; k < steps; ++k)
      if (!joined(x + k * dx, y + k * dy, dx)) return false;
    return true;
  }
};

SurfacePixels surface_pixels(const scene::Camera& camera, const scene::RayCaster& surface, const CellOf& cell_of);

struct SeamOptions {
  int band_px = 3;     // half-width of the border band whose error is compared with the rest
  int offset_px = 6;   // the jump is measured from this far on either side of a border line
  int span_px = 10;    // ... at this many consecutive offsets
};

// Sums over any number of cameras; `to_json` gives eval's `seams` object.
class SeamSums {
 public:
  // `gain` scales the result towards the reference (per camera in held-out mode, one for all in
  // truth mode).
  void add(const ImagePair& pair, const SurfacePixels& surface, const std::array<double, 3>& gain,
           const SeamOptions& options);
  nlohmann::json to_json(const SeamOptions& options) const;

 private:
  // Per tile border (lower cell id, higher cell id): summed signed colour differences across it.
  struct Border {
    std::array<double, 3> result{0, 0, 0}, reference{0, 0, 0};
    std::size_t pairs = 0;
    // The same measurement on lines parallel to the border inside each of its two cells: what the
    // excess reads where there is no tile border (texture, noise and patch seams).
    std::array<double, 3> control{0, 0, 0};
    std::size_t control_pairs = 0;
  };
  double band_error_ = 0, other_error_ = 0;
  std::size_t band_pixels_ = 0, other_pixels_ = 0;
  std::map<std::pair<int, int>, Border> borders_;
};

}  // namespace utx::eval
