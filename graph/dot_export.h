#pragma once
// Graphviz dot of a pipeline: run sources as ellipses, global nodes shaded, per-tile nodes as
// boxes; each node shows its type/impl and the parameters that differ from their defaults;
// each edge its ports and packet type.

#include <string>

#include "graph/pipeline.h"

namespace utx::graph {

std::string to_dot(const Pipeline& pipeline);

}  // namespace utx::graph
