#include "nodes/tileset/tile_surface.h"

#include <algorithm>
#include <array>
#include <map>
#include <tuple>

namespace utx::nodes::tileset {

std::vector<std::size_t> primitives_of_tile(const LodMesh& mesh, const std::string& tile) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < mesh.primitives.size(); ++i)
    if (mesh.primitives[i].tile == tile) out.push_back(i);
  return out;
}

std::vector<std::string> tiles_of(const LodMesh& mesh) {
  std::vector<std::string> out;
  for (const auto& p : mesh.primitives)
    if (std::find(out.begin(), out.end(), p.tile) == out.end()) out.push_back(p.tile);
  return out;
}

TileSurface weld_tile_surface(const LodMesh& mesh, const std::vector<std::size_t>& primitives) {
  TileSurface s;
  std::map<std::array<float, 3>, std::uint32_t> id_of;
  std::vector<Eigen::Vector3f> normal_sum;
  for (const std::size_t index : primitives) {
    const LodPrimitive& p = mesh.primitives.at(index);
    std::vector<std::uint32_t> welded(p.positions.size());
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
      const Eigen::Vector3f& v = p.positions[i];
      auto [it, fresh] = id_of.emplace(std::array<float, 3>{v.x(), v.y(), v.z()}, static_cast<std::uint32_t>(s.positions.size()));
      if (fresh) {
        s.positions.push_back(v);
        s.views.push_back(p.views[i]);
        normal_sum.push_back(Eigen::Vector3f::Zero());
      }
      normal_sum[it->second] += p.normals[i];
      welded[i] = it->second;
    }
    for (const std::uint32_t i : p.indices) s.indices.push_back(welded[i]);
  }
  s.normals.resize(s.positions.size());
  for (std::size_t i = 0; i < s.normals.size(); ++i) {
    const float n = normal_sum[i].norm();
    s.normals[i] = n > 0 ? Eigen::Vector3f(normal_sum[i] / n) : Eigen::Vector3f(0, 1, 0);
  }
  return s;
}

std::vector<Eigen::Vector3f> open_edge_positions(const TileSurface& s) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(s.indices.size());
  for (std::size_t f = 0; f + 2 < s.indices.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = s.indices[f + k], b = s.indices[f + (k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<char> on_border(s.positions.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) on_border[edges[i].first] = on_border[edges[i].second] = 1;
    i = j;
  }
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < s.positions.size(); ++i)
    if (on_border[i]) out.push_back(s.positions[i]);
  return out;
}

std::vector<Eigen::Vector3f> tile_border_positions(const LodMesh& mesh, const std::string& tile) {
  return open_edge_positions(weld_tile_surface(mesh, primitives_of_tile(mesh, tile)));
}

}  // namespace utx::nodes::tileset
