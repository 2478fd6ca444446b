#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// DepthRender: raster (default), embree.
void register_depth_render(graph::Registry& registry);

}  // namespace utx::nodes
