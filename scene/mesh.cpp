#include "scene/mesh.h"

#include <algorithm>
#include <string>

#include <Eigen/Geometry>

#include "core/input_file.h"
#include "scene/mesh_readers.h"

namespace utx::scene {

Box3 TriangleMesh::bounds() const {
  Box3 box;
  for (const Eigen::Vector3f& v : vertices) box.extend(v.cast<double>());
  return box;
}

Eigen::Vector3d TriangleMesh::face_normal(std::size_t f) const {
  const Face& face = faces[f];
  const Eigen::Vector3d a = vertices[face[0]].cast<double>();
  const Eigen::Vector3d n = (vertices[face[1]].cast<double>() - a).cross(vertices[face[2]].cast<double>() - a);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

double TriangleMesh::face_area(std::size_t f) const {
  const Face& face = faces[f];
  const Eigen::Vector3d a = vertices[face[0]].cast<double>();
  return 0.5 * (vertices[face[1]].cast<double>() - a).cross(vertices[face[2]].cast<double>() - a).norm();
}

Eigen::Vector3d TriangleMesh::face_centroid(std::size_t f) const {
  const Face& face = faces[f];
  return (vertices[face[0]].cast<double>() + vertices[face[1]].cast<double>() + vertices[face[2]].cast<double>()) / 3.0;
}

std::vector<Eigen::Vector3d> TriangleMesh::vertex_normal_sums() const {
  std::vector<Eigen::Vector3d> sums(vertices.size(), Eigen::Vector3d::Zero());
  for (const Face& face : faces) {
    const Eigen::Vector3d a = vertices[face[0]].cast<double>();
    const Eigen::Vector3d twice_area_normal =
        (vertices[face[1]].cast<double>() - a).cross(vertices[face[2]].cast<double>() - a);
    for (const std::uint32_t v : face) sums[v] += twice_area_normal;
  }
  return sums;
}

std::vector<std::string> MeshReport::warnings() const {
  std::vector<std::string> out;
  if (degenerate_faces_removed) out.push_back(std::to_string(degenerate_faces_removed) + " degenerate faces removed");
  if (duplicate_faces_removed) out.push_back(std::to_string(duplicate_faces_removed) + " duplicate faces removed");
  if (non_manifold_edges) out.push_back(std::to_string(non_manifold_edges) + " non-manifold edges (kept)");
  if (unreferenced_vertices) out.push_back(std::to_string(unreferenced_vertices) + " unreferenced vertices");
  return out;
}

TriangleMesh load_mesh(const std::filesystem::path& path, MeshReport* report) {
  return load_mesh(path, Eigen::Vector3d::Zero(), report);
}

TriangleMesh load_mesh(const std::filesystem::path& path, const Eigen::Vector3d& origin, MeshReport* report) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (const std::string problem = core::input_file_problem(path); !problem.empty())
    throw MeshError("mesh '" + path.string() + "': " + problem);
  TriangleMesh mesh;
  if (ext == ".ply") mesh = read_ply(path, origin);
  else if (ext == ".obj") mesh = read_obj(path, origin);
  else throw MeshError("mesh '" + path.string() + "': unsupported extension '" + ext + "' (expected .ply or .obj)");
  MeshReport local;
  clean_mesh(mesh, local);
  if (mesh.faces.empty()) throw MeshError("mesh '" + path.string() + "': no faces" + (local.degenerate_faces_removed ? " left after removing degenerate ones" : ""));
  if (report) *report = local;
  return mesh;
}

}  // namespace utx::scene
