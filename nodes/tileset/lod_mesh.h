#pragma once
// One level of detail of one or more tiles, as the tileset's GLB files hold it: primitives in the
// glTF frame (+Y up, docs/tileset.md), each with its atlas page still PNG-encoded. Read back with
// tinygltf (the per-tile .glb Bake wrote, or a coarser level written here) and written as binary
// glTF 2.0 without extensions: one glTF node and mesh per source tile, named by its id, so a
// viewer can tell the tiles of a merged level apart.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace utx::nodes::tileset {

// Linear value of Bake's sRGB mid-grey for untextured faces (nodes/bake/tile_layout.h).
inline constexpr double kUntexturedLinear = 0.21404114048223255;

struct LodPrimitive {
  std::string tile;  // id of the tile the faces come from
  std::vector<Eigen::Vector3f> positions, normals;
  std::vector<Eigen::Vector2f> texcoords;  // empty: untextured (grey)
  std::vector<float> views;                // the _VIEW attribute; -1 where untextured
  std::vector<std::uint32_t> indices;      // triangles
  int page = -1;                           // index into LodMesh::pages, -1 untextured

  std::size_t faces() const { return indices.size() / 3; }
};

struct LodMesh {
  std::vector<LodPrimitive> primitives;
  std::vector<std::vector<std::uint8_t>> pages;  // PNG or JPEG files
  // Every node's translation, glTF frame, in double: the scene's local origin (Bake's per-tile GLB
  // carries it), which puts the float positions into the user's frame. Zero for most scenes.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  std::size_t faces() const;
};

// Metres per texel over the textured faces (of `primitives`, indices into mesh.primitives):
// sqrt(surface area / texel area); 0 without textured faces.
double texel_footprint(const LodMesh& mesh);
double texel_footprint(const LodMesh& mesh, const std::vector<std::size_t>& primitives);

// Throws std::runtime_error naming the file and what is wrong with it (nodes of one file with
// different translations among it).
LodMesh read_lod_glb(const std::filesystem::path& path);
// Atomic (temporary file, then rename). Returns the bytes written.
std::uint64_t write_lod_glb(const LodMesh& mesh, const std::filesystem::path& path);

}  // namespace utx::nodes::tileset
