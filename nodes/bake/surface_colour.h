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
// names a photo chart), the mean of the chart photo's colour around the vertex's projection (a
// window of 5 x 5 photo pixels, so one noisy pixel does not set the colour of a whole filled
// region) with the face's patch adjustment applied. Black for a vertex no textured face uses.
std::vector<Eigen::Vector3f> textured_vertex_colours(const scene::TriangleMesh& mesh, const std::vector<Chart>& charts,
                                                     const std::vector<std::uint32_t>& face_chart,
                                                     const TexturePatches& patches, const std::vector<scene::View>& views,
                                                     const scene::ImageStore& images,
                                                     const std::vector<std::uint32_t>& vertices);

}  // namespace utx::nodes::bake
