#pragma once
// <id>.faces.json: which photo textures each face, in the OBJ's (and glTF's) face order, plus the
// tile's statistics. `utexgen eval` reads it.
//   {"tile": "<id>", "views": ["<view name>", ...], "face_view": [index into views or -1, ...],
//    "tile_face": [index of the face in the tile mesh, ...], "stats": {...}}

#include <filesystem>
#include <string>
#include <vector>

#include "nodes/bake/baked_tile.h"
#include "nodes/bake/tile_layout.h"
#include "scene/scene.h"

namespace utx::nodes::bake {

void write_faces_sidecar(const TileLayout& layout, const std::vector<scene::View>& views, const BakedTile& stats,
                         const std::filesystem::path& path);

}  // namespace utx::nodes::bake
