#include "nodes/graph_cut_select/selection_problem.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace utx::nodes {

Cost SelectionProblem::cost_of(std::size_t f, std::int32_t view) const {
  const auto face_labels = labels_of(f);
  const auto it = std::lower_bound(face_labels.begin(), face_labels.end(), view);
  if (it == face_labels.end() || *it != view) return -1;
  return data_cost[label_offsets[f] + static_cast<std::size_t>(it - face_labels.begin())];
}

namespace {

double quality_percentile(const PhotoScores& scores, double fraction) {
  std::vector<float> q;
  q.reserve(scores.quality.size());
  for (std::size_t e = 0; e < scores.quality.size(); ++e)
    if (!scores.outlier[e]) q.push_back(scores.quality[e]);
  if (q.empty()) return 0;
  const std::size_t k = std::min(q.size() - 1, static_cast<std::size_t>(fraction * static_cast<double>(q.size())));
  std::nth_element(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(k), q.end());
  return q[k];
}

}  // namespace

SelectionProblem build_selection_problem(const scene::TriangleMesh& mesh, const Candidates& candidates,
                                         const PhotoScores& scores, const SelectionOptions& options) {
  const std::size_t num_faces = mesh.num_faces();
  if (candidates.num_faces() != num_faces)
    throw std::invalid_argument("candidates cover " + std::to_string(candidates.num_faces()) +
                                " faces but the tile mesh has " + std::to_string(num_faces));
  const std::size_t n = candidates.entries.size();
  if (scores.quality.size() != n || scores.outlier.size() != n)
    throw std::invalid_argument("photo scores hold " + std::to_string(scores.quality.size()) + " qualities and " +
                                std::to_string(scores.outlier.size()) + " outlier flags for " + std::to_string(n) +
                                " candidate pairs");

  SelectionProblem problem;
  problem.adjacency = build_face_adjacency(mesh);
  problem.potts = static_cast<Cost>(std::llround(options.potts_weight * kCostScale));
  problem.label_offsets.assign(num_faces + 1, 0);

  const double percentile = options.normalization == QualityNormalization::Percentile ? quality_percentile(scores, 0.995) : 0;
  for (std::size_t f = 0; f < num_faces; ++f) {
    const std::size_t begin = candidates.face_offsets[f];
    const std::size_t end = candidates.face_offsets[f + 1];
    double face_max = 0;
    for (std::size_t e = begin; e < end; ++e)
      if (!scores.outlier[e]) face_max = std::max(face_max, static_cast<double>(scores.quality[e]));
    const double norm = options.normalization == QualityNormalization::Percentile ? percentile : face_max;
    std::size_t kept = 0;
    for (std::size_t e = begin; e < end; ++e) {
      if (scores.outlier[e]) continue;
      const double quality = scores.quality[e];
      if (!(quality >= 0) || !std::isfinite(quality))
        throw std::invalid_argument("photo scores: face " + std::to_string(f) + ", view " +
                                    std::to_string(candidates.entries[e].view) + " has quality " +
                                    std::to_string(quality) + " (must be finite and non-negative)");
      const double normalised = norm > 0 ? std::min(1.0, quality / norm) : 0.0;
      problem.labels.push_back(static_cast<std::int32_t>(candidates.entries[e].view));
      problem.data_cost.push_back(static_cast<Cost>(std::llround((1.0 - normalised) * kCostScale)));
      ++kept;
    }
    if (begin == end) ++problem.faces_without_candidates;
    else if (kept == 0) ++problem.faces_all_rejected;
    problem.label_offsets[f + 1] = static_cast<std::uint32_t>(problem.labels.size());
  }
  return problem;
}

Cost energy(const SelectionProblem& problem, std::span<const std::int32_t> face_view) {
  Cost total = 0;
  for (std::size_t f = 0; f < face_view.size(); ++f) {
    if (face_view[f] == kNoView) continue;
    const Cost c = problem.cost_of(f, face_view[f]);
    if (c < 0) throw std::logic_error("labeling gives face " + std::to_string(f) + " a view it may not take");
    total += c;
  }
  for (const auto& [f, g] : problem.adjacency.pairs)
    if (face_view[f] != kNoView && face_view[g] != kNoView && face_view[f] != face_view[g]) total += problem.potts;
  return total;
}

std::size_t count_patches(const FaceAdjacency& adjacency, std::span<const std::int32_t> face_view) {
  std::vector<std::uint32_t> parent(face_view.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [f, g] : adjacency.pairs)
    if (face_view[f] != kNoView && face_view[f] == face_view[g]) parent[find(f)] = find(g);
  std::size_t patches = 0;
  for (std::uint32_t f = 0; f < face_view.size(); ++f)
    if (face_view[f] != kNoView && find(f) == f) ++patches;
  return patches;
}

std::vector<std::int32_t> best_view_labeling(const SelectionProblem& problem) {
  std::vector<std::int32_t> face_view(problem.num_faces(), kNoView);
  for (std::size_t f = 0; f < problem.num_faces(); ++f) {
    Cost best = -1;
    for (std::size_t k = problem.label_offsets[f]; k < problem.label_offsets[f + 1]; ++k)
      if (best < 0 || problem.data_cost[k] < best) {
        best = problem.data_cost[k];
        face_view[f] = problem.labels[k];
      }
  }
  return face_view;
}

}  // namespace utx::nodes
