#pragma once
// The tile-local baseline: Lempitsky-Ivanov / Waechter global seam leveling computed inside one
// tile. One unknown adjustment g per (patch, vertex); minimise
//   sum over vertices shared by patches a, b:  |f_a + g_a - f_b - g_b|^2
//   + lambda * sum over edges (i, j) inside a patch:  |g_i - g_j|^2
// where f is the n x n window colour of the patch's photo at the vertex. Sparse least squares,
// solved per colour channel with Eigen's conjugate gradient. It only sees this tile, which is why
// its result jumps at tile borders (paper, Figure 4).

#include <cstddef>

#include "nodes/common/texture_patches.h"
#include "scene/image_store.h"
#include "scene/scene.h"

namespace utx::nodes {

struct TileLevelingOptions {
  int window = 5;
  double lambda = 0.1;           // weight of the smoothness term
  int max_iterations = 1000;     // conjugate gradient
  double tolerance = 1e-8;       // relative residual
};

struct TileLevelingStats {
  std::size_t unknowns = 0;
  std::size_t seam_terms = 0;
  int iterations = 0;  // largest over the three channels
  double error = 0;    // largest relative residual over the three channels
};

// Sets every vertex of every patch and adjustments_complete = true.
TileLevelingStats level_tile(const scene::Scene& scene, const scene::ImageStore& images,
                             const scene::TriangleMesh& mesh, const TileLevelingOptions& options,
                             TexturePatches& patches);

}  // namespace utx::nodes
