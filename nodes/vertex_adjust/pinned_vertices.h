#pragma once
// Vertices VertexAdjust moves to the global target beyond the patch boundaries.
// The band along a tile's borders with its neighbours: each tile's colour follows its own photos,
// corrected only where its patches are pinned to the target. A tile's mesh-border vertices lie on
// the far side of the overlap, so at the cell line and beyond it both tiles' colours are
// interpolated, each tile on its own, and differ. Pinning every vertex of the band (the region
// another tile also holds, grown by a margin) to the target, a function of the position alone,
// makes both sides follow the same colour field there.

#include <cstddef>
#include <string>
#include <vector>

#include "nodes/common/texture_patches.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes {

// Per tile vertex: 1 where it lies inside the box of another tile of the scene grown by `margin`
// (x and y only; a tile's box spans its whole height).
std::vector<std::uint8_t> vertices_near_other_tiles(const scene::TriangleMesh& mesh, const std::vector<scene::Tile>& tiles,
                                                    const std::string& tile_id, double margin);

// Makes every patch vertex flagged in `pinned` (per tile vertex) a boundary vertex of its patch, so
// that VertexAdjust gives it a target; returns how many patch vertices were added.
std::size_t pin_vertices(const std::vector<std::uint8_t>& pinned, TexturePatches& patches);

}  // namespace utx::nodes
