#pragma once
// One step down the pyramid with an atlas of its own (`coarse_atlas: rebake`, the default). Per
// tile of the level: its primitives welded into one surface (tile_surface.h), so that chart seams
// and page edges no longer hold the simplifier back; simplified with meshoptimizer to `keep` of
// its faces, the open edges (the tile's border) locked, so neighbouring tiles still meet exactly
// where level 0 has them; cut into axis charts (axis_charts.h) at twice the finer level's metres
// per texel and packed (nodes/common/atlas_packer.h); and every texel baked from the finer
// level's texture at the nearest point of its surface (finer_surface.h).

#include <optional>

#include "nodes/tileset/lod_mesh.h"
#include "nodes/tileset/simplify.h"

namespace utx::nodes::tileset {

struct RebakeOptions {
  double keep = 0.25;      // faces to aim for, as a fraction of the finer level's
  int padding = 2;         // texels baked around each chart for texture filtering
  int max_page_side = 4096;
  int jpeg_quality = 90;   // pages as JPEG at this quality; 0: PNG
  JpegChroma jpeg_chroma = JpegChroma::full;
  // A step whose simplification keeps more than this share of the faces is not baked.
  double max_kept = 1.0;
};

// The coarser level (same translation) and the largest simplification error over its tiles, in
// metres; nullopt when the simplifier keeps more than `max_kept` of the faces (checked before
// anything is baked). Throws std::runtime_error when a page of `finer` cannot be decoded.
std::optional<SimplifyResult> rebake_coarser_level(const LodMesh& finer, const RebakeOptions& options);

}  // namespace utx::nodes::tileset
