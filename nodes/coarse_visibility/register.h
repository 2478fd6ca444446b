#pragma once

#include "graph/param.h"
#include "graph/registry.h"

namespace utx::nodes {

// CoarseVisibility: depth_map (default), tile_local, rays_only.
void register_coarse_visibility(graph::Registry& registry);

void register_depth_map_visibility(graph::Registry& registry);
void register_ray_visibility(graph::Registry& registry);
graph::ParamSpec visibility_angle_param();

}  // namespace utx::nodes
