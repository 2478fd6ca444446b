#pragma once
// The paper's colour adjustment (seed 000, section 4.3, equation 1): at every patch-boundary
// vertex, target = mean over the vertex's global candidate views of the n x n window around its
// projection; adjustment = target - the same window in the patch's own photo. The candidate set of
// a position is the same in every tile (visibility is global), so two tiles meeting at a vertex
// aim at the same colour there.

#include <cstddef>

#include "nodes/common/candidates.h"
#include "nodes/common/texture_patches.h"
#include "nodes/common/window_sampler.h"
#include "scene/image_store.h"
#include "scene/scene.h"

namespace utx::nodes {

struct GlobalReferenceStats {
  std::size_t boundary_vertices = 0;        // tile vertices on the boundary of at least one patch
  std::size_t vertices_without_target = 0;  // no candidate view sees the vertex's window: left unadjusted
  std::size_t samples = 0;                  // window means computed
};

// How the candidate photos' windows are combined into the target. The paper takes the mean; the
// per-channel median gives the same target in every tile too, and ignores a minority of candidates
// that see something else (a car, an occluder missing from the mesh, a misregistered photo).
enum class TargetStatistic { Mean, Median };

// Which vertices are moved to the target. PatchBorders: the paper's patch-boundary vertices (the
// tile's mesh border included), inner vertices left to MVCInterpolate. TileBand: also every vertex
// near another tile (pinned_vertices.h), so two tiles follow the same colour along their border. All:
// every vertex, so MVCInterpolate only fills the vertices without a target.
enum class PinnedVertices { PatchBorders, TileBand, All };

struct GlobalReferenceOptions {
  int window = 5;  // side n of the n x n window
  PinnedVertices pinned = PinnedVertices::All;
  double band_margin = 2.0;  // TileBand: how far beyond another tile's box the band reaches (scene units)
  TargetStatistic target = TargetStatistic::Mean;
  WindowFootprint footprint = WindowFootprint::Surface;
  AdjustmentModel model = AdjustmentModel::Offset;
  // Added to both colours of a gain: in near-black windows the ratio of two small, noisy values says
  // nothing about the exposure (the synthetic photos' pixel noise is 0.01).
  double gain_dark_floor = 0.02;
  // Window requests sampled at once, rounded up to whole views: bounds the node's memory per tile.
  // Not a pipeline parameter (it changes no result); tests make it small to cut many batches.
  std::size_t requests_per_batch = std::size_t{1} << 15;
};

// Fills the adjustments of the boundary vertices of every patch, in options.model (an offset
// target - own, or the log of the gain (target + d) / (own + d) with d = gain_dark_floor, within
// +-log 4); inner vertices are left as they are. A boundary vertex without a target gets its flag
// cleared, so MVCInterpolate fills it. Throws std::invalid_argument when the candidates do not fit
// the mesh or the scene.
GlobalReferenceStats adjust_boundaries_to_global_reference(const scene::Scene& scene,
                                                           const scene::ImageStore& images,
                                                           const scene::TriangleMesh& mesh,
                                                           const Candidates& candidates,
                                                           const GlobalReferenceOptions& options,
                                                           TexturePatches& patches);

}  // namespace utx::nodes
