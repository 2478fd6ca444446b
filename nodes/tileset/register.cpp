#include "nodes/tileset/register.h"

#include <chrono>

#include "nodes/common/run_inputs.h"
#include "nodes/tileset/build_tileset.h"
#include "nodes/tileset/tileset_ports.h"
#include "nodes/tileset/tileset_result.h"
#include "nodes/tileset/viewer_files.h"
#include "scene/georeference.h"

namespace utx::nodes {
namespace {

// What the node adds to the tileset itself: the browser viewer.
struct ViewerOptions {
  bool viewer = true;
  double viewer_max_error = 16.0;
};

const graph::ParamTable<ViewerOptions>& viewer_option_params() {
  static const auto table =
      graph::ParamTable<ViewerOptions>()
          .boolean("viewer", &ViewerOptions::viewer,
                   "also write the three.js viewer to OUT/viewer/ (utexgen view OUT serves it)")
          .not_affecting_result()
          .real("viewer_max_error", &ViewerOptions::viewer_max_error, 0.5, 1000.0,
                "the viewer refines a node while its screen-space error exceeds this many pixels")
          .not_affecting_result();
  return table;
}

class QuadtreeLodTileset : public graph::Node {
 public:
  QuadtreeLodTileset(tileset::TilesetOptions options, const ViewerOptions& viewer)
      : options_(options), viewer_(viewer.viewer), viewer_error_(viewer.viewer_max_error) {
    if (const auto problem = options_.check(); !problem.empty()) throw std::invalid_argument(problem);
  }

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const SceneContext& sc = ctx.in(ports::tileset::kScene);
    if (sc.out_dir.empty()) throw std::invalid_argument("the scene packet names no output folder");
    tileset::TilesetInput input;
    input.out_dir = sc.out_dir / "3dtiles";
    for (const auto& tile : sc.scene->tiles) {
      const auto glb = sc.out_dir / "tiles" / tile.id / (tile.id + ".glb");
      std::error_code ec;
      if (std::filesystem::is_regular_file(glb, ec)) input.tiles.push_back({tile.id, glb});
      else ctx.warn("tile " + tile.id + " has no " + glb.filename().string() +
                    " (it failed, was never run, or Bake.write_glb is off): left out of the tileset");
    }
    if (input.tiles.empty()) {
      // A tileset of an earlier run would name contents that are gone: every content a tileset
      // names exists (docs/tileset.md), so with no tile there is no tileset.
      std::error_code ec;
      const bool had_one = std::filesystem::exists(input.out_dir / "tileset.json", ec);
      std::filesystem::remove_all(input.out_dir, ec);
      if (ec)
        throw std::runtime_error("no tile of the scene has a .glb, and the earlier tileset in " + input.out_dir.string() +
                                 " cannot be removed: " + ec.message());
      throw std::runtime_error("no tile of the scene has a .glb in " + (sc.out_dir / "tiles").string() +
                               ": nothing to build a tileset from" +
                               (had_one ? " (the earlier run's tileset, which named them, was removed)" : ""));
    }
    if (sc.scene->georeference) input.root_transform = scene::enu_to_ecef(*sc.scene->georeference);
    tileset::TilesetResult result = tileset::build_tileset(input, options_, ctx);
    if (viewer_) {
      const std::string missing = tileset::write_viewer(sc.out_dir / "viewer", viewer_error_);
      if (!missing.empty()) ctx.warn(missing);
    }
    ctx.stat("tileset_tiles", static_cast<double>(result.tiles));
    ctx.stat("tileset_nodes", static_cast<double>(result.nodes));
    ctx.stat("tileset_depth", static_cast<double>(result.depth));
    ctx.stat("tileset_built", static_cast<double>(result.built));
    ctx.stat("tileset_reused", static_cast<double>(result.reused));
    ctx.stat("tileset_removed", static_cast<double>(result.removed));
    ctx.stat("tileset_level0_faces", static_cast<double>(result.level0_faces));
    ctx.stat("tileset_level0_bytes", static_cast<double>(result.level0_bytes));
    ctx.stat("tileset_coarse_bytes", static_cast<double>(result.coarse_bytes));
    ctx.stat("tileset_root_bytes", static_cast<double>(result.root_bytes));
    ctx.stat("tileset_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out(ports::tileset::kTileset, std::move(result));
  }

 private:
  tileset::TilesetOptions options_;
  bool viewer_;
  double viewer_error_;
};

}  // namespace

void register_tileset(graph::Registry& registry) {
  using graph::PortSpec;
  graph::NodeType t;
  t.type = "Tileset";
  t.doc = "After the tiles: a streamable tileset of every tile's textured mesh, with levels of detail, under OUT.";
  t.scope = graph::Scope::AfterTiles;
  t.inputs = {ports::tileset::kScene.spec()};
  t.outputs = {ports::tileset::kTileset.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "Tileset";
  d.impl = "quadtree_lod";
  d.version = 3;  // 3: level 0 written under OUT/3dtiles, JPEG pages, quantized geometry
  d.default_impl = true;
  d.doc =
      "After the tiles: writes OUT/3dtiles/tileset.json, a 3D Tiles 1.1 tileset of the tiles' .glb files. Each tile "
      "gets a pyramid of levels of detail (level 0 the tile's .glb with JPEG pages and quantized geometry "
      "(KHR_mesh_quantization); each coarser one about `keep` of the finer level's faces, simplified with "
      "meshoptimizer with the borders of every tile and page locked, so neighbours meet at every level; atlas pages "
      "halved per level, JPEG); above the tiles a quadtree of nodes merges the coarsest levels of their children, one "
      "level coarser again. Bounding boxes per node, geometric errors from the measured simplification error and "
      "texel size, refine REPLACE, the root transform from the scene's georeference (ENU to ECEF) or none. A rerun "
      "rebuilds only the levels whose source .glb changed, and once the new tileset.json is written removes the "
      "levels and merged nodes of earlier runs that it no longer references. Also writes the browser viewer to "
      "OUT/viewer/.";
  d.concurrency = 1;
  d.params = graph::concat_params(tileset::tileset_option_params().specs(), viewer_option_params().specs());
  d.create = [](const graph::Params& p) -> std::unique_ptr<graph::Node> {
    return std::make_unique<QuadtreeLodTileset>(tileset::tileset_option_params().read(p), viewer_option_params().read(p));
  };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
