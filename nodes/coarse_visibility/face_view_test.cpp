#include "nodes/coarse_visibility/face_view_test.h"

#include <cmath>

#include <Eigen/Geometry>

namespace utx::nodes {

TileFaceFrames::TileFaceFrames(const scene::TriangleMesh& mesh)
    : centroids(mesh.num_faces()), normals(mesh.num_faces()) {
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    centroids[f] = mesh.face_centroid(f);
    normals[f] = mesh.face_normal(f);
  }
}

std::vector<ProjectedVertex> project_vertices(const scene::TriangleMesh& mesh, const scene::Camera& camera,
                                              const Eigen::Vector2d& depth_scale) {
  std::vector<ProjectedVertex> out(mesh.num_vertices());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = project_vertex(camera, mesh.vertices[v], depth_scale);
  return out;
}

std::vector<std::uint8_t> project_seen_blocks(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                                              const scene::Camera& camera, const Eigen::Vector2d& depth_scale,
                                              std::vector<ProjectedVertex>& projected) {
  projected.assign(mesh.num_vertices(), ProjectedVertex{});
  const ViewCone cone(camera);
  std::vector<std::uint8_t> seen(blocks.size(), 0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (!cone.may_see(blocks[b].lo, blocks[b].hi)) continue;
    seen[b] = 1;
    for (const std::uint32_t v : blocks[b].vertices) projected[v] = project_vertex(camera, mesh.vertices[v], depth_scale);
  }
  return seen;
}

std::optional<Candidate> test_face_geometry(std::size_t f, const scene::TriangleMesh& mesh, const TileFaceFrames& frames,
                                            const std::vector<ProjectedVertex>& projected, const scene::Camera& camera,
                                            std::uint32_t view, double cos_angle_limit) {
  const scene::Face& face = mesh.faces[f];
  const ProjectedVertex& a = projected[face[0]];
  const ProjectedVertex& b = projected[face[1]];
  const ProjectedVertex& c = projected[face[2]];
  if (!vertex_in_image(a, camera) || !vertex_in_image(b, camera) || !vertex_in_image(c, camera)) return std::nullopt;
  const Eigen::Vector3d to_camera = camera.center() - frames.centroids[f];
  const double distance = to_camera.norm();
  if (!(distance > 0)) return std::nullopt;
  const double cos_angle = frames.normals[f].dot(to_camera) / distance;
  if (!(cos_angle > cos_angle_limit)) return std::nullopt;  // also rejects back faces and degenerate normals
  const double depth = camera.depth(frames.centroids[f]);
  if (!(depth > 0)) return std::nullopt;
  const Eigen::Vector2d e1 = b.pixel - a.pixel, e2 = c.pixel - a.pixel;
  Candidate cand;
  cand.view = view;
  cand.status = PairStatus::Visible;
  cand.cos_angle = static_cast<float>(cos_angle);
  cand.depth = static_cast<float>(depth);
  cand.projected_area = static_cast<float>(0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x()));
  return cand;
}

}  // namespace utx::nodes
