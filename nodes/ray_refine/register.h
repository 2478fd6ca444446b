#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// RayRefine/embree_vdb (default).
void register_ray_refine(graph::Registry& registry);

}  // namespace utx::nodes
