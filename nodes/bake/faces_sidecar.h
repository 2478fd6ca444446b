#pragma once
// <id>.faces.json: which photo textures each face, in the OBJ's (and glTF's) face order, plus the
// tile's statistics. `utexgen eval` reads it.
//   {"tile": "<id>", "views": ["<view name>", ...], "face_view": [index into views or -1, ...],
//    "tile_face": [index of the face in the tile mesh (the face it is a piece of, when cut at the cell), ...],
//    "adjustment_model": "offset" | "gain", "face_adjustment": [r, g, b, r, g, b, ...], "stats": {...}}
// face_adjustment: per face, the mean of its vertices' colour adjustments in thousandths (integers),
// linear RGB offsets or natural-log gains as adjustment_model says.

#include <filesystem>
#include <string>
#include <vector>

#include "nodes/bake/baked_tile.h"
#include "nodes/bake/tile_layout.h"
#include "nodes/common/texture_patches.h"
#include "scene/scene.h"

namespace utx::nodes::bake {

struct FaceAdjustments {
  AdjustmentModel model = AdjustmentModel::Offset;
  std::vector<Eigen::Vector3f> per_tile_face;  // one per tile face, indexed by tile face
};

void write_faces_sidecar(const TileLayout& layout, const std::vector<scene::View>& views, const BakedTile& stats,
                         const FaceAdjustments& adjustments, const std::filesystem::path& path);

}  // namespace utx::nodes::bake
