#pragma once
// Binary glTF 2.0 (.glb) of a textured tile, written here rather than through tinygltf so the
// page images stream from disk into the binary chunk without being decoded or copied into a model
// object (the tests read the file back with tinygltf). One mesh, one primitive per material:
// POSITION, NORMAL, TEXCOORD_0 (glTF's v-down: texel centre (i + 0.5, j + 0.5) of a W x H page is
// ((i + 0.5) / W, (j + 0.5) / H)), _VIEW and uint32 indices; pages embedded as buffer views (image/png or image/jpeg, as
// written).
//
// glTF is +Y up and the scene +Z up: positions and normals are written converted, (x, y, z) of the
// scene as (x, z, -y), a rotation of -90 degrees about x, so that every glTF viewer shows the
// ground horizontal. 3D Tiles' own convention (glTF content is rotated +90 degrees about x into
// the tileset's z-up frame) turns it back into scene coordinates.
//
// Positions are floats in the scene's local frame; a scene whose local origin is not 0 (UTM or
// Earth-centred coordinates, scene/local_origin.h) gets it back as the node's translation, which
// glTF keeps in double (JSON): the tile lands in the user's frame without losing precision.

#include <filesystem>

#include <Eigen/Core>

#include "nodes/bake/tile_layout.h"

namespace utx::nodes::bake {

inline Eigen::Vector3f scene_to_gltf(const Eigen::Vector3f& p) { return {p.x(), p.z(), -p.y()}; }
inline Eigen::Vector3f gltf_to_scene(const Eigen::Vector3f& p) { return {p.x(), -p.z(), p.y()}; }
inline Eigen::Vector3d scene_to_gltf(const Eigen::Vector3d& p) { return {p.x(), p.z(), -p.y()}; }

// Application-specific vertex attribute (glTF reserves a leading underscore for them): the index
// in the scene's views of the photo that textures the vertex's faces, -1 where untextured, as a
// float scalar. Viewers colour by it to show the photo patches.
inline constexpr const char* kViewAttribute = "_VIEW";

// page_dir holds the pages named by layout.page_file(); throws std::runtime_error naming the file.
void write_glb(const TileLayout& layout, const std::filesystem::path& page_dir, const std::filesystem::path& path);

}  // namespace utx::nodes::bake
