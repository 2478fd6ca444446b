#pragma once
// CPU rasterisation of a mesh into a camera's depth buffer: per pixel centre, the minimum
// camera-z over the triangles covering it. Far cheaper than one ray per pixel (each triangle
// touches a handful of pixels), and exact at pixel centres for a pinhole camera.

#include <vector>

#include <Eigen/Core>

#include "nodes/common/screen_triangle.h"
#include "nodes/common/view_culling.h"
#include "scene/camera.h"
#include "scene/mesh.h"

namespace utx::nodes {

struct DepthBuffer {
  int width = 0, height = 0;
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();  // photo pixel -> depth-map pixel
  std::vector<float> depth;                         // row-major, +inf where empty

  DepthBuffer() = default;
  DepthBuffer(int w, int h, Eigen::Vector2d s);
};

// The depth-map size for a photo of width x height at `resolution` (at least one pixel).
DepthBuffer make_depth_buffer(const scene::Camera& camera, double resolution);

// Keeps the per-pixel minimum of `buffer` and `mesh`, whose faces `blocks` groups
// (make_face_blocks): blocks outside the camera's viewing cone are skipped unprojected, since no
// point of them lies in the photo. Triangles with a vertex behind the camera are skipped (cameras
// look at the scene from outside it). Returns the number of triangles whose screen box holds a
// pixel centre of the map.
std::size_t rasterise_depth(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                            const scene::Camera& camera, DepthBuffer& buffer);

}  // namespace utx::nodes
