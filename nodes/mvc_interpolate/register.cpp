#include "nodes/mvc_interpolate/register.h"

#include <memory>
#include <stdexcept>

#include "graph/registry.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/seam_measure.h"
#include "nodes/common/texture_patches.h"
#include "nodes/mvc_interpolate/mean_value_interpolation.h"

namespace utx::nodes {

namespace {

class MeanValueNode final : public graph::Node {
 public:
  explicit MeanValueNode(bool measure_patch_seams) : measure_patch_seams_(measure_patch_seams) {}

  void process(graph::NodeContext& ctx) const override {
    const graph::Packet& input = ctx.input("patches");
    const auto& patches = input.get<TexturePatches>();
    const auto& scene_context = ctx.in<SceneContext>("scene");
    const auto& tile = ctx.in<TileInput>("tile");
    if (patches.adjustments_complete) {
      ctx.stat("inner_vertices", 0);
      if (measure_patch_seams_) report_patch_seams(ctx, scene_context, tile, patches);
      ctx.set_output("patches", input);  // already complete (e.g. tile_leveling): shared, not copied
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
    ctx.out("patches", std::move(result));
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
  graph::NodeDescriptor d;
  d.type = "MVCInterpolate";
  d.impl = "mvc";
  d.default_impl = true;
  d.doc =
      "Interpolates the colour adjustment of every inner vertex of a texture patch from the patch's "
      "boundary vertices with Floater's mean value coordinates, using the patch's projection into its "
      "own photo as planar embedding (sparse mean-value system, sparse LU per patch; holes and any "
      "boundary size). Input that is already complete passes through unchanged.";
  d.scope = graph::Scope::PerTile;
  d.inputs = {
      graph::PortSpec::of<SceneContext>("scene", "cameras (the embedding is the projection into the patch's photo)"),
      graph::PortSpec::of<TileInput>("tile", "the tile's mesh"),
      graph::PortSpec::of<TexturePatches>("patches", "patches with boundary adjustments"),
  };
  d.outputs = {graph::PortSpec::of<TexturePatches>("patches", "patches with every vertex adjusted")};
  d.params = {graph::ParamSpec::boolean(
      "measure_patch_seams", false,
      "also report stats patch_seam / patch_seam_unadjusted (surface windows) and patch_seam_pixel_windows / "
      "patch_seam_pixel_windows_unadjusted: mean colour difference across patch seams in linear RGB (reads photo "
      "windows twice more; for comparing colour methods)")};
  d.create = [](const graph::Params& p) { return std::make_unique<MeanValueNode>(p.get_bool("measure_patch_seams")); };
  registry.add(std::move(d));
}

}  // namespace utx::nodes
