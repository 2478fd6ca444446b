#pragma once

#include "graph/param_table.h"
#include "graph/registry.h"

namespace utx::nodes {

// CoarseVisibility: depth_map (default), tile_local, rays_only.
void register_coarse_visibility(graph::Registry& registry);

void register_depth_map_visibility(graph::Registry& registry);
void register_ray_visibility(graph::Registry& registry);

// The parameters every CoarseVisibility implementation takes.
struct VisibilitySharedOptions {
  double angle_limit_deg = 75.0;
};
const graph::ParamTable<VisibilitySharedOptions>& visibility_shared_params();

}  // namespace utx::nodes
