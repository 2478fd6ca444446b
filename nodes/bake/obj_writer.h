#pragma once
// Wavefront OBJ + MTL of a textured tile. Vertices keep the tile's order; texture coordinates use
// OBJ's v-up convention exactly: texel centre (i + 0.5, j + 0.5) of a W x H page is
// (u, v) = ((i + 0.5) / W, 1 - (j + 0.5) / H).
// Vertices are in the user's frame: at local origin 0 the floats as they are; otherwise local +
// origin added in double (doubles are 0.5 nm apart at 4,000 km). Both in the shortest form that
// reads back as the same number, so y = 4,000,000.0046 stays 4000000.0046000001 instead of
// becoming 4e+06, and an OBJ read in double, minus the origin, gives back the floats the tile was
// computed with (to the nanometre; bit for bit unless a coordinate is within millimetres of 0).

#include <filesystem>

#include "nodes/bake/tile_layout.h"

namespace utx::nodes::bake {

// Writes <dir>/<id>.obj and <dir>/<id>.mtl; throws std::runtime_error naming the file on failure.
void write_obj(const TileLayout& layout, const std::filesystem::path& dir);

}  // namespace utx::nodes::bake
