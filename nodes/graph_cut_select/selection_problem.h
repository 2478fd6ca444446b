#pragma once
// The view-selection MRF of one tile (seed 001 eq. 13): per face, the views it may take (its
// candidates that passed the photo-consistency test) with a data cost each, plus a Potts
// smoothness cost per pair of adjacent faces with different views. Costs are integers (fixed
// point) so that energies compare exactly and every solver is reproducible.

#include <cstdint>
#include <span>
#include <vector>

#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/graph_cut_select/face_adjacency.h"

namespace utx::nodes {

using Cost = std::int64_t;
inline constexpr double kCostScale = 1e4;  // one cost unit = 1e-4 of a normalised data cost

enum class QualityNormalization {
  Percentile,  // MVS-Texturing: quality / (99.5th percentile of the tile's qualities), capped at 1
  FaceMax,     // quality / (best quality of the face): independent of the tile
};

struct SelectionOptions {
  double potts_weight = 1.0;  // smoothness cost of a seam edge, in normalised data-cost units
  QualityNormalization normalization = QualityNormalization::Percentile;
};

struct SelectionProblem {
  FaceAdjacency adjacency;
  std::vector<std::uint32_t> label_offsets;  // num_faces + 1
  std::vector<std::int32_t> labels;          // view indices, ascending per face
  std::vector<Cost> data_cost;               // aligned with labels: round(kCostScale * (1 - normalised quality))
  Cost potts = 0;
  std::size_t faces_without_candidates = 0;
  std::size_t faces_all_rejected = 0;  // had candidates, every one an outlier

  std::size_t num_faces() const { return label_offsets.size() - 1; }
  std::span<const std::int32_t> labels_of(std::size_t f) const {
    return {labels.data() + label_offsets[f], labels.data() + label_offsets[f + 1]};
  }
  // Data cost of view `view` for face f, or -1 when the face may not take it.
  Cost cost_of(std::size_t f, std::int32_t view) const;
};

SelectionProblem build_selection_problem(const scene::TriangleMesh& mesh, const Candidates& candidates,
                                         const PhotoScores& scores, const SelectionOptions& options);

// Data terms plus Potts terms between textured neighbours (a neighbour left untextured adds the
// same cost whatever the face takes, so it is left out).
Cost energy(const SelectionProblem& problem, std::span<const std::int32_t> face_view);
// Connected components of faces with the same view (untextured faces form none).
std::size_t count_patches(const FaceAdjacency& adjacency, std::span<const std::int32_t> face_view);
// Lowest data cost per face (ties: lowest view index); kNoView for faces without a label.
std::vector<std::int32_t> best_view_labeling(const SelectionProblem& problem);

}  // namespace utx::nodes
