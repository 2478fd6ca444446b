#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// Tileset/quadtree_lod: the run's 3D Tiles 1.1 tileset and its browser viewer, after the tiles.
void register_tileset(graph::Registry& registry);

}  // namespace utx::nodes
