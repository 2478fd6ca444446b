#pragma once
// Wavefront OBJ + MTL of a textured tile. Vertices keep the tile's order; texture coordinates use
// OBJ's v-up convention exactly: texel centre (i + 0.5, j + 0.5) of a W x H page is
// (u, v) = ((i + 0.5) / W, 1 - (j + 0.5) / H).

#include <filesystem>

#include "nodes/bake/tile_layout.h"

namespace utx::nodes::bake {

// Writes <dir>/<id>.obj and <dir>/<id>.mtl; throws std::runtime_error naming the file on failure.
void write_obj(const TileLayout& layout, const std::filesystem::path& dir);

}  // namespace utx::nodes::bake
