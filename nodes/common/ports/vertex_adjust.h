#pragma once
// VertexAdjust's ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"

namespace utx::nodes::ports::vertex_adjust {

inline constexpr graph::Input<SceneContext> kScene{"scene", "cameras and photos"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh"};
inline constexpr graph::Input<Candidates> kCandidates{"candidates", "per-vertex global candidate views (refined)",
                                                      true};
inline constexpr graph::Input<Labeling> kLabeling{"labeling", "one view per face"};
inline constexpr graph::Output<TexturePatches> kPatches{"patches", "texture patches with per-vertex colour adjustments"};

}  // namespace utx::nodes::ports::vertex_adjust
