#include "nodes/bake/register.h"

#include "nodes/bake/bake_tile.h"
#include "nodes/bake/baked_tile.h"

namespace utx::nodes {
namespace {

class AtlasBake : public graph::Node {
 public:
  explicit AtlasBake(bake::BakeOptions options) : options_(options) { options_.check(); }

  void process(graph::NodeContext& ctx) const override {
    bake::BakeHooks hooks;
    hooks.warn = [&](const std::string& m) { ctx.warn(m); };
    hooks.progress = [&](double f, const std::string& m) { ctx.progress(f, m); };
    hooks.check_cancelled = [&] { ctx.check_cancelled(); };
    BakedTile baked = bake::bake_tile(ctx.in<SceneContext>("scene"), ctx.in<TileInput>("tile"),
                                      ctx.in<Labeling>("labeling"), ctx.in<TexturePatches>("patches"), options_, hooks);
    ctx.stat("bake_faces", static_cast<double>(baked.faces));
    ctx.stat("bake_filled_faces", static_cast<double>(baked.filled_faces));
    ctx.stat("bake_untextured_faces", static_cast<double>(baked.untextured_faces));
    ctx.stat("bake_charts", static_cast<double>(baked.charts));
    ctx.stat("bake_split_faces", static_cast<double>(baked.split_faces));
    ctx.stat("bake_scaled_charts", static_cast<double>(baked.scaled_charts));
    ctx.stat("bake_pages", static_cast<double>(baked.pages));
    ctx.stat("bake_page_texels", static_cast<double>(baked.page_texels));
    ctx.stat("bake_atlas_fill", baked.atlas_fill);
    ctx.stat("bake_covered_fill", baked.covered_fill);
    ctx.stat("bake_chart_seconds", baked.chart_seconds);
    ctx.stat("bake_pack_seconds", baked.pack_seconds);
    ctx.stat("bake_sample_seconds", baked.sample_seconds);
    ctx.stat("bake_write_seconds", baked.write_seconds);
    ctx.stat("bake_seconds", baked.total_seconds);
    ctx.out("result", std::move(baked));
  }

 private:
  bake::BakeOptions options_;
};

}  // namespace

void register_bake(graph::Registry& registry) {
  using graph::ParamSpec;
  using graph::PortSpec;
  graph::NodeDescriptor d;
  d.type = "Bake";
  d.impl = "atlas";
  d.version = 2;  // 2: .glb written +Y up, with _VIEW
  d.default_impl = true;
  d.doc =
      "Cuts every texture patch into charts laid out by its projection into its own photo (split where the "
      "projection folds or overlaps itself, scaled down where a chart would exceed a page), samples the photo "
      "bilinearly plus the interpolated colour adjustment, dilates around each chart, packs the charts into "
      "atlas pages (skyline, largest first) and writes <id>.obj/.mtl, <id>_page<N>.png, <id>.glb and the "
      "per-face sidecar <id>.faces.json into the tile's output folder atomically. Faces without a usable photo "
      "are filled: their vertex colours are the harmonic fill of the colours the textured faces around them "
      "show at their shared vertices, baked into small charts of their own and listed as filled in the "
      "sidecar; faces whose unseen region touches no textured face keep a separate grey material, never a "
      "photo.";
  d.scope = graph::Scope::PerTile;
  d.inputs = {PortSpec::of<SceneContext>("scene", "cameras, photos and the image cache"),
              PortSpec::of<TileInput>("tile", "the tile's mesh and output folder"),
              PortSpec::of<Labeling>("labeling", "the view chosen for each face"),
              PortSpec::of<TexturePatches>("patches", "texture patches with per-vertex colour adjustments")};
  d.outputs = {PortSpec::of<BakedTile>("result", "written files, counts, atlas fill, timings")};
  d.params = {
      ParamSpec::real("texel_density", 1.0, 0.01, 64.0,
                      "chart texels per photo pixel (1 = the photo's own resolution)"),
      ParamSpec::integer("padding", 2, 0, 64, "texels dilated around every chart so filtering never bleeds"),
      ParamSpec::integer("max_page_size", 8192, 64, 16384, "largest atlas page side, texels"),
      ParamSpec::boolean("write_glb", true, "also write a binary glTF 2.0 file with the pages embedded"),
      ParamSpec::boolean("fill_unseen", true,
                         "colour the faces no photo textures from the textured faces around them (false: grey)"),
  };
  d.create = [](const graph::Params& p) -> std::unique_ptr<graph::Node> {
    bake::BakeOptions options;
    options.texel_density = p.get_float("texel_density");
    options.padding = static_cast<int>(p.get_int("padding"));
    options.max_page_size = static_cast<int>(p.get_int("max_page_size"));
    options.write_glb = p.get_bool("write_glb");
    options.fill_unseen = p.get_bool("fill_unseen");
    return std::make_unique<AtlasBake>(options);
  };
  registry.add(std::move(d));
}

}  // namespace utx::nodes
