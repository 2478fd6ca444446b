#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// SceneIndex/vdb (default).
void register_scene_index(graph::Registry& registry);

}  // namespace utx::nodes
