#pragma once
// One tile's faces of a level as one surface: the vertices of all its primitives (atlas pages,
// chart seams, untextured faces) welded by exact position. Its open edges are then the tile's
// border and the holes of its mesh, not the seams of its atlas: what a coarser level with its own
// atlas may simplify across, and what it must keep where it is.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/tileset/lod_mesh.h"

namespace utx::nodes::tileset {

struct TileSurface {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // the mean of the welded vertices' normals, unit length
  std::vector<float> views;              // the _VIEW of the first vertex welded into each
  std::vector<std::uint32_t> indices;    // triangles

  std::size_t faces() const { return indices.size() / 3; }
};

// The indices into mesh.primitives of the tile's primitives, in order.
std::vector<std::size_t> primitives_of_tile(const LodMesh& mesh, const std::string& tile);
// The tile ids of the mesh's primitives, in the order they first appear.
std::vector<std::string> tiles_of(const LodMesh& mesh);

TileSurface weld_tile_surface(const LodMesh& mesh, const std::vector<std::size_t>& primitives);

// Positions of the open edges (edges used by exactly one face) of the welded surface.
std::vector<Eigen::Vector3f> open_edge_positions(const TileSurface& surface);

// The tile's border at this level: open_edge_positions of its welded primitives. A coarser level
// of either kind keeps it (simplify.h, rebake_level.h), so neighbouring tiles meet without cracks.
std::vector<Eigen::Vector3f> tile_border_positions(const LodMesh& mesh, const std::string& tile);

}  // namespace utx::nodes::tileset
