#include "nodes/vertex_adjust/patch_builder.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "nodes/common/edge_uses.h"

namespace utx::nodes {

namespace {

inline constexpr std::uint32_t kUntextured = UINT32_MAX;

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

void check_labeling(const scene::TriangleMesh& mesh, const Labeling& labeling, std::size_t num_views) {
  if (labeling.face_view.size() != mesh.num_faces())
    throw std::invalid_argument("labeling has " + std::to_string(labeling.face_view.size()) +
                                " faces but the tile mesh has " + std::to_string(mesh.num_faces()));
  for (std::size_t f = 0; f < labeling.face_view.size(); ++f) {
    const std::int32_t view = labeling.face_view[f];
    if (view != kNoView && (view < 0 || static_cast<std::size_t>(view) >= num_views))
      throw std::invalid_argument("labeling of face " + std::to_string(f) + " names view " + std::to_string(view) +
                                  ", but the scene has " + std::to_string(num_views) + " views");
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (std::uint32_t v : mesh.faces[f])
      if (v >= mesh.num_vertices())
        throw std::invalid_argument("face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                                    ", but the mesh has " + std::to_string(mesh.num_vertices()) + " vertices");
}

}  // namespace

TexturePatches build_texture_patches(const scene::TriangleMesh& mesh, const Labeling& labeling,
                                     std::size_t num_views) {
  check_labeling(mesh, labeling, num_views);
  const std::size_t num_faces = mesh.num_faces();
  const std::vector<EdgeUse> edges = sorted_edge_uses(mesh);

  std::vector<std::uint32_t> parent(num_faces);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t end = i;
    while (end < edges.size() && edges[end].a == edges[i].a && edges[end].b == edges[i].b) ++end;
    for (std::size_t j = i + 1; j < end; ++j) {
      const std::uint32_t f0 = edges[i].face, f1 = edges[j].face;
      if (labeling.face_view[f0] == kNoView || labeling.face_view[f0] != labeling.face_view[f1]) continue;
      const std::uint32_t r0 = find_root(parent, f0), r1 = find_root(parent, f1);
      if (r0 != r1) parent[std::max(r0, r1)] = std::min(r0, r1);  // the root stays the smallest face
    }
    i = end;
  }

  TexturePatches result;
  result.face_patch.assign(num_faces, kUntextured);
  std::vector<std::uint32_t> patch_of_root(num_faces, kUntextured);
  for (std::size_t f = 0; f < num_faces; ++f) {
    if (labeling.face_view[f] == kNoView) continue;
    const std::uint32_t root = find_root(parent, static_cast<std::uint32_t>(f));
    if (patch_of_root[root] == kUntextured) {
      patch_of_root[root] = static_cast<std::uint32_t>(result.patches.size());
      result.patches.emplace_back();
      result.patches.back().view = labeling.face_view[f];
    }
    result.face_patch[f] = patch_of_root[root];
    result.patches[patch_of_root[root]].faces.push_back(static_cast<std::uint32_t>(f));
  }
  for (auto& patch : result.patches) {
    for (std::uint32_t f : patch.faces)
      for (std::uint32_t v : mesh.faces[f]) patch.vertices.push_back(v);
    std::sort(patch.vertices.begin(), patch.vertices.end());
    patch.vertices.erase(std::unique(patch.vertices.begin(), patch.vertices.end()), patch.vertices.end());
    patch.boundary.assign(patch.vertices.size(), 0);
    patch.adjustment.assign(patch.vertices.size(), Eigen::Vector3f::Zero());
  }

  auto mark = [&](std::uint32_t patch, std::uint32_t vertex) {
    auto& p = result.patches[patch];
    p.boundary[static_cast<std::size_t>(p.local_index(vertex))] = 1;
  };
  // Patch edges with a single face of that patch.
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t end = i;
    while (end < edges.size() && edges[end].a == edges[i].a && edges[end].b == edges[i].b) ++end;
    for (std::size_t j = i; j < end; ++j) {
      const std::uint32_t patch = result.face_patch[edges[j].face];
      if (patch == kUntextured) continue;
      std::size_t same = 0;
      for (std::size_t k = i; k < end; ++k) same += result.face_patch[edges[k].face] == patch;
      if (same == 1) {
        mark(patch, edges[j].a);
        mark(patch, edges[j].b);
      }
    }
    i = end;
  }
  // Vertices whose incident faces belong to more than one patch (or are partly untextured).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_patch;
  vertex_patch.reserve(num_faces * 3);
  for (std::size_t f = 0; f < num_faces; ++f)
    for (std::uint32_t v : mesh.faces[f]) vertex_patch.emplace_back(v, result.face_patch[f]);
  std::sort(vertex_patch.begin(), vertex_patch.end());
  vertex_patch.erase(std::unique(vertex_patch.begin(), vertex_patch.end()), vertex_patch.end());
  for (std::size_t i = 0; i < vertex_patch.size();) {
    std::size_t end = i;
    while (end < vertex_patch.size() && vertex_patch[end].first == vertex_patch[i].first) ++end;
    if (end - i > 1)
      for (std::size_t j = i; j < end; ++j)
        if (vertex_patch[j].second != kUntextured) mark(vertex_patch[j].second, vertex_patch[j].first);
    i = end;
  }
  return result;
}

}  // namespace utx::nodes
