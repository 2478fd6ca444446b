#pragma once
// One step down the pyramid: every primitive of a level simplified to a fraction of its faces with
// meshoptimizer's edge-collapse simplifier, border vertices locked.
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

// Vertex positions of the open edges of a primitive (edges used by one face, vertices welded by
// position): what simplify_level keeps fixed. For tests and for checking a level.
std::vector<Eigen::Vector3f> border_positions(const LodPrimitive& primitive);

}  // namespace utx::nodes::tileset
