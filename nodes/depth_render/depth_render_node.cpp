// DepthRender/raster: one global depth map per view from every tile mesh, one tile in memory at a
// time, by CPU rasterisation (see docs/visibility.md for why not Embree rays).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include <tbb/parallel_for.h>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/ports/depth_render.h"
#include "nodes/common/run_inputs.h"
#include "nodes/depth_render/depth_manifest.h"
#include "nodes/depth_render/depth_rasteriser.h"
#include "nodes/depth_render/depth_raycast.h"
#include "nodes/depth_render/register.h"
#include "scene/image_write.h"
#include "scene/index/scene_fingerprint.h"

namespace utx::nodes {
namespace {

constexpr int kVersion = 3;  // 2: depth from the 1/z gradient; 3: 16-bit codes in deflated TIFF, not float EXR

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
    const SceneContext& sc = ctx.in(ports::depth_render::kScene);
    const scene::Scene& scene = *sc.scene;
    const std::filesystem::path dir = sc.global_dir / "depth";
    std::filesystem::create_directories(dir);

    scene::Fingerprint fp;
    fp.add(core::to_hex(ctx.cache_key()));
    scene::add_cameras(fp, scene);
    scene::add_tile_meshes(fp, scene);
    const std::filesystem::path manifest = dir / "manifest.json";

    std::string damaged;
    std::optional<DepthMaps> maps = read_depth_manifest(manifest, fp.hex(), &damaged);
    if (!damaged.empty()) ctx.warn(damaged + "; rendering the depth maps again");
    ctx.stat("recomputed", maps ? 0.0 : 1.0);
    // Every rank of a distributed run takes part in the split, also when its manifest is in order
    // (then with no batches): a rank that skipped it would leave the others waiting.
    if (!maps) {
      // The manifest is the completion record: removed before any map is replaced, written last.
      std::error_code ignored;
      std::filesystem::remove(manifest, ignored);
      remove_stale_maps(dir, scene.views.size());
    }
    // Sizing the batches probes every view's buffer: only worth it when there is something to render.
    const BatchPlan plan = maps ? BatchPlan{} : plan_batches(scene, ctx.share().ranks());
    std::map<std::size_t, RenderedBatch> rendered;
    ctx.share().split(ctx.node_name(), plan.count(), [&](std::size_t b) {
      rendered[b] = render_batch(ctx, scene, dir, plan, b, plan.count() > 1);
      if (ctx.share().ranks() > 1) write_batch_record(batch_record_path(dir, plan.first(b)), fp.hex(), rendered[b]);
    });
    if (!maps) {
      ctx.stat("camera_batches", static_cast<double>(plan.count()));
      std::size_t triangles_drawn = 0;
      for (const auto& [b, batch] : rendered) triangles_drawn += batch.triangles_drawn;
      ctx.stat("triangles_drawn", static_cast<double>(triangles_drawn));
      maps = DepthMaps();
      maps->resolution = resolution_;
      maps->views.resize(scene.views.size());
      for (std::size_t b = 0; b < plan.count(); ++b) {
        auto it = rendered.find(b);
        // Rendered by another rank: its record is on the shared disk now.
        const RenderedBatch batch = it != rendered.end() ? std::move(it->second) : read_batch_record(dir, fp.hex(), plan, b);
        for (std::size_t i = 0; i < batch.views.size(); ++i) maps->views[plan.first(b) + i] = batch.views[i];
        maps->min_depth = std::min(maps->min_depth, batch.min_depth);
        maps->max_depth = std::max(maps->max_depth, batch.max_depth);
      }
      if (ctx.share().rank() == 0) write_depth_manifest(manifest, fp.hex(), *maps);
      // The cache may still hold maps of an earlier run under the same names.
      if (sc.images)
        for (const DepthMapInfo& info : maps->views) sc.images->invalidate(info.path);
    }
    maps->images = sc.images;
    ctx.stat("views", static_cast<double>(maps->views.size()));
    ctx.stat("min_depth", maps->min_depth);
    ctx.stat("max_depth", maps->max_depth);
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out(ports::depth_render::kDepth, std::move(*maps));
  }

 private:
  // Cameras in batches whose buffers fit the memory budget; every tile mesh is streamed once per
  // batch, so neither all depth maps nor all meshes are ever resident together. Several ranks
  // get smaller batches, a few per rank, so that the one that asks first takes the next.
  struct BatchPlan {
    std::size_t views = 0;
    std::size_t size = 1;
    std::size_t count() const { return (views + size - 1) / size; }
    std::size_t first(std::size_t b) const { return b * size; }
    std::size_t last(std::size_t b) const { return std::min(views, (b + 1) * size); }
  };

  struct RenderedBatch {
    std::vector<DepthMapInfo> views;
    float min_depth = std::numeric_limits<float>::infinity();
    float max_depth = 0;
    std::size_t triangles_drawn = 0;  // by this rank; not recorded for the others
  };

  BatchPlan plan_batches(const scene::Scene& scene, int ranks) const {
    BatchPlan plan;
    plan.views = scene.views.size();
    std::size_t largest = 1;
    for (const auto& view : scene.views) {
      const DepthBuffer probe_size = make_depth_buffer(view.camera, resolution_);
      largest = std::max(largest, probe_size.depth.size() * sizeof(float));
    }
    const std::size_t budget = static_cast<std::size_t>(memory_mib_) << 20;
    plan.size = std::clamp<std::size_t>(budget / largest, 1, std::max<std::size_t>(plan.views, 1));
    constexpr std::size_t kBatchesPerRank = 3;
    if (ranks > 1)
      plan.size = std::clamp<std::size_t>((plan.views + kBatchesPerRank * ranks - 1) / (kBatchesPerRank * ranks), 1, plan.size);
    return plan;
  }

  RenderedBatch render_batch(graph::NodeContext& ctx, const scene::Scene& scene, const std::filesystem::path& dir,
                             const BatchPlan& plan, std::size_t b, bool report_batch) const {
    const std::size_t first = plan.first(b), last = plan.last(b);
    std::vector<DepthBuffer> buffers(last - first);
    for (std::size_t v = first; v < last; ++v) buffers[v - first] = make_depth_buffer(scene.views[v].camera, resolution_);

    std::size_t triangles_drawn = 0;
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
      ctx.progress((double(first) + double(last - first) * double(t + 1) / scene.tiles.size()) / plan.views,
                   (report_batch ? "views " + std::to_string(first) + "-" + std::to_string(last - 1) + ", " : std::string()) +
                       "tile " + scene.tiles[t].id);
    }
    RenderedBatch batch;
    batch.triangles_drawn = triangles_drawn;
    batch.views.resize(last - first);
    for (std::size_t v = first; v < last; ++v) {
      DepthBuffer& buffer = buffers[v - first];
      float nearest = std::numeric_limits<float>::infinity(), farthest = 0;
      for (float d : buffer.depth)
        if (std::isfinite(d)) {
          nearest = std::min(nearest, d);
          farthest = std::max(farthest, d);
        }
      batch.min_depth = std::min(batch.min_depth, nearest);
      batch.max_depth = std::max(batch.max_depth, farthest);
      DepthMapInfo& info = batch.views[v - first];
      info.path = dir / depth_map_name(v);
      info.width = buffer.width;
      info.height = buffer.height;
      info.scale = buffer.scale;
      // Each map's codes span its own depths: the finest steps the 16 bits allow for that view.
      info.codes = nearest <= farthest ? DepthCodes::spanning(nearest, farthest) : DepthCodes{};
      scene::write_code_map(info.path, buffer.width, buffer.height, encode_depths(buffer.depth, info.codes));
      buffer = DepthBuffer();  // release as soon as written
    }
    return batch;
  }

  static std::string depth_map_name(std::size_t view) {
    char name[32];
    std::snprintf(name, sizeof name, "view_%05zu.tif", view);
    return name;
  }

  // Maps this render does not write: an older format's (float EXR) or views no longer in the scene.
  // Left there, they would keep their disk for as long as OUT is kept. Only names of maps
  // (view_NNNNN.ext): another rank's temporary files in the folder are being written.
  static void remove_stale_maps(const std::filesystem::path& dir, std::size_t views) {
    std::set<std::string> written;
    for (std::size_t v = 0; v < views; ++v) written.insert(depth_map_name(v));
    std::error_code ec;
    std::vector<std::filesystem::path> stale;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      const std::string ext = entry.path().extension().string();
      const bool map_name = name.size() == 14 && name.starts_with("view_") &&
                            std::all_of(name.begin() + 5, name.begin() + 10, [](char c) { return c >= '0' && c <= '9'; });
      if (map_name && (ext == ".exr" || ext == ".tif") && !written.count(name)) stale.push_back(entry.path());
    }
    for (const auto& file : stale) std::filesystem::remove(file, ec);
  }

  static std::filesystem::path batch_record_path(const std::filesystem::path& dir, std::size_t first) {
    char name[40];
    std::snprintf(name, sizeof name, "batch_%05zu.json", first);
    return dir / name;
  }

  // A distributed run's ranks render different batches; each leaves what the others need to
  // assemble the set (sizes, scales, depth range) beside its maps.
  static void write_batch_record(const std::filesystem::path& record, const std::string& fingerprint,
                                 const RenderedBatch& batch);
  static RenderedBatch read_batch_record(const std::filesystem::path& dir, const std::string& fingerprint,
                                         const BatchPlan& plan, std::size_t b);

  double resolution_;
  std::int64_t memory_mib_;
  bool ray_cast_;
};

void DepthRenderNode::write_batch_record(const std::filesystem::path& record_file, const std::string& fingerprint,
                                         const RenderedBatch& batch) {
  nlohmann::json views = nlohmann::json::array();
  for (const DepthMapInfo& v : batch.views)
    views.push_back({{"file", v.path.filename().string()}, {"width", v.width}, {"height", v.height},
                     {"scale", {v.scale.x(), v.scale.y()}}, {"nearest", v.codes.nearest}, {"step", v.codes.step}});
  const bool any = batch.max_depth >= batch.min_depth;
  const nlohmann::json record = {{"fingerprint", fingerprint},
                                 {"min_depth", any ? nlohmann::json(batch.min_depth) : nlohmann::json()},
                                 {"max_depth", any ? nlohmann::json(batch.max_depth) : nlohmann::json()},
                                 {"views", std::move(views)}};
  core::write_file_atomically(record_file, [&](std::ostream& out) { out << record.dump(1) << '\n'; });
}

DepthRenderNode::RenderedBatch DepthRenderNode::read_batch_record(const std::filesystem::path& dir,
                                                                  const std::string& fingerprint, const BatchPlan& plan,
                                                                  std::size_t b) {
  const std::filesystem::path path = batch_record_path(dir, plan.first(b));
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const auto fail = [&](const std::string& why) {
    return std::runtime_error(path.string() + ": " + why + " (the rank that rendered views " +
                              std::to_string(plan.first(b)) + "-" + std::to_string(plan.last(b) - 1) +
                              " left no usable record; is OUT on a file system every rank shares?)");
  };
  if (!in) throw fail("missing");
  if (j.is_discarded() || !j.is_object()) throw fail("not JSON");
  if (j.value("fingerprint", std::string()) != fingerprint) throw fail("written for other inputs");
  try {
    RenderedBatch batch;
    if (!j.at("min_depth").is_null()) {
      batch.min_depth = j.at("min_depth").get<float>();
      batch.max_depth = j.at("max_depth").get<float>();
    }
    if (j.at("views").size() != plan.last(b) - plan.first(b)) throw fail("holds another number of views");
    for (const auto& v : j.at("views")) {
      DepthMapInfo info;
      info.path = dir / v.at("file").get<std::string>();
      info.width = v.at("width").get<int>();
      info.height = v.at("height").get<int>();
      info.scale = Eigen::Vector2d(v.at("scale").at(0).get<double>(), v.at("scale").at(1).get<double>());
      info.codes.nearest = v.at("nearest").get<double>();
      info.codes.step = v.at("step").get<double>();
      batch.views.push_back(std::move(info));
    }
    return batch;
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("damaged (") + e.what() + ")");
  }
}

}  // namespace

void register_depth_render(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "DepthRender";
  t.doc = "Once per run: one global depth map per view from all tile meshes (one tile in memory at a time, "
          "per-pixel minimum), stored as 16-bit codes over each map's depth range (camera-z, a code for no "
          "surface) in deflated tiled TIFF in global_dir/depth, and reused while cameras, meshes and parameters "
          "are unchanged and every map matches its checksum.";
  t.scope = graph::Scope::Global;
  t.inputs = {ports::depth_render::kScene.spec()};
  t.outputs = {ports::depth_render::kDepth.spec()};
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
