#pragma once
// Skipping the parts of a tile a view cannot see before projecting them. A tile's faces are
// grouped once into compact spatial blocks; per view, a block whose bounding box lies wholly
// outside the photo's viewing cone is skipped with its vertices. The cone is conservative: a
// point that projects inside the photo is never culled, so the per-face tests that follow give
// the same answers as testing every face.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scene/camera.h"
#include "scene/mesh.h"

namespace utx::nodes {

struct FaceBlock {
  Eigen::Vector3d lo, hi;                   // bounds of every vertex of the block's faces
  std::vector<std::uint32_t> faces;         // ascending
  std::vector<std::uint32_t> vertices;      // the faces' vertices, ascending
  std::vector<std::uint32_t> own_vertices;  // the subset this block reports: each vertex in one block
};

// Faces grouped by centroid on a grid over the tile's ground extent, about `faces_per_block` each.
std::vector<FaceBlock> make_face_blocks(const scene::TriangleMesh& mesh, std::size_t faces_per_block = 1024);

class ViewCone {
 public:
  explicit ViewCone(const scene::Camera& camera);
  // False only when no point of the box can project inside the photo.
  bool may_see(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  // False when the lens distortion could not be inverted along the photo's border; the cone then
  // keeps every box.
  bool culls() const { return culls_; }

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_;
  // The photo's extent in undistorted normalised coordinates (x/z, y/z), with a margin.
  double x_lo_ = 0, x_hi_ = 0, y_lo_ = 0, y_hi_ = 0;
  bool culls_ = false;
};

}  // namespace utx::nodes
