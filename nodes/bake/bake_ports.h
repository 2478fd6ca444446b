#pragma once
// Bake's ports (graph/port.h): its type's declaration and every implementation read and write
// through these. In the node's folder, not nodes/common/ports/, because its output packet type is
// the node's own.

#include "graph/port.h"
#include "nodes/bake/baked_tile.h"
#include "nodes/common/labeling.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"

namespace utx::nodes::ports::bake {

inline constexpr graph::Input<SceneContext> kScene{"scene", "cameras, photos and the image cache"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh and output folder"};
inline constexpr graph::Input<Labeling> kLabeling{"labeling", "the view chosen for each face"};
inline constexpr graph::Input<TexturePatches> kPatches{"patches", "texture patches with per-vertex colour adjustments"};
inline constexpr graph::Output<BakedTile> kResult{"result", "written files, counts, atlas fill, timings"};

}  // namespace utx::nodes::ports::bake
