#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// GraphCutSelect: impls "alpha_expansion" (default), "best_view", "icm".
void register_graph_cut_select(graph::Registry& registry);

}  // namespace utx::nodes
