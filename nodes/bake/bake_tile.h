#pragma once
// Bake as a plain function (the node is a thin wrapper around it): charts from the texture
// patches, atlas packing, texel sampling, and the tile's files written atomically.

#include <functional>
#include <string>

#include "graph/interrupter.h"
#include "graph/param_table.h"
#include "nodes/bake/baked_tile.h"
#include "nodes/bake/tile_layout.h"
#include "nodes/common/labeling.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"

namespace utx::nodes::bake {

struct BakeOptions {
  double texel_density = 1.0;  // chart texels per photo pixel
  int padding = 2;             // texels of dilation around each chart
  int max_page_size = 8192;
  bool write_glb = true;
  // Faces without a usable photo get colours filled in from the textured faces around them
  // (nodes/bake/unseen_fill.h); off, they keep the grey untextured material.
  bool fill_unseen = true;
  PageFormat page_format = PageFormat::Png;
  int jpeg_quality = 90;  // for JPEG pages
  // Drop: the files hold the tile's cell only (cell_delivery.h), so neighbouring tiles do not
  // both draw their shared band; keep: the whole mesh, overlap included (for comparison).
  bool keep_overlap = false;
  // Throws std::invalid_argument explaining the first bad value.
  void check() const;
};

// Every field as a node parameter (Bake/atlas): names, ranges and docs, and the range check
// check() applies to options built in code.
const graph::ParamTable<BakeOptions>& bake_option_params();

using BakeWarnFn = std::function<void(const std::string& message)>;

// Throws std::invalid_argument naming the item when the inputs disagree with each other or the mesh,
// graph::Cancelled when `interrupter` says so (between stages and pages; nothing is written then).
BakedTile bake_tile(const SceneContext& scene, const TileInput& tile, const Labeling& labeling,
                    const TexturePatches& patches, const BakeOptions& options, const graph::Interrupter& interrupter,
                    const BakeWarnFn& warn = {});

}  // namespace utx::nodes::bake
