#include "nodes/common/view_culling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::nodes {

std::vector<FaceBlock> make_face_blocks(const scene::TriangleMesh& mesh, std::size_t faces_per_block) {
  const std::size_t num_faces = mesh.num_faces();
  if (num_faces == 0) return {};
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Eigen::Vector2d> centroids(num_faces);
  for (std::size_t f = 0; f < num_faces; ++f) {
    centroids[f] = mesh.face_centroid(f).head<2>();
    lo = lo.cwiseMin(centroids[f]);
    hi = hi.cwiseMax(centroids[f]);
  }
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(num_faces) / double(faces_per_block)))));
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-12));
  auto cell = [&](const Eigen::Vector2d& c) {
    const int i = std::clamp(static_cast<int>((c.x() - lo.x()) / extent.x() * side), 0, side - 1);
    const int j = std::clamp(static_cast<int>((c.y() - lo.y()) / extent.y() * side), 0, side - 1);
    return static_cast<std::size_t>(j) * side + i;
  };
  std::vector<FaceBlock> blocks(static_cast<std::size_t>(side) * side);
  for (std::size_t f = 0; f < num_faces; ++f) blocks[cell(centroids[f])].faces.push_back(static_cast<std::uint32_t>(f));
  std::erase_if(blocks, [](const FaceBlock& b) { return b.faces.empty(); });

  std::vector<std::uint8_t> owned(mesh.num_vertices(), 0);
  for (FaceBlock& block : blocks) {
    for (const std::uint32_t f : block.faces)
      for (const std::uint32_t v : mesh.faces[f]) block.vertices.push_back(v);
    std::sort(block.vertices.begin(), block.vertices.end());
    block.vertices.erase(std::unique(block.vertices.begin(), block.vertices.end()), block.vertices.end());
    block.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    block.hi = -block.lo;
    for (const std::uint32_t v : block.vertices) {
      const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
      block.lo = block.lo.cwiseMin(p);
      block.hi = block.hi.cwiseMax(p);
      if (!owned[v]) {
        owned[v] = 1;
        block.own_vertices.push_back(v);
      }
    }
  }
  return blocks;
}

ViewCone::ViewCone(const scene::Camera& camera) : rotation_(camera.rotation()), translation_(camera.translation()) {
  const scene::Intrinsics& k = camera.intrinsics();
  if (!(k.fx > 0 && k.fy > 0 && k.width > 0 && k.height > 0)) return;
  // Undistorted positions of points along the photo's border; where the inversion does not
  // reproduce the border pixel, distortion is too strong to bound this way, and nothing is culled.
  constexpr int kSamplesPerEdge = 32;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (int edge = 0; edge < 4; ++edge)
    for (int s = 0; s <= kSamplesPerEdge; ++s) {
      const double t = double(s) / kSamplesPerEdge;
      const Eigen::Vector2d pixel = edge == 0   ? Eigen::Vector2d(t * k.width, 0)
                                    : edge == 1 ? Eigen::Vector2d(t * k.width, k.height)
                                    : edge == 2 ? Eigen::Vector2d(0, t * k.height)
                                                : Eigen::Vector2d(k.width, t * k.height);
      const Eigen::Vector2d distorted((pixel.x() - k.cx) / k.fx, (pixel.y() - k.cy) / k.fy);
      const Eigen::Vector2d n = k.undistort(distorted);
      const Eigen::Vector2d back = k.distort(n);
      if (!n.allFinite() || (back - distorted).cwiseProduct(Eigen::Vector2d(k.fx, k.fy)).norm() > 0.01) return;
      x_lo = std::min(x_lo, n.x());
      x_hi = std::max(x_hi, n.x());
      y_lo = std::min(y_lo, n.y());
      y_hi = std::max(y_hi, n.y());
    }
  // The margin covers the border between samples (a curved edge bulges by far less).
  const double mx = 0.05 * (x_hi - x_lo), my = 0.05 * (y_hi - y_lo);
  x_lo_ = x_lo - mx, x_hi_ = x_hi + mx, y_lo_ = y_lo - my, y_hi_ = y_hi + my;
  culls_ = true;
}

bool ViewCone::may_see(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  if (!culls_) return true;
  // The cone is the intersection of five half-spaces in camera coordinates (z > 0 and the four
  // sides x >= x_lo z, ...). A box with all corners outside one of them misses the cone.
  int outside[5] = {0, 0, 0, 0, 0};
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d world((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d c = rotation_ * world + translation_;
    outside[0] += c.z() <= 0;
    outside[1] += c.x() < x_lo_ * c.z();
    outside[2] += c.x() > x_hi_ * c.z();
    outside[3] += c.y() < y_lo_ * c.z();
    outside[4] += c.y() > y_hi_ * c.z();
  }
  return std::none_of(std::begin(outside), std::end(outside), [](int n) { return n == 8; });
}

}  // namespace utx::nodes
