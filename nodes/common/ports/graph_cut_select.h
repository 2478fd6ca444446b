#pragma once
// GraphCutSelect's ports (graph/port.h): its type's declaration and every implementation, plugins
// included, read and write through these.

#include "graph/port.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/run_inputs.h"

namespace utx::nodes::ports::graph_cut_select {

inline constexpr graph::Input<TileInput> kTile{"tile", "the tile's mesh (face adjacency)"};
inline constexpr graph::Input<Candidates> kCandidates{"candidates", "visible (face, view) pairs"};
inline constexpr graph::Input<PhotoScores> kScores{"scores", "data term and outlier flag per pair"};
inline constexpr graph::Output<Labeling> kLabeling{"labeling", "one view per face, or -1 (untextured)"};

}  // namespace utx::nodes::ports::graph_cut_select
