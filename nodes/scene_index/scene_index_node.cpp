// SceneIndex/vdb: builds the occupancy index from every tile mesh (one at a time), persists it as
// global_dir/scene_index.vdb and reuses it while the meshes and parameters are unchanged.

#include <chrono>
#include <fstream>

#include <nlohmann/json.hpp>

#include "graph/registry.h"
#include "nodes/common/run_inputs.h"
#include "nodes/scene_index/register.h"
#include "nodes/scene_index/scene_index_packet.h"
#include "scene/atomic_file.h"
#include "scene/index/scene_fingerprint.h"

namespace utx::nodes {
namespace {

constexpr int kVersion = 1;

// Auto voxel size: the scene's longest side over `resolution` voxels.
double choose_voxel_size(const scene::Scene& scene, double voxel_size, std::int64_t resolution) {
  if (voxel_size > 0) return voxel_size;
  const scene::Box3 box = scene.bounds();
  const double extent = box.empty() ? 1.0 : box.size().maxCoeff();
  return extent > 0 ? extent / static_cast<double>(resolution) : 1.0;
}

std::string read_fingerprint(const std::filesystem::path& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j.value("fingerprint", std::string()) : std::string();
}

class SceneIndexNode : public graph::Node {
 public:
  explicit SceneIndexNode(const graph::Params& p)
      : voxel_size_(p.get_float("voxel_size")), resolution_(p.get_int("resolution")) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const SceneContext& sc = ctx.in<SceneContext>("scene");
    const scene::Scene& scene = *sc.scene;
    std::filesystem::create_directories(sc.global_dir);
    const double voxel = choose_voxel_size(scene, voxel_size_, resolution_);

    scene::Fingerprint fp;
    fp.add("SceneIndex").add(std::int64_t{kVersion}).add(voxel);
    scene::add_tile_meshes(fp, scene);
    const std::filesystem::path vdb = sc.global_dir / "scene_index.vdb";
    const std::filesystem::path manifest = sc.global_dir / "scene_index.json";

    std::shared_ptr<const scene::SceneIndex> index;
    const bool reuse = std::filesystem::exists(vdb) && read_fingerprint(manifest) == fp.hex();
    if (reuse) {
      index = std::make_shared<const scene::SceneIndex>(scene::SceneIndex::load(vdb));
    } else {
      scene::SceneIndex::Builder builder(voxel);
      for (std::size_t t = 0; t < scene.tiles.size(); ++t) {
        ctx.check_cancelled();
        builder.add_mesh(scene::load_mesh(scene.tiles[t].mesh_path));
        ctx.progress(double(t + 1) / scene.tiles.size(), "tile " + scene.tiles[t].id);
      }
      auto built = std::make_shared<scene::SceneIndex>(builder.finish());
      built->save(vdb);
      // The manifest goes last: a crash before it leaves an index that is rebuilt next time.
      scene::write_file_atomically(manifest, [&](std::ostream& out) {
        out << nlohmann::json{{"fingerprint", fp.hex()}, {"voxel_size", voxel}}.dump(1) << '\n';
      });
      index = std::move(built);
    }
    ctx.stat("recomputed", reuse ? 0.0 : 1.0);
    ctx.stat("voxel_size", index->voxel_size());
    ctx.stat("active_voxels", static_cast<double>(index->active_voxels()));
    ctx.stat("memory_bytes", static_cast<double>(index->memory_bytes()));
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out<SceneIndexPacket>("index", SceneIndexPacket{std::move(index), vdb});
  }

 private:
  double voxel_size_;
  std::int64_t resolution_;
};

}  // namespace

void register_scene_index(graph::Registry& registry) {
  graph::NodeDescriptor d;
  d.type = "SceneIndex";
  d.impl = "vdb";
  d.version = kVersion;
  d.default_impl = true;
  d.scope = graph::Scope::Global;
  d.doc =
      "Builds a conservative OpenVDB occupancy grid over all tile meshes (one tile in memory at a "
      "time) for cross-tile occlusion queries; persisted as global_dir/scene_index.vdb and reused "
      "while the meshes and parameters are unchanged.";
  d.inputs = {graph::PortSpec::of<SceneContext>("scene", "the scene: tile meshes")};
  d.outputs = {graph::PortSpec::of<SceneIndexPacket>("index", "occupancy index of the whole scene")};
  d.params = {
      graph::ParamSpec::real("voxel_size", 0.0, 0.0, std::nullopt,
                             "voxel edge in scene units; 0 = longest scene side / resolution"),
      graph::ParamSpec::integer("resolution", 2048, 16, 65536, "voxels along the longest scene side when voxel_size is 0"),
  };
  d.concurrency = 1;
  d.create = [](const graph::Params& p) { return std::make_unique<SceneIndexNode>(p); };
  registry.add(std::move(d));
}

}  // namespace utx::nodes
