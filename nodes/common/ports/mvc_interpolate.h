#pragma once
// MVCInterpolate's ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"

namespace utx::nodes::ports::mvc_interpolate {

inline constexpr graph::Input<SceneContext> kScene{"scene",
                                                   "cameras (the embedding is the projection into the patch's photo)"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh"};
inline constexpr graph::Input<TexturePatches> kPatchesIn{"patches", "patches with boundary adjustments"};
inline constexpr graph::Output<TexturePatches> kPatches{"patches", "patches with every vertex adjusted"};

}  // namespace utx::nodes::ports::mvc_interpolate
