#pragma once
// One level of detail of one or more tiles, as the tileset's GLB files hold it: primitives in the
// glTF frame (+Y up, docs/tileset.md), each with its atlas page still encoded (PNG or JPEG). Read
// back with tinygltf (the per-tile .glb Bake wrote, or a level written here) and written as binary
// glTF 2.0: one glTF node and mesh per source tile, named by its id, so a viewer can tell the
// tiles of a merged level apart.
//
// Geometry is written as floats (Bake's own layout) or quantized (KHR_mesh_quantization, which
// glTF viewers read without a decoder): positions as unsigned 16-bit steps of one grid, a power of
// two of metres anchored at the scene's local origin, so that a point two tiles share lands on the
// same grid point in both and neighbours still meet exactly; each tile's node carries the grid's
// offset and step as its translation and scale, below a parent node with the scene's local origin.
// A tile wider than 65535 steps keeps float positions, snapped to the same grid. Normals as
// normalized bytes, texture coordinates as normalized 16-bit (floats where one lies outside
// [0, 1]), indices 16-bit where a primitive's vertices allow.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/tileset/page_resample.h"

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
  // Empty, or for each page its pixels already decoded and halved (empty where not): what the next
  // coarser level is made from, so that a full-size page is decoded once.
  std::vector<DecodedPage> halved_pages;
  // Every node's translation, glTF frame, in double: the scene's local origin (Bake's per-tile GLB
  // carries it), which puts the float positions into the user's frame. Zero for most scenes.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  std::size_t faces() const;
};

// Metres per texel over the textured faces (of `primitives`, indices into mesh.primitives):
// sqrt(surface area / texel area); 0 without textured faces.
double texel_footprint(const LodMesh& mesh);
double texel_footprint(const LodMesh& mesh, const std::vector<std::size_t>& primitives);

enum class GeometryCoding {
  floats,     // 32-bit floats and indices, as Bake writes its .glb
  quantized,  // KHR_mesh_quantization (above)
};

struct LodEncoding {
  GeometryCoding geometry = GeometryCoding::floats;
  double position_step = 0.001;  // quantized: the grid step is the largest power of two not above this, metres
  // False: no NORMAL attribute, materials KHR_materials_unlit (the photos carry their own light);
  // read back, normals are the faces' area-weighted mean.
  bool normals = true;
};

// The largest power of two (metres) not above `max_step` (> 0).
double position_grid_step(double max_step);

// Throws std::runtime_error naming the file and what is wrong with it (nodes of one file with
// different scene origins, a rotation, an attribute of a type glTF does not allow).
LodMesh read_lod_glb(const std::filesystem::path& path);
// Atomic (temporary file, then rename). Returns the bytes written.
std::uint64_t write_lod_glb(const LodMesh& mesh, const std::filesystem::path& path, const LodEncoding& encoding = {});

}  // namespace utx::nodes::tileset
