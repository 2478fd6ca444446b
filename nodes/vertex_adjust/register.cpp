#include "nodes/vertex_adjust/register.h"

#include <memory>
#include <stdexcept>
#include <string>

#include "graph/registry.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"
#include "nodes/vertex_adjust/global_reference.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "nodes/vertex_adjust/tile_leveling.h"

namespace utx::nodes {

namespace {

struct TileData {
  const scene::Scene& scene;
  const scene::ImageStore& images;
  const scene::TriangleMesh& mesh;
};

TileData tile_data(const graph::NodeContext& ctx) {
  const auto& scene_context = ctx.in<SceneContext>("scene");
  const auto& tile = ctx.in<TileInput>("tile");
  if (!scene_context.scene || !scene_context.images) throw std::invalid_argument("scene packet holds no scene or images");
  if (!tile.mesh) throw std::invalid_argument("tile '" + tile.id + "' holds no mesh");
  return {*scene_context.scene, *scene_context.images, *tile.mesh};
}

TexturePatches patches_of(const graph::NodeContext& ctx, const TileData& data) {
  TexturePatches patches = build_texture_patches(data.mesh, ctx.in<Labeling>("labeling"), data.scene.views.size());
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
  GlobalReferenceNode(int window, TargetStatistic statistic, WindowFootprint footprint, AdjustmentModel model)
      : window_(window), statistic_(statistic), footprint_(footprint), model_(model) {}
  void process(graph::NodeContext& ctx) const override {
    const TileData data = tile_data(ctx);
    TexturePatches patches = patches_of(ctx, data);
    ctx.check_cancelled();
    const GlobalReferenceStats stats = adjust_boundaries_to_global_reference(
        data.scene, data.images, data.mesh, ctx.in<Candidates>("candidates"), window_, statistic_, footprint_, model_, patches);
    patch_stats(ctx, patches);
    ctx.stat("vertices_without_target", static_cast<double>(stats.vertices_without_target));
    ctx.stat("window_samples", static_cast<double>(stats.samples));
    if (stats.vertices_without_target > 0)
      ctx.warn(std::to_string(stats.vertices_without_target) +
               " boundary vertices are seen by no candidate view; MVCInterpolate fills them from their neighbours");
    ctx.out("patches", std::move(patches));
  }

 private:
  int window_;
  TargetStatistic statistic_;
  WindowFootprint footprint_;
  AdjustmentModel model_;
};

class NoAdjustmentNode final : public graph::Node {
 public:
  void process(graph::NodeContext& ctx) const override {
    const TileData data = tile_data(ctx);
    TexturePatches patches = patches_of(ctx, data);
    patches.adjustments_complete = true;
    patch_stats(ctx, patches);
    ctx.out("patches", std::move(patches));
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
    ctx.out("patches", std::move(patches));
  }

 private:
  TileLevelingOptions options_;
};

std::vector<graph::PortSpec> inputs(bool with_candidates) {
  std::vector<graph::PortSpec> ports = {
      graph::PortSpec::of<SceneContext>("scene", "cameras and photos"),
      graph::PortSpec::of<TileInput>("tile", "the tile's mesh"),
      graph::PortSpec::of<Candidates>("candidates", "per-vertex global candidate views (refined)"),
      graph::PortSpec::of<Labeling>("labeling", "one view per face"),
  };
  // The baselines do not need the candidates, but accept them so pipelines can swap impls freely.
  if (!with_candidates) ports[2].optional = true;
  return ports;
}

graph::ParamSpec window_param() {
  return graph::ParamSpec::integer("window", 5, 1, 64,
                                   "side n of the n x n pixel window averaged around a vertex's projection");
}

graph::NodeDescriptor descriptor(std::string impl, std::string doc, bool with_candidates) {
  graph::NodeDescriptor d;
  d.type = "VertexAdjust";
  d.impl = std::move(impl);
  d.doc = std::move(doc);
  d.scope = graph::Scope::PerTile;
  d.inputs = inputs(with_candidates);
  d.outputs = {graph::PortSpec::of<TexturePatches>("patches", "texture patches with per-vertex colour adjustments")};
  return d;
}

}  // namespace

void register_vertex_adjust(graph::Registry& registry) {
  graph::NodeDescriptor global = descriptor(
      "global_reference",
      "Groups faces with the same view into texture patches and moves every patch-boundary vertex "
      "(tile border included) to a globally consistent target: the mean (or median) n x n window colour "
      "over the vertex's candidate views (paper, equation 1). Inner vertices are left to MVCInterpolate.",
      true);
  global.default_impl = true;
  global.params = {window_param(),
                   graph::ParamSpec::choice("target", "mean", {"mean", "median"},
                                            "how the candidate views' windows make the target: the paper's mean, or "
                                            "the per-channel median (ignores a minority that sees something else)"),
                   graph::ParamSpec::choice("footprint", "surface", {"surface", "pixels"},
                                            "surface: every photo averages the same square of surface (n x n points "
                                            "at the finest candidate's pixel spacing); pixels: n x n pixels of each "
                                            "photo, more ground in coarser photos"),
                   graph::ParamSpec::choice("model", "offset", {"offset", "gain"},
                                            "offset: add target - own (the paper); gain: multiply by target / own "
                                            "per channel, interpolated as a log (an exposure difference)")};
  global.create = [](const graph::Params& p) {
    const auto statistic = p.get_string("target") == "median" ? TargetStatistic::Median : TargetStatistic::Mean;
    const auto footprint = p.get_string("footprint") == "pixels" ? WindowFootprint::Pixels : WindowFootprint::Surface;
    const auto model = p.get_string("model") == "gain" ? AdjustmentModel::LogGain : AdjustmentModel::Offset;
    return std::make_unique<GlobalReferenceNode>(static_cast<int>(p.get_int("window")), statistic, footprint, model);
  };
  registry.add(std::move(global));

  graph::NodeDescriptor none = descriptor(
      "none", "Texture patches without any colour adjustment (all zero, complete): the comparison baseline.", false);
  none.create = [](const graph::Params&) { return std::make_unique<NoAdjustmentNode>(); };
  registry.add(std::move(none));

  graph::NodeDescriptor leveling = descriptor(
      "tile_leveling",
      "Waechter/Lempitsky-Ivanov seam leveling inside the tile only: per-vertex-per-patch adjustments "
      "by sparse least squares (seam colour differences + lambda * smoothness), conjugate gradient. "
      "Sets every vertex; shows seams at tile borders.",
      false);
  leveling.params = {
      window_param(),
      graph::ParamSpec::real("lambda", 0.1, 1e-6, 1e6, "weight of the smoothness term inside each patch"),
      graph::ParamSpec::integer("max_iterations", 1000, 1, 100000, "conjugate gradient iterations at most"),
  };
  leveling.create = [](const graph::Params& p) {
    TileLevelingOptions options;
    options.window = static_cast<int>(p.get_int("window"));
    options.lambda = p.get_float("lambda");
    options.max_iterations = static_cast<int>(p.get_int("max_iterations"));
    return std::make_unique<TileLevelingNode>(options);
  };
  registry.add(std::move(leveling));
}

}  // namespace utx::nodes
