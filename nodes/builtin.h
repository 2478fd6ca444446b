#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// Adds every built-in node implementation to the registry. Called explicitly by the application
// and by tests; no static-initialisation registration anywhere.
void register_builtin_nodes(graph::Registry& registry);

}  // namespace utx::nodes
