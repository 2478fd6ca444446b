#pragma once
// The run sources every utexgen command knows: what `validate`, `dot` and `run` accept as bare
// names in a pipeline's "inputs". One place, so validation and execution agree.

#include "graph/pipeline.h"

namespace utx::app {

inline constexpr const char* kSceneSource = "scene";  // utx::nodes::SceneContext, once per run
inline constexpr const char* kTileSource = "tile";    // utx::nodes::TileInput, one per tile

inline graph::RunSources run_sources() {
  return {{kSceneSource, "Scene", graph::Scope::Global}, {kTileSource, "Tile", graph::Scope::PerTile}};
}

}  // namespace utx::app
