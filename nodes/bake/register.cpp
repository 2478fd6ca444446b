#include "nodes/bake/register.h"

#include "nodes/bake/bake_ports.h"
#include "nodes/bake/bake_tile.h"
#include "nodes/bake/baked_tile.h"

namespace utx::nodes {
namespace {

class AtlasBake : public graph::Node {
 public:
  explicit AtlasBake(bake::BakeOptions options) : options_(options) { options_.check(); }

  void process(graph::NodeContext& ctx) const override {
    BakedTile baked =
        bake::bake_tile(ctx.in(ports::bake::kScene), ctx.in(ports::bake::kTile), ctx.in(ports::bake::kLabeling),
                        ctx.in(ports::bake::kPatches), options_, ctx, [&](const std::string& m) { ctx.warn(m); });
    ctx.stat("bake_faces", static_cast<double>(baked.faces));
    ctx.stat("bake_delivered_faces", static_cast<double>(baked.delivered_faces));
    ctx.stat("bake_dropped_faces", static_cast<double>(baked.dropped_faces));
    ctx.stat("bake_cut_faces", static_cast<double>(baked.cut_faces));
    ctx.stat("bake_filled_faces", static_cast<double>(baked.filled_faces));
    ctx.stat("bake_untextured_faces", static_cast<double>(baked.untextured_faces));
    ctx.stat("bake_charts", static_cast<double>(baked.charts));
    ctx.stat("bake_split_faces", static_cast<double>(baked.split_faces));
    ctx.stat("bake_scaled_charts", static_cast<double>(baked.scaled_charts));
    ctx.stat("bake_pages", static_cast<double>(baked.pages));
    ctx.stat("bake_page_texels", static_cast<double>(baked.page_texels));
    ctx.stat("bake_atlas_fill", baked.atlas_fill);
    ctx.stat("bake_covered_fill", baked.covered_fill);
    ctx.stat("bake_texel_ground_m", baked.texel_ground_m);
    ctx.stat("bake_chart_seconds", baked.chart_seconds);
    ctx.stat("bake_pack_seconds", baked.pack_seconds);
    ctx.stat("bake_sample_seconds", baked.sample_seconds);
    ctx.stat("bake_write_seconds", baked.write_seconds);
    ctx.stat("bake_seconds", baked.total_seconds);
    ctx.out(ports::bake::kResult, std::move(baked));
  }

 private:
  bake::BakeOptions options_;
};

}  // namespace

void register_bake(graph::Registry& registry) {
  using graph::PortSpec;
  graph::NodeType t;
  t.type = "Bake";
  t.doc = "Writes the tile's textured mesh: texture atlas pages and the mesh files that use them, into the tile's "
          "output folder.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::bake::kScene.spec(), ports::bake::kTile.spec(), ports::bake::kLabeling.spec(), ports::bake::kPatches.spec()};
  t.outputs = {ports::bake::kResult.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "Bake";
  d.impl = "atlas";
  d.version = 5;  // 2: .glb written +Y up, with _VIEW; 3: charts split and packed by outline, page_format;
                  // 4: padding sampled from the photo; 5: not beyond open edges of the surface
  d.default_impl = true;
  d.doc =
      "Cuts every texture patch into charts laid out by its projection into its own photo (split where the "
      "projection folds or overlaps itself, scaled down where a chart would exceed a page), samples the photo "
      "bilinearly plus the interpolated colour adjustment, also in a padding ring around each chart, packs the charts into "
      "atlas pages (by their outlines, tallest first) and writes <id>.obj/.mtl, <id>_page<N>.png (or .jpg), <id>.glb "
      "and the "
      "per-face sidecar <id>.faces.json into the tile's output folder atomically. Faces without a usable photo "
      "are filled: their vertex colours are the harmonic fill of the colours the textured faces around them "
      "show at their shared vertices, baked into small charts of their own and listed as filled in the "
      "sidecar; faces whose unseen region touches no textured face keep a separate grey material, never a "
      "photo.";
  d.params = bake::bake_option_params().specs();
  d.create = [](const graph::Params& p) -> std::unique_ptr<graph::Node> {
    return std::make_unique<AtlasBake>(bake::bake_option_params().read(p));
  };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
