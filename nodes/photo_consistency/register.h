#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// PhotoConsistency: impl "mean_shift" (default).
void register_photo_consistency(graph::Registry& registry);

}  // namespace utx::nodes
