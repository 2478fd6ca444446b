#include "nodes/graph_cut_select/face_adjacency.h"

#include <algorithm>
#include <tuple>

namespace utx::nodes {

FaceAdjacency build_face_adjacency(const scene::TriangleMesh& mesh) {
  struct EdgeUse {
    std::uint32_t a, b, face;
    bool operator<(const EdgeUse& o) const { return std::tie(a, b, face) < std::tie(o.a, o.b, o.face); }
  };
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.faces.size() * 3);
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = mesh.faces[f][k];
      const std::uint32_t v = mesh.faces[f][(k + 1) % 3];
      if (u != v) uses.push_back({std::min(u, v), std::max(u, v), f});
    }
  std::sort(uses.begin(), uses.end());

  FaceAdjacency adjacency;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
    for (std::size_t p = i; p < j; ++p)
      for (std::size_t q = p + 1; q < j; ++q)
        if (uses[p].face != uses[q].face) adjacency.pairs.emplace_back(uses[p].face, uses[q].face);
    i = j;
  }
  std::sort(adjacency.pairs.begin(), adjacency.pairs.end());
  adjacency.pairs.erase(std::unique(adjacency.pairs.begin(), adjacency.pairs.end()), adjacency.pairs.end());

  adjacency.offsets.assign(mesh.faces.size() + 1, 0);
  for (const auto& [f, g] : adjacency.pairs) {
    ++adjacency.offsets[f + 1];
    ++adjacency.offsets[g + 1];
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) adjacency.offsets[f + 1] += adjacency.offsets[f];
  adjacency.neighbours.resize(adjacency.offsets.back());
  std::vector<std::uint32_t> cursor(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
  for (const auto& [f, g] : adjacency.pairs) {
    adjacency.neighbours[cursor[f]++] = g;
    adjacency.neighbours[cursor[g]++] = f;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    std::sort(adjacency.neighbours.begin() + adjacency.offsets[f], adjacency.neighbours.begin() + adjacency.offsets[f + 1]);
  return adjacency;
}

}  // namespace utx::nodes
