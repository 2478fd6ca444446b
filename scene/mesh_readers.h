#pragma once
// Raw mesh readers behind load_mesh(). They return every triangle as stored (polygons fanned into
// triangles), validate coordinates and indices, and throw MeshError naming the file and the item.
// Repairs (degenerate/duplicate faces) happen afterwards in clean_mesh().
//
// Coordinates are read as doubles and stored as floats relative to `origin` (subtracted in double):
// a mesh in projected or Earth-centred coordinates keeps its precision in the scene's local frame.

#include <filesystem>
#include <istream>
#include <string>
#include <string_view>

#include "scene/mesh.h"

namespace utx::scene {

TriangleMesh read_ply(const std::filesystem::path& path, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());
TriangleMesh read_obj(const std::filesystem::path& path, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

// The same on a file's content already in memory (tests, fuzzing); `name` stands for the file in
// messages.
TriangleMesh parse_ply(std::string_view bytes, const std::string& name,
                       const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());
TriangleMesh parse_obj(std::istream& in, const std::string& name, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

// Removes degenerate faces (repeated vertex or zero area) and duplicate faces (same three
// vertices, any order; the first is kept), counts non-manifold edges (shared by more than two
// faces) and unreferenced vertices. Face order of the survivors is preserved.
void clean_mesh(TriangleMesh& mesh, MeshReport& report);

}  // namespace utx::scene
