#pragma once
// How visible the seams between texture patches inside a tile are, after adjustment.
//
// For every mesh edge whose two faces lie in different patches a and b, at the edge's two ends and
// its midpoint: colour_a = window colour of a's photo at the point with a's adjustment there
// (linearly interpolated along the edge) applied, likewise colour_b; the measure is the mean over
// all such samples of |colour_a - colour_b| (Euclidean norm in linear RGB). With surface windows
// both photos average the same square of surface (spaced by the finer photo's pixels, in the plane
// of the two faces), so a difference in resolution between the photos is not counted as a seam. Only boundary-vertex adjustments enter, so
// it can be computed right after VertexAdjust or after MVCInterpolate alike.

#include <cstddef>

#include "nodes/common/texture_patches.h"
#include "nodes/common/window_sampler.h"
#include "scene/image_store.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes {

struct PatchSeamMeasure {
  double mean_difference = 0;    // linear RGB, Euclidean norm
  double mean_unadjusted = 0;    // the same without adjustments: the seams as the photos leave them
  std::size_t samples = 0;       // (edge, point) samples seen by both photos
  std::size_t seam_edges = 0;
};

PatchSeamMeasure measure_patch_seams(const scene::Scene& scene, const scene::ImageStore& images,
                                     const scene::TriangleMesh& mesh, const TexturePatches& patches,
                                     int window = 5, WindowFootprint footprint = WindowFootprint::Surface);

}  // namespace utx::nodes
