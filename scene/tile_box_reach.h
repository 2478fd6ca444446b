#pragma once
// How far a tile's mesh reaches beyond the box tiles.json gives it. A little is the overlap that
// neighbouring tiles share; far beyond is a broken mesh (a stray vertex), which would stretch the
// depth ranges and the scene index of every tile, so `run` refuses such a tile before the global
// stage and `info` reports it.

#include "scene/mesh.h"

namespace utx::scene {

struct TileBoxReach {
  double beyond = 0;   // largest distance of the mesh's bounds outside the box, 0 when inside
  double allowed = 0;  // the reach past which a mesh is refused
  bool outside() const { return beyond > 0; }
  bool too_far() const { return beyond > allowed; }
};

// A mesh may reach past its box by a quarter of the box's longest side: overlaps between tiles
// are a few percent of a tile, so a mesh reaching further lies in its neighbour's interior or
// above the scene. Float rounding of the vertices in the local frame does not count as outside.
TileBoxReach tile_box_reach(const Box3& box, const Box3& mesh_bounds);

}  // namespace utx::scene
