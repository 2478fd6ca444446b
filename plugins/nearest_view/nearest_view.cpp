#include "plugins/nearest_view/nearest_view.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace utx::plugins {

namespace {

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::size_t count_label_patches(const std::vector<scene::Face>& faces, const std::vector<std::int32_t>& face_view) {
  // Each face contributes its three edges; sorting brings faces sharing an edge together.
  struct EdgeOfFace {
    std::uint32_t a, b;
    std::uint32_t face;
  };
  std::vector<EdgeOfFace> edges;
  edges.reserve(faces.size() * 3);
  for (std::uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = faces[f][k], v = faces[f][(k + 1) % 3];
      edges.push_back({std::min(u, v), std::max(u, v), f});
    }
  std::sort(edges.begin(), edges.end(), [](const EdgeOfFace& x, const EdgeOfFace& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  std::vector<std::size_t> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    for (std::size_t k = i + 1; k < j; ++k) {
      const std::uint32_t f = edges[i].face, g = edges[k].face;
      if (face_view[f] == nodes::kNoView || face_view[f] != face_view[g]) continue;
      parent[find_root(parent, f)] = find_root(parent, g);
    }
    i = j;
  }
  std::size_t patches = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (face_view[f] != nodes::kNoView && find_root(parent, f) == f) ++patches;
  return patches;
}

nodes::Labeling select_nearest_views(const scene::TriangleMesh& mesh, const nodes::Candidates& candidates,
                                     const nodes::PhotoScores& scores) {
  if (candidates.num_faces() != mesh.num_faces())
    throw std::invalid_argument("candidates cover " + std::to_string(candidates.num_faces()) + " faces, the tile has " +
                                std::to_string(mesh.num_faces()));
  if (scores.outlier.size() != candidates.entries.size())
    throw std::invalid_argument("scores have " + std::to_string(scores.outlier.size()) + " outlier flags for " +
                                std::to_string(candidates.entries.size()) + " candidate entries");
  nodes::Labeling labeling;
  labeling.face_view.assign(mesh.num_faces(), nodes::kNoView);
  for (std::size_t f = 0; f < candidates.num_faces(); ++f) {
    float best_cos = 0;
    for (std::size_t e = candidates.face_offsets[f]; e < candidates.face_offsets[f + 1]; ++e) {
      if (scores.outlier[e] != 0) continue;
      const nodes::Candidate& c = candidates.entries[e];
      const auto view = static_cast<std::int32_t>(c.view);
      std::int32_t& chosen = labeling.face_view[f];
      if (chosen == nodes::kNoView || c.cos_angle > best_cos || (c.cos_angle == best_cos && view < chosen)) {
        chosen = view;
        best_cos = c.cos_angle;
      }
    }
    if (labeling.face_view[f] == nodes::kNoView) ++labeling.untextured_faces;
  }
  labeling.patches = count_label_patches(mesh.faces, labeling.face_view);
  labeling.energy = 0;  // no MRF is solved; see the "mrf" stat
  return labeling;
}

}  // namespace utx::plugins
