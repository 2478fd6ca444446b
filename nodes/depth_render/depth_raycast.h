#pragma once
// The ray-cast alternative to rasterisation (DepthRender impl "embree"): one Embree ray per
// depth-map pixel centre inside the tile's projected bounds. Exact also under lens distortion,
// but far slower (docs/visibility.md).

#include "nodes/depth_render/depth_rasteriser.h"
#include "scene/raycaster.h"

namespace utx::nodes {

// Keeps the per-pixel minimum of `buffer` and the first hits of `rays` (built from `mesh`).
void ray_cast_depth(const scene::RayCaster& rays, const scene::TriangleMesh& mesh, const scene::Camera& camera,
                    DepthBuffer& buffer);

}  // namespace utx::nodes
