#include "nodes/mvc_interpolate/register.h"

#include <memory>
#include <stdexcept>

#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/ports/mvc_interpolate.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/seam_measure.h"
#include "nodes/common/texture_patches.h"
#include "nodes/mvc_interpolate/mean_value_interpolation.h"

namespace utx::nodes {

namespace {

struct MeanValueNodeOptions {
  bool measure_patch_seams = false;
};

const graph::ParamTable<MeanValueNodeOptions>& mean_value_node_params() {
  static const auto table = graph::ParamTable<MeanValueNodeOptions>().boolean(
      "measure_patch_seams", &MeanValueNodeOptions::measure_patch_seams,
      "also report stats patch_seam / patch_seam_unadjusted (surface windows) and patch_seam_pixel_windows / "
      "patch_seam_pixel_windows_unadjusted: mean colour difference across patch seams in linear RGB (reads photo "
      "windows twice more; for comparing colour methods)");
  return table;
}

class MeanValueNode final : public graph::Node {
 public:
  explicit MeanValueNode(const MeanValueNodeOptions& options) : measure_patch_seams_(options.measure_patch_seams) {}

  void process(graph::NodeContext& ctx) const override {
    const graph::Packet& input = ctx.input(ports::mvc_interpolate::kPatchesIn.name);
    const auto& patches = input.get<TexturePatches>();
    const auto& scene_context = ctx.in(ports::mvc_interpolate::kScene);
    const auto& tile = ctx.in(ports::mvc_interpolate::kTile);
    if (patches.adjustments_complete) {
      ctx.stat("inner_vertices", 0);
      if (measure_patch_seams_) report_patch_seams(ctx, scene_context, tile, patches);
      ctx.set_output(std::string(ports::mvc_interpolate::kPatches.name), input);  // already complete (e.g. tile_leveling): shared, not copied
      return;
    }
    if (!scene_context.scene) throw std::invalid_argument("scene packet holds no scene");
    if (!tile.mesh) throw std::invalid_argument("tile '" + tile.id + "' holds no mesh");
    TexturePatches result = patches;
    const MeanValueStats stats = interpolate_inner_adjustments(*scene_context.scene, *tile.mesh, result);
    ctx.stat("patches_interpolated", static_cast<double>(stats.patches_solved));
    ctx.stat("inner_vertices", static_cast<double>(stats.inner_vertices));
    ctx.stat("surface_embeddings", static_cast<double>(stats.surface_embeddings));
    if (stats.patches_without_boundary > 0)
      ctx.warn(std::to_string(stats.patches_without_boundary) +
               " closed patches have no boundary to interpolate from and stay unadjusted");
    if (measure_patch_seams_) report_patch_seams(ctx, scene_context, tile, result);
    ctx.out(ports::mvc_interpolate::kPatches, std::move(result));
  }

 private:
  // The patch-seam measure of docs/colour.md over the tile's final adjustments: one number per
  // tile to compare colour methods by (VertexAdjust impls all end here).
  static void report_patch_seams(graph::NodeContext& ctx, const SceneContext& scene, const TileInput& tile,
                                 const TexturePatches& patches) {
    if (!scene.scene || !scene.images) throw std::invalid_argument("scene packet holds no scene or image store");
    if (!tile.mesh) throw std::invalid_argument("tile '" + tile.id + "' holds no mesh");
    const PatchSeamMeasure m = measure_patch_seams(*scene.scene, *scene.images, *tile.mesh, patches);
    ctx.stat("patch_seam", m.mean_difference);
    ctx.stat("patch_seam_unadjusted", m.mean_unadjusted);
    ctx.stat("patch_seam_samples", static_cast<double>(m.samples));
    // The same with n x n pixel windows, the measure before surface windows, for comparison.
    const PatchSeamMeasure by_pixels =
        measure_patch_seams(*scene.scene, *scene.images, *tile.mesh, patches, 5, WindowFootprint::Pixels);
    ctx.stat("patch_seam_pixel_windows", by_pixels.mean_difference);
    ctx.stat("patch_seam_pixel_windows_unadjusted", by_pixels.mean_unadjusted);
  }

  bool measure_patch_seams_;
};

}  // namespace

void register_mvc_interpolate(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "MVCInterpolate";
  t.doc = "Gives every inner vertex of each texture patch a colour adjustment, interpolated from the patch's "
          "boundary vertices.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::mvc_interpolate::kScene.spec(), ports::mvc_interpolate::kTile.spec(),
              ports::mvc_interpolate::kPatchesIn.spec()};
  t.outputs = {ports::mvc_interpolate::kPatches.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "MVCInterpolate";
  d.impl = "mvc";
  d.default_impl = true;
  d.doc =
      "Interpolates the colour adjustment of every inner vertex of a texture patch from the patch's "
      "boundary vertices with Floater's mean value coordinates, using the patch's projection into its "
      "own photo as planar embedding (sparse mean-value system, sparse LU per patch; holes and any "
      "boundary size). Input that is already complete passes through unchanged.";
  d.params = mean_value_node_params().specs();
  d.create = [](const graph::Params& p) { return std::make_unique<MeanValueNode>(mean_value_node_params().read(p)); };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
