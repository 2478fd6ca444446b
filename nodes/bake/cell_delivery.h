#pragma once
// What a tile delivers: only its cell's part of the surface (scene/tile_cells.h). The tile's mesh
// reaches into its neighbours' cells, so visibility, selection and colour see context across the
// border; the files keep only the cell, so every viewer draws each piece of the surface once.
// Runs after the texels are sampled: the kept triangles and the pieces of cut ones take their
// texture coordinates from the baked charts, so the texture is the one the whole mesh was given.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "nodes/bake/tile_layout.h"
#include "scene/mesh.h"
#include "scene/tile_cells.h"

namespace utx::nodes::bake {

struct CellDeliveryCounts {
  std::size_t delivered_faces = 0;  // triangles written, cut pieces included
  std::size_t dropped_faces = 0;    // tile faces delivered by a neighbour (wholly outside the cell)
  std::size_t cut_faces = 0;        // tile faces crossing a cell line, delivered as pieces
};

// The delivered layout of `baked` (whose charts are placed and sampled) for `cell`:
// - TileOverlap::Copied: each face whole, when its centroid (summed in a fixed order, so the two
//   copies of a face decide alike) lies in the cell;
// - TileOverlap::Independent: each face clipped to the cell (half-open: a triangle on a cell line
//   goes to the cell above it), the pieces triangulated; a point on a cut edge is computed from the
//   edge's ends in a fixed order, so the faces sharing the edge share the point. Texture
//   coordinates are interpolated along the edges.
// `mesh` receives the delivered mesh (used vertices in tile order, then the new ones); the result
// refers to it, and its `source_face` names the tile face of every delivered one. Material groups
// left without faces are dropped.
TileLayout deliver_cell(const TileLayout& baked, const scene::TileCell& cell, scene::TileOverlap overlap,
                        scene::TriangleMesh& mesh, CellDeliveryCounts& counts);

}  // namespace utx::nodes::bake
