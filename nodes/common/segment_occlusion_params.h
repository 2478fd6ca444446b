#pragma once
// The parameters of the exact segment test (scene/index/segment_occlusion.h), declared once for
// every node that runs it (CoarseVisibility/rays_only, RayRefine).

#include "graph/param_table.h"
#include "scene/index/segment_occlusion.h"

namespace utx::nodes {

inline const graph::ParamTable<scene::SegmentOcclusionOptions>& segment_occlusion_params() {
  static const auto table = graph::ParamTable<scene::SegmentOcclusionOptions>().real(
      "index_skip_voxels", &scene::SegmentOcclusionOptions::index_skip_voxels, 0.0, 64.0,
      "index hits nearer than this many voxels (over the viewing-angle cosine) are the point's own surface");
  return table;
}

}  // namespace utx::nodes
