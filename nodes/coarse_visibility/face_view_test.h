#pragma once
// The geometric half of a face–view visibility test, shared by every CoarseVisibility impl: all
// three vertices in front of the camera and inside the photo, the face turned towards the camera
// within the viewing-angle limit.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nodes/common/candidates.h"
#include "nodes/common/screen_triangle.h"
#include "nodes/common/view_culling.h"
#include "scene/camera.h"
#include "scene/mesh.h"

namespace utx::nodes {

// Per-tile face data computed once and reused for every view.
struct TileFaceFrames {
  std::vector<Eigen::Vector3d> centroids;
  std::vector<Eigen::Vector3d> normals;  // unit; zero for degenerate faces
  explicit TileFaceFrames(const scene::TriangleMesh& mesh);
};

// Every vertex of the mesh projected into one view (depth-map coordinates use `depth_scale`).
std::vector<ProjectedVertex> project_vertices(const scene::TriangleMesh& mesh, const scene::Camera& camera,
                                              const Eigen::Vector2d& depth_scale);

// Per block, whether the view may see it; the vertices of those blocks projected into `projected`
// (sized to the mesh; the vertices of the other blocks stay invalid: they cannot be in the photo).
std::vector<std::uint8_t> project_seen_blocks(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                                              const scene::Camera& camera, const Eigen::Vector2d& depth_scale,
                                              std::vector<ProjectedVertex>& projected);

inline bool vertex_in_image(const ProjectedVertex& v, const scene::Camera& camera) {
  return v.valid && camera.in_image(v.pixel);
}

// The candidate (status Visible) if face f passes the geometric tests, nullopt otherwise.
std::optional<Candidate> test_face_geometry(std::size_t f, const scene::TriangleMesh& mesh, const TileFaceFrames& frames,
                                            const std::vector<ProjectedVertex>& projected, const scene::Camera& camera,
                                            std::uint32_t view, double cos_angle_limit);

}  // namespace utx::nodes
