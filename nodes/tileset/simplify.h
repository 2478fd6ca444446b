#pragma once
// One step down the pyramid that keeps the finer level's atlas (`coarse_atlas: halve`): every
// primitive of a level simplified to a fraction of its faces with meshoptimizer's edge-collapse
// simplifier, border vertices locked. (rebake_level.h makes the other kind, with its own atlas.)
//
// Each primitive (one tile's faces on one atlas page, or its untextured faces) is simplified on
// its own, and meshoptimizer locks the vertices of its open edges: the tile's border, and the
// edges where its faces meet another page. Those vertices stay where level 0 has them at every
// level, so neighbouring tiles (and the pages of one tile) still meet wherever they met before.
// Chart seams (vertices split by texture coordinates) are kept as seams, so every face keeps its
// texture coordinates into the same page. Collapses only move a vertex onto a neighbour, so every
// coarser level lies within the bounds of level 0.

#include "nodes/tileset/lod_mesh.h"

namespace utx::nodes::tileset {

struct SimplifyResult {
  LodMesh mesh;      // same pages as the input
  double error = 0;  // the largest error meshoptimizer measured over the primitives, metres
};

// `keep`: the fraction of faces to aim for, in (0, 1].
SimplifyResult simplify_level(const LodMesh& mesh, double keep);

struct SimplifiedTriangles {
  std::vector<std::uint32_t> indices;  // into the input positions
  double error = 0;                    // meshoptimizer's measure, metres
};

// meshoptimizer's edge collapses on one indexed surface, the vertices of its open edges locked,
// aiming at `keep` of its faces. Surfaces under 16 faces are returned whole.
SimplifiedTriangles simplify_triangles(const std::vector<Eigen::Vector3f>& positions,
                                       const std::vector<std::uint32_t>& indices, double keep);

}  // namespace utx::nodes::tileset
