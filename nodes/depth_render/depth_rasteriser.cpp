#include "nodes/depth_render/depth_rasteriser.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::nodes {

DepthBuffer::DepthBuffer(int w, int h, Eigen::Vector2d s)
    : width(w), height(h), scale(s),
      depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), std::numeric_limits<float>::infinity()) {}

DepthBuffer make_depth_buffer(const scene::Camera& camera, double resolution) {
  const int w = std::max(1, static_cast<int>(std::lround(camera.width() * resolution)));
  const int h = std::max(1, static_cast<int>(std::lround(camera.height() * resolution)));
  return DepthBuffer(w, h, Eigen::Vector2d(double(w) / camera.width(), double(h) / camera.height()));
}

std::size_t rasterise_depth(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                            const scene::Camera& camera, DepthBuffer& buffer) {
  std::vector<ProjectedVertex> projected(mesh.vertices.size());
  const ViewCone cone(camera);
  std::size_t drawn = 0;
  for (const FaceBlock& block : blocks) {
    if (!cone.may_see(block.lo, block.hi)) continue;
    for (const std::uint32_t v : block.vertices) projected[v] = project_vertex(camera, mesh.vertices[v], buffer.scale);
    for (const std::uint32_t f : block.faces) {
      const scene::Face& face = mesh.faces[f];
      const ProjectedVertex &a = projected[face[0]], &b = projected[face[1]], &c = projected[face[2]];
      if (!a.valid || !b.valid || !c.valid) continue;
      // Pixel centres (x + 0.5) inside the bounding box, found before the triangle's setup (four
      // divisions): a face smaller than a depth-map pixel often covers no pixel centre at all.
      const Eigen::Vector2d lo = a.q.cwiseMin(b.q).cwiseMin(c.q), hi = a.q.cwiseMax(b.q).cwiseMax(c.q);
      const int x0 = std::max(0, static_cast<int>(std::ceil(lo.x() - 0.5)));
      const int x1 = std::min(buffer.width - 1, static_cast<int>(std::floor(hi.x() - 0.5)));
      const int y0 = std::max(0, static_cast<int>(std::ceil(lo.y() - 0.5)));
      const int y1 = std::min(buffer.height - 1, static_cast<int>(std::floor(hi.y() - 0.5)));
      if (x0 > x1 || y0 > y1) continue;
      const ScreenTriangle tri(a, b, c);
      if (!tri.valid()) continue;
      ++drawn;
      for (int y = y0; y <= y1; ++y) {
        float* row = buffer.depth.data() + static_cast<std::size_t>(y) * buffer.width;
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2d p(x + 0.5, y + 0.5);
          if (tri.weights(p).minCoeff() < 0) continue;
          row[x] = std::min(row[x], tri.depth_at(p));
        }
      }
    }
  }
  return drawn;
}

}  // namespace utx::nodes
