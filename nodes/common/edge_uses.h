#pragma once
// Every mesh edge with the faces that use it: the adjacency that texture patches and the patch-seam
// measure are built from.

#include <cstdint>
#include <vector>

#include "scene/mesh.h"

namespace utx::nodes {

// Each use of an undirected edge by a face, sorted by edge, then face.
struct EdgeUse {
  std::uint32_t a = 0, b = 0;  // a < b
  std::uint32_t face = 0;
};
std::vector<EdgeUse> sorted_edge_uses(const scene::TriangleMesh& mesh);

}  // namespace utx::nodes
