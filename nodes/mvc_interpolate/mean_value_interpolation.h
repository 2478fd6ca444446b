#pragma once
// Interpolates the adjustments of a patch's inner vertices from its boundary vertices with
// Floater's mean value coordinates.
//
// Rather than evaluating the closed-form coordinates of every inner vertex against every boundary
// vertex (quadratic in the boundary size), each inner vertex is required to equal the mean-value
// weighted average of its one-ring neighbours:
//   sum_j w_ij (x_i - x_j) = 0,  w_ij = (tan(a_ij / 2) + tan(b_ij / 2)) / |p_j - p_i|
// with a_ij, b_ij the angles at p_i of the two triangles beside edge ij. This sparse system has one
// row per inner vertex, reproduces functions linear in the embedding exactly (the weights have
// linear precision), satisfies the maximum principle (all weights positive), and handles any number
// of boundary loops (holes). It is solved by sparse LU per patch: near-linear in the patch size.
//
// The planar embedding is the patch's projection into its own photo; if a vertex does not project
// (behind the camera), the patch falls back to the intrinsic weights of its 3D triangles.

#include <cstddef>

#include "nodes/common/texture_patches.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes {

struct MeanValueStats {
  std::size_t patches_solved = 0;     // patches with at least one inner vertex
  std::size_t inner_vertices = 0;
  std::size_t surface_embeddings = 0; // patches that could not use their photo as embedding
  std::size_t patches_without_boundary = 0;  // closed patches: nothing to interpolate from, left zero
};

// Fills every inner vertex's adjustment and sets adjustments_complete. Boundary adjustments are
// kept as they are. Patches are solved in parallel; each on its own, so the result does not depend
// on the thread count. Throws std::runtime_error naming the patch if its system cannot be solved.
MeanValueStats interpolate_inner_adjustments(const scene::Scene& scene, const scene::TriangleMesh& mesh,
                                             TexturePatches& patches);

}  // namespace utx::nodes
