#pragma once
// Raw mesh readers behind load_mesh(). They return every triangle as stored (polygons fanned into
// triangles), validate coordinates and indices, and throw MeshError naming the file and the item.
// Repairs (degenerate/duplicate faces) happen afterwards in clean_mesh().

#include <filesystem>

#include "scene/mesh.h"

namespace utx::scene {

TriangleMesh read_ply(const std::filesystem::path& path);
TriangleMesh read_obj(const std::filesystem::path& path);

// Removes degenerate faces (repeated vertex or zero area) and duplicate faces (same three
// vertices, any order; the first is kept), counts non-manifold edges (shared by more than two
// faces) and unreferenced vertices. Face order of the survivors is preserved.
void clean_mesh(TriangleMesh& mesh, MeshReport& report);

}  // namespace utx::scene
