#pragma once
// A tile's triangle mesh as the nodes see it: flat arrays, no topology library in the interface.

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace utx::scene {

struct Box3 {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Box3& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  bool empty() const { return (min.array() > max.array()).any(); }
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d size() const { return max - min; }
};

using Face = std::array<std::uint32_t, 3>;

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Face> faces;
  std::vector<Eigen::Vector3f> vertex_colors;  // optional, linear RGB in [0, 1]; empty or one per vertex

  std::size_t num_faces() const { return faces.size(); }
  std::size_t num_vertices() const { return vertices.size(); }
  Box3 bounds() const;
  Eigen::Vector3d face_normal(std::size_t f) const;  // unit; zero for a degenerate face
  double face_area(std::size_t f) const;
  Eigen::Vector3d face_centroid(std::size_t f) const;
  // Per vertex, the sum of its faces' unnormalised normals: the area-weighted normal direction,
  // zero where the faces cancel out or are degenerate.
  std::vector<Eigen::Vector3d> vertex_normal_sums() const;
};

// What loading found wrong but could repair or tolerate; errors throw MeshError instead.
struct MeshReport {
  std::size_t degenerate_faces_removed = 0;
  std::size_t duplicate_faces_removed = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t unreferenced_vertices = 0;
  std::vector<std::string> warnings() const;
};

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // message names the file and the item
};

// PLY (ASCII or binary) or OBJ, chosen by extension. Throws MeshError on NaN/inf coordinates,
// out-of-range indices, unreadable or truncated files, an empty mesh. Coordinates are read in
// double and stored relative to `origin` (the scene's local origin, Scene::origin).
TriangleMesh load_mesh(const std::filesystem::path& path, MeshReport* report = nullptr);
TriangleMesh load_mesh(const std::filesystem::path& path, const Eigen::Vector3d& origin, MeshReport* report = nullptr);
// Binary PLY; written atomically (temporary file, then rename). With a non-zero `origin` (the
// frame the vertices are relative to) the coordinates are written as doubles, vertex + origin.
void save_ply(const TriangleMesh& mesh, const std::filesystem::path& path,
              const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

}  // namespace utx::scene
