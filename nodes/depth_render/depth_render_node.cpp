// DepthRender/raster: one global depth map per view from every tile mesh, one tile in memory at a
// time, by CPU rasterisation (see docs/visibility.md for why not Embree rays).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <tbb/parallel_for.h>

#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/run_inputs.h"
#include "nodes/depth_render/depth_manifest.h"
#include "nodes/depth_render/depth_rasteriser.h"
#include "nodes/depth_render/depth_raycast.h"
#include "nodes/depth_render/register.h"
#include "scene/image_write.h"
#include "scene/index/scene_fingerprint.h"

namespace utx::nodes {
namespace {

constexpr int kVersion = 2;  // 2: depth from the 1/z gradient (may differ in the last bit; none did on synth medium)

// Taken by both implementations: the type's shared parameters.
struct DepthRenderOptions {
  double resolution = 0.5;
  std::int64_t memory_mib = 512;
};

const graph::ParamTable<DepthRenderOptions>& depth_render_params() {
  static const auto table =
      graph::ParamTable<DepthRenderOptions>()
          .real("resolution", &DepthRenderOptions::resolution, 0.05, 1.0,
                "depth-map size relative to the photo (0.5: a depth pixel spans 2x2 photo pixels)")
          .integer("memory_mib", &DepthRenderOptions::memory_mib, 1, 1 << 20,
                   "memory for depth buffers held at once; more cameras per tile pass")
          .not_affecting_result();
  return table;
}

class DepthRenderNode : public graph::Node {
 public:
  DepthRenderNode(const DepthRenderOptions& options, bool ray_cast)
      : resolution_(options.resolution), memory_mib_(options.memory_mib), ray_cast_(ray_cast) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const SceneContext& sc = ctx.in<SceneContext>("scene");
    const scene::Scene& scene = *sc.scene;
    const std::filesystem::path dir = sc.global_dir / "depth";
    std::filesystem::create_directories(dir);

    scene::Fingerprint fp;
    fp.add("DepthRender").add(std::int64_t{kVersion}).add(resolution_).add(std::int64_t{ray_cast_});
    scene::add_cameras(fp, scene);
    scene::add_tile_meshes(fp, scene);
    const std::filesystem::path manifest = dir / "manifest.json";

    std::string damaged;
    std::optional<DepthMaps> maps = read_depth_manifest(manifest, fp.hex(), &damaged);
    if (!damaged.empty()) ctx.warn(damaged + "; rendering the depth maps again");
    ctx.stat("recomputed", maps ? 0.0 : 1.0);
    if (!maps) {
      // The manifest is the completion record: removed before any map is replaced, written last.
      std::error_code ignored;
      std::filesystem::remove(manifest, ignored);
      maps = render(ctx, scene, dir);
      write_depth_manifest(manifest, fp.hex(), *maps);
      // The cache may still hold maps of an earlier run under the same names.
      if (sc.images)
        for (const DepthMapInfo& info : maps->views) sc.images->invalidate(info.path);
    }
    maps->images = sc.images;
    ctx.stat("views", static_cast<double>(maps->views.size()));
    ctx.stat("min_depth", maps->min_depth);
    ctx.stat("max_depth", maps->max_depth);
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out<DepthMaps>("depth", std::move(*maps));
  }

 private:
  DepthMaps render(graph::NodeContext& ctx, const scene::Scene& scene, const std::filesystem::path& dir) const {
    DepthMaps maps;
    maps.resolution = resolution_;
    const std::size_t num_views = scene.views.size();
    maps.views.resize(num_views);

    // Cameras in batches whose buffers fit the memory budget; every tile mesh is streamed once per
    // batch, so neither all depth maps nor all meshes are ever resident together.
    std::size_t largest = 1;
    for (const auto& view : scene.views) {
      const DepthBuffer probe_size = make_depth_buffer(view.camera, resolution_);
      largest = std::max(largest, probe_size.depth.size() * sizeof(float));
    }
    const std::size_t budget = static_cast<std::size_t>(memory_mib_) << 20;
    const std::size_t batch = std::clamp<std::size_t>(budget / largest, 1, std::max<std::size_t>(num_views, 1));
    const std::size_t passes = (num_views + batch - 1) / batch;
    ctx.stat("camera_batches", static_cast<double>(passes));

    std::size_t triangles_drawn = 0;
    for (std::size_t first = 0; first < num_views; first += batch) {
      const std::size_t last = std::min(num_views, first + batch);
      std::vector<DepthBuffer> buffers(last - first);
      for (std::size_t v = first; v < last; ++v) buffers[v - first] = make_depth_buffer(scene.views[v].camera, resolution_);

      for (std::size_t t = 0; t < scene.tiles.size(); ++t) {
        ctx.check_cancelled();
        const scene::TriangleMesh mesh = scene.load_tile_mesh(scene.tiles[t]);
        std::vector<std::size_t> drawn(last - first, 0);
        if (ray_cast_) {
          scene::RayCaster rays;  // one per tile, used for every camera of the batch, then dropped
          rays.add_mesh(mesh);
          rays.commit();
          tbb::parallel_for(std::size_t{0}, last - first, [&](std::size_t i) {
            ray_cast_depth(rays, mesh, scene.views[first + i].camera, buffers[i]);
          });
        } else {
          const std::vector<FaceBlock> blocks = make_face_blocks(mesh);
          tbb::parallel_for(std::size_t{0}, last - first, [&](std::size_t i) {
            drawn[i] = rasterise_depth(mesh, blocks, scene.views[first + i].camera, buffers[i]);
          });
        }
        for (std::size_t d : drawn) triangles_drawn += d;
        ctx.progress((double(first) + double(last - first) * double(t + 1) / scene.tiles.size()) / num_views,
                     "tile " + scene.tiles[t].id);
      }

      for (std::size_t v = first; v < last; ++v) {
        DepthBuffer& buffer = buffers[v - first];
        for (float d : buffer.depth)
          if (std::isfinite(d)) {
            maps.min_depth = std::min(maps.min_depth, d);
            maps.max_depth = std::max(maps.max_depth, d);
          }
        char name[32];
        std::snprintf(name, sizeof name, "view_%05zu.exr", v);
        DepthMapInfo& info = maps.views[v];
        info.path = dir / name;
        info.width = buffer.width;
        info.height = buffer.height;
        info.scale = buffer.scale;
        scene::write_image(info.path, buffer.width, buffer.height, 1, buffer.depth, scene::Encoding::LinearFloat);
        buffer = DepthBuffer();  // release as soon as written
      }
    }
    ctx.stat("triangles_drawn", static_cast<double>(triangles_drawn));
    return maps;
  }

  double resolution_;
  std::int64_t memory_mib_;
  bool ray_cast_;
};

}  // namespace

void register_depth_render(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "DepthRender";
  t.doc = "Once per run: one global depth map per view from all tile meshes (one tile in memory at a time, "
          "per-pixel minimum), stored as float EXR (camera-z, +inf = no surface) in global_dir/depth and reused "
          "while cameras, meshes and parameters are unchanged.";
  t.scope = graph::Scope::Global;
  t.inputs = {graph::PortSpec::of<SceneContext>("scene", "the scene: views and tile meshes")};
  t.outputs = {graph::PortSpec::of<DepthMaps>("depth", "one depth map per view, read through the image cache")};
  t.params = depth_render_params().specs();
  registry.add_type(std::move(t));
  for (const bool ray_cast : {false, true}) {
    graph::NodeImpl d;
    d.type = "DepthRender";
    d.impl = ray_cast ? "embree" : "raster";
    d.version = kVersion;
    d.default_impl = !ray_cast;
    d.doc = ray_cast ? "Ray casts the depth maps with Embree, one RayCaster per tile."
                     : "Rasterises the depth maps on the CPU.";
    d.concurrency = 1;
    d.create = [ray_cast](const graph::Params& p) {
      return std::make_unique<DepthRenderNode>(depth_render_params().read(p), ray_cast);
    };
    registry.add_impl(std::move(d));
  }
}

}  // namespace utx::nodes
