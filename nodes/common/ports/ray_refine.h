#pragma once
// RayRefine's ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/candidates.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"

namespace utx::nodes::ports::ray_refine {

inline constexpr graph::Input<SceneContext> kScene{"scene", "the scene"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh"};
inline constexpr graph::Input<Candidates> kCandidatesIn{"candidates", "coarse candidates, some Undecided"};
inline constexpr graph::Input<SceneIndexPacket> kIndex{"index", "occupancy index of the whole scene"};
inline constexpr graph::Output<Candidates> kCandidates{"candidates", "candidates, all Visible"};

}  // namespace utx::nodes::ports::ray_refine
