#include "nodes/vertex_adjust/register.h"

#include <memory>
#include <stdexcept>
#include <string>

#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/ports/vertex_adjust.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"
#include "nodes/vertex_adjust/global_reference.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "nodes/vertex_adjust/pinned_vertices.h"
#include "nodes/vertex_adjust/tile_leveling.h"

namespace utx::nodes {

namespace {

struct TileData {
  const scene::Scene& scene;
  const scene::ImageStore& images;
  const scene::TriangleMesh& mesh;
};

TileData tile_data(const graph::NodeContext& ctx) {
  const auto& scene_context = ctx.in(ports::vertex_adjust::kScene);
  const auto& tile = ctx.in(ports::vertex_adjust::kTile);
  if (!scene_context.scene || !scene_context.images) throw std::invalid_argument("scene packet holds no scene or images");
  if (!tile.mesh) throw std::invalid_argument("tile '" + tile.id + "' holds no mesh");
  return {*scene_context.scene, *scene_context.images, *tile.mesh};
}

TexturePatches patches_of(const graph::NodeContext& ctx, const TileData& data) {
  TexturePatches patches = build_texture_patches(data.mesh, ctx.in(ports::vertex_adjust::kLabeling), data.scene.views.size());
  return patches;
}

void patch_stats(graph::NodeContext& ctx, const TexturePatches& patches) {
  std::size_t boundary = 0;
  for (const auto& patch : patches.patches)
    for (std::uint8_t b : patch.boundary) boundary += b;
  ctx.stat("patches", static_cast<double>(patches.patches.size()));
  ctx.stat("patch_boundary_vertices", static_cast<double>(boundary));
}

class GlobalReferenceNode final : public graph::Node {
 public:
  explicit GlobalReferenceNode(const GlobalReferenceOptions& options) : options_(options) {}
  void process(graph::NodeContext& ctx) const override {
    const TileData data = tile_data(ctx);
    TexturePatches patches = patches_of(ctx, data);
    if (options_.pinned != PinnedVertices::PatchBorders) {
      const std::vector<std::uint8_t> pinned =
          options_.pinned == PinnedVertices::All
              ? std::vector<std::uint8_t>(data.mesh.num_vertices(), 1)
              : vertices_near_other_tiles(data.mesh, data.scene.tiles, ctx.in(ports::vertex_adjust::kTile).id, options_.band_margin);
      ctx.stat("pinned_inner_vertices", static_cast<double>(pin_vertices(pinned, patches)));
    }
    ctx.check_cancelled();
    const GlobalReferenceStats stats = adjust_boundaries_to_global_reference(
        data.scene, data.images, data.mesh, ctx.in(ports::vertex_adjust::kCandidates), options_, patches);
    patch_stats(ctx, patches);
    ctx.stat("vertices_without_target", static_cast<double>(stats.vertices_without_target));
    ctx.stat("window_samples", static_cast<double>(stats.samples));
    if (stats.vertices_without_target > 0)
      ctx.warn(std::to_string(stats.vertices_without_target) +
               " vertices that should get a target are seen by no candidate view; MVCInterpolate fills them "
               "from their neighbours");
    ctx.out(ports::vertex_adjust::kPatches, std::move(patches));
  }

 private:
  GlobalReferenceOptions options_;
};

class NoAdjustmentNode final : public graph::Node {
 public:
  void process(graph::NodeContext& ctx) const override {
    const TileData data = tile_data(ctx);
    TexturePatches patches = patches_of(ctx, data);
    patches.adjustments_complete = true;
    patch_stats(ctx, patches);
    ctx.out(ports::vertex_adjust::kPatches, std::move(patches));
  }
};

class TileLevelingNode final : public graph::Node {
 public:
  explicit TileLevelingNode(TileLevelingOptions options) : options_(options) {}
  void process(graph::NodeContext& ctx) const override {
    const TileData data = tile_data(ctx);
    TexturePatches patches = patches_of(ctx, data);
    ctx.check_cancelled();
    const TileLevelingStats stats = level_tile(data.scene, data.images, data.mesh, options_, patches);
    patch_stats(ctx, patches);
    ctx.stat("leveling_unknowns", static_cast<double>(stats.unknowns));
    ctx.stat("leveling_seam_terms", static_cast<double>(stats.seam_terms));
    ctx.stat("leveling_iterations", stats.iterations);
    ctx.stat("leveling_residual", stats.error);
    if (stats.error > options_.tolerance)
      ctx.warn("seam leveling stopped after " + std::to_string(stats.iterations) +
               " iterations with relative residual " + std::to_string(stats.error));
    ctx.out(ports::vertex_adjust::kPatches, std::move(patches));
  }

 private:
  TileLevelingOptions options_;
};

constexpr const char* kWindowDoc = "side n of the n x n pixel window averaged around a vertex's projection";

const graph::ParamTable<GlobalReferenceOptions>& global_reference_params() {
  static const auto table =
      graph::ParamTable<GlobalReferenceOptions>()
          .integer("window", &GlobalReferenceOptions::window, 1, 64, kWindowDoc)
          .choice("pinned", &GlobalReferenceOptions::pinned,
                  {{"patch_borders", PinnedVertices::PatchBorders},
                   {"tile_band", PinnedVertices::TileBand},
                   {"all", PinnedVertices::All}},
                  "which vertices are moved to the target: patch_borders (the paper: patch-boundary vertices, the "
                  "rest interpolated by MVCInterpolate); tile_band (also every vertex within band_margin of another "
                  "tile's box, so neighbouring tiles follow the same colour along their border); all (every vertex)")
          .real("band_margin", &GlobalReferenceOptions::band_margin, 0.0, 1e6,
                "tile_band only: how far beyond another tile's box the band reaches, in scene units (metres)")
          .choice("target", &GlobalReferenceOptions::target,
                  {{"mean", TargetStatistic::Mean}, {"median", TargetStatistic::Median}},
                  "how the candidate views' windows make the target: the paper's mean, or the per-channel median "
                  "(ignores a minority that sees something else)")
          .choice("footprint", &GlobalReferenceOptions::footprint,
                  {{"surface", WindowFootprint::Surface}, {"pixels", WindowFootprint::Pixels}},
                  "surface: every photo averages the same square of surface (n x n points at the finest "
                  "candidate's pixel spacing); pixels: n x n pixels of each photo, more ground in coarser photos")
          .choice("model", &GlobalReferenceOptions::model,
                  {{"offset", AdjustmentModel::Offset}, {"gain", AdjustmentModel::LogGain}},
                  "offset: add target - own (the paper); gain: multiply by target / own per channel, interpolated "
                  "as a log (an exposure difference)")
          .real("gain_dark_floor", &GlobalReferenceOptions::gain_dark_floor, 0.0, 1.0,
                "model gain only: added to both colours (linear RGB) before their ratio, so near-black windows, "
                "whose ratio is noise, get gains near 1 (must be > 0 where windows can be black)");
  return table;
}

const graph::ParamTable<TileLevelingOptions>& tile_leveling_params() {
  static const auto table =
      graph::ParamTable<TileLevelingOptions>()
          .integer("window", &TileLevelingOptions::window, 1, 64, kWindowDoc)
          .real("lambda", &TileLevelingOptions::lambda, 1e-6, 1e6, "weight of the smoothness term inside each patch")
          .integer("max_iterations", &TileLevelingOptions::max_iterations, 1, 100000,
                   "conjugate gradient iterations at most");
  return table;
}

}  // namespace

void register_vertex_adjust(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "VertexAdjust";
  t.doc = "Groups the tile's faces with the same view into texture patches and gives their vertices colour "
          "adjustments that hide the seams between patches.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::vertex_adjust::kScene.spec(), ports::vertex_adjust::kTile.spec(),
              ports::vertex_adjust::kCandidates.spec(), ports::vertex_adjust::kLabeling.spec()};
  t.outputs = {ports::vertex_adjust::kPatches.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl global;
  global.type = "VertexAdjust";
  global.impl = "global_reference";
  global.doc =
      "Moves vertices to a globally consistent target: the mean (or median) n x n window colour over the vertex's "
      "candidate views (paper, equation 1). Which vertices: see 'pinned' (all by default; the paper's patch-boundary "
      "vertices with MVCInterpolate inside, or those and a band along the tile borders).";
  global.default_impl = true;
  global.required_inputs = {"candidates"};
  global.params = global_reference_params().specs();
  global.create = [](const graph::Params& p) {
    return std::make_unique<GlobalReferenceNode>(global_reference_params().read(p));
  };
  registry.add_impl(std::move(global));

  graph::NodeImpl none;
  none.type = "VertexAdjust";
  none.impl = "none";
  none.doc = "Texture patches without any colour adjustment (all zero, complete): the comparison baseline.";
  none.create = [](const graph::Params&) { return std::make_unique<NoAdjustmentNode>(); };
  registry.add_impl(std::move(none));

  graph::NodeImpl leveling;
  leveling.type = "VertexAdjust";
  leveling.impl = "tile_leveling";
  leveling.doc =
      "Waechter/Lempitsky-Ivanov seam leveling inside the tile only: per-vertex-per-patch adjustments "
      "by sparse least squares (seam colour differences + lambda * smoothness), conjugate gradient. "
      "Sets every vertex; shows seams at tile borders.";
  leveling.params = tile_leveling_params().specs();
  leveling.create = [](const graph::Params& p) {
    return std::make_unique<TileLevelingNode>(tile_leveling_params().read(p));
  };
  registry.add_impl(std::move(leveling));
}

}  // namespace utx::nodes
