#include "nodes/depth_render/depth_raycast.h"

#include <algorithm>
#include <cmath>

namespace utx::nodes {

void ray_cast_depth(const scene::RayCaster& rays, const scene::TriangleMesh& mesh, const scene::Camera& camera,
                    DepthBuffer& buffer) {
  // Only the pixels the tile can cover; all of them if part of the tile is behind the camera.
  double x_lo = buffer.width, y_lo = buffer.height, x_hi = 0, y_hi = 0;
  bool all_in_front = true;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const ProjectedVertex p = project_vertex(camera, v, buffer.scale);
    if (!p.valid) {
      all_in_front = false;
      break;
    }
    x_lo = std::min(x_lo, p.q.x());
    y_lo = std::min(y_lo, p.q.y());
    x_hi = std::max(x_hi, p.q.x());
    y_hi = std::max(y_hi, p.q.y());
  }
  if (!all_in_front) x_lo = y_lo = 0, x_hi = buffer.width, y_hi = buffer.height;
  const int x0 = static_cast<int>(std::clamp(std::floor(x_lo), 0.0, double(buffer.width)));
  const int x1 = static_cast<int>(std::clamp(std::ceil(x_hi), 0.0, double(buffer.width)));
  const int y0 = static_cast<int>(std::clamp(std::floor(y_lo), 0.0, double(buffer.height)));
  const int y1 = static_cast<int>(std::clamp(std::ceil(y_hi), 0.0, double(buffer.height)));
  const Eigen::Vector3f origin = camera.center().cast<float>();
  const Eigen::Vector3d axis = camera.rotation().row(2).transpose();
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Eigen::Vector2d photo((x + 0.5) / buffer.scale.x(), (y + 0.5) / buffer.scale.y());
      const Eigen::Vector3d dir = camera.unproject_direction(photo);
      const scene::RayHit hit = rays.intersect(origin, dir.cast<float>());
      if (!hit.hit()) continue;
      float& d = buffer.depth[static_cast<std::size_t>(y) * buffer.width + x];
      d = std::min(d, static_cast<float>(hit.t * dir.dot(axis)));
    }
}

}  // namespace utx::nodes
