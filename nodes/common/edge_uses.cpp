#include "nodes/common/edge_uses.h"

#include <algorithm>
#include <tuple>
#include <utility>

namespace utx::nodes {

std::vector<EdgeUse> sorted_edge_uses(const scene::TriangleMesh& mesh) {
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.num_faces() * 3);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& face = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = face[k], b = face[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      uses.push_back({a, b, static_cast<std::uint32_t>(f)});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  return uses;
}

}  // namespace utx::nodes
