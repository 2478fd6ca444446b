#pragma once
// CoarseVisibility's ports (graph/port.h): its type's declaration and every implementation read
// and write through these.

#include "graph/port.h"
#include "nodes/common/candidates.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"

namespace utx::nodes::ports::coarse_visibility {

inline constexpr graph::Input<SceneContext> kScene{"scene", "the scene"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh and views"};
inline constexpr graph::Input<DepthMaps> kDepth{"depth", "global depth maps (DepthRender)", true};
inline constexpr graph::Input<SceneIndexPacket> kIndex{"index", "occupancy index of the whole scene", true};
inline constexpr graph::Output<Candidates> kCandidates{"candidates", "candidate views per face and vertex"};

}  // namespace utx::nodes::ports::coarse_visibility
