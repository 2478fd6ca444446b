#pragma once
// SceneIndex's ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"

namespace utx::nodes::ports::scene_index {

inline constexpr graph::Input<SceneContext> kScene{"scene", "the scene: tile meshes"};
inline constexpr graph::Output<SceneIndexPacket> kIndex{"index", "occupancy index of the whole scene"};

}  // namespace utx::nodes::ports::scene_index
