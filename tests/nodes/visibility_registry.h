#pragma once
// The registry the visibility node tests share: DepthRender, SceneIndex, CoarseVisibility, RayRefine.

#include "graph/registry.h"

namespace utx::nodes {

graph::Registry& visibility_registry();

}  // namespace utx::nodes
