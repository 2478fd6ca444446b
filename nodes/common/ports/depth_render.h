#pragma once
// DepthRender's ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/run_inputs.h"

namespace utx::nodes::ports::depth_render {

inline constexpr graph::Input<SceneContext> kScene{"scene", "the scene: views and tile meshes"};
inline constexpr graph::Output<DepthMaps> kDepth{"depth", "one depth map per view, read through the image cache"};

}  // namespace utx::nodes::ports::depth_render
