#pragma once
// The run's 3D Tiles 1.1 tileset (docs/tileset.md): per tile a pyramid of levels of detail (level
// 0 the tile's .glb re-encoded: JPEG pages, quantized geometry), a quadtree of merged levels above the tiles, OUT/3dtiles/tileset.json, and a build record
// (OUT/3dtiles/build.json) that lets a rerun rebuild only the levels whose inputs changed.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graph/interrupter.h"
#include "graph/param_table.h"
#include "nodes/tileset/lod_mesh.h"

namespace utx::nodes::tileset {

// How a coarser level gets its texture.
enum class CoarseAtlas {
  rebake,  // an atlas of its own, baked from the finer level (rebake_level.h)
  halve,   // the finer level's pages halved; chart seams stay (simplify.h)
};

struct TilesetOptions {
  CoarseAtlas coarse_atlas = CoarseAtlas::rebake;
  double keep = 0.25;      // faces of a coarser level, as a fraction of the finer one's
  int min_faces = 2048;    // a tile's pyramid ends at a level this small
  int min_page_side = 16;  // `halve`: atlas pages are never halved below this many texels a side
  int jpeg_quality = 92;   // every level's pages as JPEG at this quality; 0: as Bake wrote them (level 0), PNG (coarser)
  JpegChroma jpeg_chroma = JpegChroma::full;
  GeometryCoding geometry = GeometryCoding::quantized;
  bool unlit = true;  // contents without normals, materials KHR_materials_unlit
  double position_step = 0.001;  // quantized: grid step, metres (its largest power of two not above)
  // Why these are rejected, or empty.
  std::string check() const;
};

// Every field as a node parameter (Tileset/quadtree_lod): names, ranges and docs, and the range
// check check() applies to options built in code.
const graph::ParamTable<TilesetOptions>& tileset_option_params();

struct TilesetTile {
  std::string id;
  std::filesystem::path glb;  // the tile's full-resolution .glb (level 0)
};

struct TilesetInput {
  std::vector<TilesetTile> tiles;
  std::filesystem::path out_dir;                 // OUT/3dtiles
  std::optional<Eigen::Matrix4d> root_transform;  // ENU -> ECEF when the scene is georeferenced
};

struct TilesetResult {
  std::filesystem::path tileset_json;
  std::size_t tiles = 0;
  std::size_t nodes = 0;           // tiles of the tileset (each with one content)
  std::size_t depth = 0;           // levels from the root to the deepest full-resolution content
  std::size_t built = 0;           // content files written by this run
  std::size_t reused = 0;          // content files verified and kept from an earlier run
  std::size_t removed = 0;         // files of an earlier run the new tileset no longer references
  std::size_t level0_faces = 0;    // faces of all full-resolution contents: the run's faces
  std::uint64_t level0_bytes = 0;  // bytes of the full-resolution contents (level 0 under OUT/3dtiles)
  std::uint64_t source_bytes = 0;  // bytes of the tiles' .glb files they were made from
  std::uint64_t coarse_bytes = 0;  // bytes of the coarser levels written under OUT/3dtiles
  std::uint64_t root_bytes = 0;    // bytes of the root's content: what a viewer loads first
};

// Throws std::runtime_error naming the file and the problem; nothing is renamed into place for
// a content that failed, and tileset.json is written after every content it references. Only once
// it (and build.json) are in place are the node's files it no longer references removed
// (stale_contents.h), so a tileset.json on disk never references a missing file. Throws
// graph::Cancelled when `interrupter` says so, checked before each tile's pyramid.
TilesetResult build_tileset(const TilesetInput& input, const TilesetOptions& options,
                            const graph::Interrupter& interrupter);

}  // namespace utx::nodes::tileset
