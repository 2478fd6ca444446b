#pragma once
// VertexAdjust: texture patches and their boundary colour adjustments.
// Implementations: global_reference (default, the paper's), none, tile_leveling.

namespace utx::graph {
class Registry;
}

namespace utx::nodes {

void register_vertex_adjust(graph::Registry& registry);

}  // namespace utx::nodes
