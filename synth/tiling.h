#pragma once
// Cutting the truth mesh into overlapping tile meshes, as a tiled reconstruction delivers them:
// each tile keeps the faces whose centroid lies in its cell grown by `overlap` (fraction of the
// tile size), and moves every vertex by its own small random offset, so two tiles never agree
// exactly in their overlap.

#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/tile_cells.h"
#include "synth/world.h"

namespace utx::synth {

struct TileMesh {
  std::string id;  // "<i>_<j>"
  int i = 0, j = 0;
  scene::Box3 box;  // the grown cell in x/y, the mesh's extent in z
  scene::TileCell cell;  // the grid cell, unbounded on the grid's outer sides
  scene::TriangleMesh mesh;
};

std::vector<TileMesh> cut_tiles(const scene::TriangleMesh& truth, const TileGrid& grid, double overlap,
                                double jitter, std::uint64_t seed);

}  // namespace utx::synth
