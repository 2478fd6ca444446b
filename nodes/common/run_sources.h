#pragma once
// The run sources every texturing pipeline is wired to: the scene (once per run) and the tile
// (run_inputs.h has their packets).

#include "graph/pipeline.h"

namespace utx::nodes {

inline graph::RunSources texturing_run_sources() {
  return {{"scene", "Scene", graph::Scope::Global}, {"tile", "Tile", graph::Scope::PerTile}};
}

}  // namespace utx::nodes
