#pragma once
// GraphCutSelect/nearest_view: per face, the usable candidate seen most head-on. No smoothness
// term, no MRF: a fast baseline and the reference plugin of the framework.

#include <cstdint>
#include <vector>

#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "scene/mesh.h"

namespace utx::plugins {

// Per face, the non-outlier candidate with the largest cos_angle (ties: lower view index), or
// kNoView. Patches counts connected components of equal label over edge-adjacent faces (untextured
// faces form none). Throws std::invalid_argument when the three inputs disagree in size.
nodes::Labeling select_nearest_views(const scene::TriangleMesh& mesh, const nodes::Candidates& candidates,
                                     const nodes::PhotoScores& scores);

// Connected components of faces with equal, valid labels, adjacency through shared edges.
std::size_t count_label_patches(const std::vector<scene::Face>& faces, const std::vector<std::int32_t>& face_view);

}  // namespace utx::plugins
