#include "nodes/bake/padding_edges.h"

#include <algorithm>
#include <cstddef>

#include "nodes/common/edge_uses.h"

namespace utx::nodes::bake {

namespace {

double median_edge_length(const scene::TriangleMesh& mesh) {
  std::vector<float> lengths;
  lengths.reserve(3 * mesh.num_faces());
  for (const scene::Face& face : mesh.faces)
    for (int e = 0; e < 3; ++e) lengths.push_back((mesh.vertices[face[(e + 1) % 3]] - mesh.vertices[face[e]]).norm());
  if (lengths.empty()) return 0;
  auto middle = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), middle, lengths.end());
  return *middle;
}

int edge_index(const scene::Face& face, std::uint32_t a, std::uint32_t b) {
  for (int e = 0; e < 3; ++e) {
    const std::uint32_t x = face[e], y = face[(e + 1) % 3];
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  return -1;
}

}  // namespace

std::vector<std::uint8_t> photo_padding_edges(const scene::TriangleMesh& mesh, const scene::Box3& tile_box) {
  std::vector<std::uint8_t> mask(mesh.num_faces(), 0);
  const double reach = 2.0 * median_edge_length(mesh);
  const auto near_a_cut = [&](std::uint32_t v) {
    const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
    return p.x() - tile_box.min.x() < reach || tile_box.max.x() - p.x() < reach || p.y() - tile_box.min.y() < reach ||
           tile_box.max.y() - p.y() < reach;
  };
  const std::vector<EdgeUse> uses = sorted_edge_uses(mesh);
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin + 1;
    while (end < uses.size() && uses[end].a == uses[begin].a && uses[end].b == uses[begin].b) ++end;
    const bool continues = end - begin > 1 || (near_a_cut(uses[begin].a) && near_a_cut(uses[begin].b));
    if (continues)
      for (std::size_t u = begin; u < end; ++u) {
        const int e = edge_index(mesh.faces[uses[u].face], uses[u].a, uses[u].b);
        if (e >= 0) mask[uses[u].face] |= static_cast<std::uint8_t>(1u << e);
      }
    begin = end;
  }
  return mask;
}

}  // namespace utx::nodes::bake
