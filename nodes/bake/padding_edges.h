#pragma once
// Which face edges a chart's padding may continue with the photo. Beyond an edge shared with
// another face, or beyond the cut between this tile and its neighbour, the surface goes on, and the
// photo shows it. Beyond any other open edge (the rim of a separately meshed roof or wall, a hole)
// the photo shows some other surface: a roof's padding would take the wall or ground behind its
// rim, and filtering would blend that into the roof's last texels. There the padding repeats the
// chart's own edge colour instead.

#include <cstdint>
#include <vector>

#include "scene/mesh.h"

namespace utx::nodes::bake {

// Per face, bit e set when the padding beyond edge (corner e, corner e + 1) may take the photo:
// the edge is shared with another face, or it is open and both its ends lie within two median edge
// lengths of the tile box's x or y sides, or beyond them (tiles are cut along x and y, and a tile's
// faces reach past its cell by the overlap or end at its box).
std::vector<std::uint8_t> photo_padding_edges(const scene::TriangleMesh& mesh, const scene::Box3& tile_box);

}  // namespace utx::nodes::bake
