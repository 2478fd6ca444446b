#pragma once
// Tileset's ports (graph/port.h): its type's declaration and every implementation read and write
// through these. In the node's folder, not nodes/common/ports/, because its output packet type is
// the node's own.

#include "graph/port.h"
#include "nodes/common/run_inputs.h"
#include "nodes/tileset/tileset_result.h"

namespace utx::nodes::ports::tileset {

inline constexpr graph::Input<SceneContext> kScene{"scene", "the scene: its tiles, georeference and output folder"};
inline constexpr graph::Output<nodes::tileset::TilesetResult> kTileset{"tileset",
                                                                       "where tileset.json is; nodes, depth, bytes"};

}  // namespace utx::nodes::ports::tileset
