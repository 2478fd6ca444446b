#pragma once
// PhotoConsistency's ports (graph/port.h): its type's declaration and every implementation read
// and write through these.

#include "graph/port.h"
#include "nodes/common/candidates.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/run_inputs.h"

namespace utx::nodes::ports::photo_consistency {

inline constexpr graph::Input<SceneContext> kScene{"scene", "cameras and photos"};
inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh"};
inline constexpr graph::Input<Candidates> kCandidates{"candidates", "visible (face, view) pairs"};
inline constexpr graph::Output<PhotoScores> kScores{"scores", "quality, mean colour and outlier flag per candidate"};

}  // namespace utx::nodes::ports::photo_consistency
