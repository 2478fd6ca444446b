#pragma once
// What the textured surface looks like at a vertex: the colour Bake gives its texels there, so
// that what is filled in next to it (nodes/bake/unseen_fill.h) continues it without a step.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/bake/chart.h"
#include "nodes/common/texture_patches.h"
#include "scene/image_store.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes::bake {

// The adjustment `patch` gives `vertex`; zero where it has none, and for vertices MVCInterpolate
// has not filled yet when the input is incomplete.
Eigen::Vector3f patch_adjustment(const TexturePatch& patch, std::uint32_t vertex, bool complete);

// Per entry of `vertices`, linear RGB: over the textured faces that use the vertex (face_chart
// names a photo chart), the chart photo's bilinear colour at the vertex's projection with the
// face's patch adjustment applied (what the face's texels show there), averaged with weights that
// favour the faces
// whose normal agrees with that of the vertex's faces without a chart (the surface being filled).
// Black for a vertex no textured face uses.
std::vector<Eigen::Vector3f> textured_vertex_colours(const scene::TriangleMesh& mesh, const std::vector<Chart>& charts,
                                                     const std::vector<std::uint32_t>& face_chart,
                                                     const TexturePatches& patches, const std::vector<scene::View>& views,
                                                     const scene::ImageStore& images,
                                                     const std::vector<std::uint32_t>& vertices);

}  // namespace utx::nodes::bake
