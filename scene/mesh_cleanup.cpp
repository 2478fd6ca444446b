#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/parallel_sort.h>

#include "scene/mesh_readers.h"

namespace utx::scene {
namespace {

bool is_degenerate(const TriangleMesh& mesh, const Face& f) {
  if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return true;
  const Eigen::Vector3f& a = mesh.vertices[f[0]];
  const Eigen::Vector3f e1 = mesh.vertices[f[1]] - a, e2 = mesh.vertices[f[2]] - a;
  return e1.cross(e2).squaredNorm() == 0.0f;
}

struct SortedFace {
  std::array<std::uint32_t, 3> v;
  std::uint32_t index;
  bool operator<(const SortedFace& o) const { return v != o.v ? v < o.v : index < o.index; }
};

}  // namespace

void clean_mesh(TriangleMesh& mesh, MeshReport& report) {
  const std::size_t n = mesh.faces.size();
  std::vector<char> keep(n, 1);
  for (std::size_t f = 0; f < n; ++f) {
    if (is_degenerate(mesh, mesh.faces[f])) {
      keep[f] = 0;
      ++report.degenerate_faces_removed;
    }
  }

  // Sorting by (vertex set, original index) makes "keep the first" independent of the sort's
  // internal order, so the result is deterministic even with a parallel sort.
  std::vector<SortedFace> sorted;
  sorted.reserve(n);
  for (std::size_t f = 0; f < n; ++f) {
    if (!keep[f]) continue;
    std::array<std::uint32_t, 3> v = mesh.faces[f];
    std::sort(v.begin(), v.end());
    sorted.push_back({v, static_cast<std::uint32_t>(f)});
  }
  tbb::parallel_sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].v == sorted[i - 1].v) {
      keep[sorted[i].index] = 0;
      ++report.duplicate_faces_removed;
    }
  }

  std::size_t out = 0;
  for (std::size_t f = 0; f < n; ++f)
    if (keep[f]) mesh.faces[out++] = mesh.faces[f];
  mesh.faces.resize(out);

  std::vector<std::uint64_t> edges;
  edges.reserve(3 * out);
  std::vector<char> referenced(mesh.vertices.size(), 0);
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      edges.push_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b));
      referenced[a] = 1;
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i > 2) ++report.non_manifold_edges;
    i = j;
  }
  report.unreferenced_vertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 0));
}

}  // namespace utx::scene
