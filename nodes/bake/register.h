#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// Bake (impl "atlas"): charts, atlas pages, textured OBJ + glTF and the per-face sidecar.
void register_bake(graph::Registry& registry);

}  // namespace utx::nodes
