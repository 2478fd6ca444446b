// SceneIndex/vdb: builds the occupancy index from every tile mesh (one at a time), persists it as
// global_dir/scene_index.vdb and reuses it while the meshes and parameters are unchanged.

#include <chrono>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/ports/scene_index.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"
#include "nodes/scene_index/register.h"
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

// The completion record written after the index: what it was built from and the stamp of the
// file as written, so a truncated or damaged index is never taken for a valid one.
struct IndexRecord {
  std::string fingerprint;
  core::FileStamp stamp;
};

std::optional<IndexRecord> read_record(const std::filesystem::path& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("file") || !j["file"].is_object()) return std::nullopt;
  const auto& f = j["file"];
  if (!j.value("fingerprint", nlohmann::json()).is_string() || !f.value("size", nlohmann::json()).is_number_unsigned() ||
      !f.value("checksum", nlohmann::json()).is_string())
    return std::nullopt;
  const auto checksum = core::from_hex(f["checksum"].get<std::string>());
  if (!checksum) return std::nullopt;
  return IndexRecord{j["fingerprint"].get<std::string>(), {f["size"].get<std::uint64_t>(), *checksum}};
}

struct SceneIndexOptions {
  double voxel_size = 0.0;  // 0: from resolution
  std::int64_t resolution = 2048;
};

const graph::ParamTable<SceneIndexOptions>& scene_index_params() {
  static const auto table =
      graph::ParamTable<SceneIndexOptions>()
          .real("voxel_size", &SceneIndexOptions::voxel_size, 0.0, std::nullopt,
                "voxel edge in scene units; 0 = longest scene side / resolution")
          .integer("resolution", &SceneIndexOptions::resolution, 16, 65536,
                   "voxels along the longest scene side when voxel_size is 0");
  return table;
}

class SceneIndexNode : public graph::Node {
 public:
  explicit SceneIndexNode(const SceneIndexOptions& options)
      : voxel_size_(options.voxel_size), resolution_(options.resolution) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const SceneContext& sc = ctx.in(ports::scene_index::kScene);
    const scene::Scene& scene = *sc.scene;
    std::filesystem::create_directories(sc.global_dir);
    const double voxel = choose_voxel_size(scene, voxel_size_, resolution_);

    scene::Fingerprint fp;
    fp.add(core::to_hex(ctx.cache_key()));
    scene::add_tile_meshes(fp, scene);
    const std::filesystem::path vdb = sc.global_dir / "scene_index.vdb";
    const std::filesystem::path manifest = sc.global_dir / "scene_index.json";

    std::shared_ptr<const scene::SceneIndex> index;
    bool reuse = false;
    // Rank 0 checks and, when needed, builds; the other ranks of a distributed run then load what it
    // wrote. One process: rank 0 is this one.
    ctx.share().on_first_rank(ctx.node_name(), [&] {
      index = load_recorded_index(ctx, manifest, vdb, fp.hex(), /*warn=*/true);
      reuse = index != nullptr;
      if (!reuse) index = build_and_save(ctx, scene, voxel, manifest, vdb, fp.hex());
    });
    if (!index) {
      index = load_recorded_index(ctx, manifest, vdb, fp.hex(), /*warn=*/false);
      if (!index)
        throw std::runtime_error(vdb.string() + " or its record " + manifest.string() +
                                 " is not readable here after rank 0 wrote it (is OUT on a file system every rank shares?)");
      reuse = true;
    }
    ctx.stat("recomputed", reuse ? 0.0 : 1.0);
    ctx.stat("voxel_size", index->voxel_size());
    ctx.stat("active_voxels", static_cast<double>(index->active_voxels()));
    ctx.stat("memory_bytes", static_cast<double>(index->memory_bytes()));
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out(ports::scene_index::kIndex, SceneIndexPacket{std::move(index), vdb});
  }

 private:
  // The index the record describes, if the record matches the inputs and the file is the one it
  // describes and loads; null otherwise (with a warning where an index was expected).
  static std::shared_ptr<const scene::SceneIndex> load_recorded_index(graph::NodeContext& ctx,
                                                                      const std::filesystem::path& manifest,
                                                                      const std::filesystem::path& vdb,
                                                                      const std::string& fingerprint, bool warn) {
    const std::optional<IndexRecord> record = read_record(manifest);
    if (!record || record->fingerprint != fingerprint) return nullptr;
    const std::optional<core::FileStamp> on_disk = core::stamp_of_file(vdb);
    if (!on_disk) {
      if (warn) ctx.warn(vdb.string() + " is missing or unreadable; rebuilding the scene index");
      return nullptr;
    }
    if (!(*on_disk == record->stamp)) {
      if (warn)
        ctx.warn(vdb.string() + " does not match its completion record (" + std::to_string(on_disk->size) + " bytes, " +
                 std::to_string(record->stamp.size) + " written); rebuilding the scene index");
      return nullptr;
    }
    try {
      return std::make_shared<const scene::SceneIndex>(scene::SceneIndex::load(vdb));
    } catch (const scene::SceneIndexError& e) {
      if (warn) ctx.warn(std::string(e.what()) + "; rebuilding the scene index");
      return nullptr;
    }
  }

  static std::shared_ptr<const scene::SceneIndex> build_and_save(graph::NodeContext& ctx, const scene::Scene& scene,
                                                                 double voxel, const std::filesystem::path& manifest,
                                                                 const std::filesystem::path& vdb,
                                                                 const std::string& fingerprint) {
    // The record goes first and comes back last: an interrupted rebuild leaves no record.
    std::error_code ignored;
    std::filesystem::remove(manifest, ignored);
    scene::SceneIndex::Builder builder(voxel);
    for (std::size_t t = 0; t < scene.tiles.size(); ++t) {
      ctx.check_cancelled();
      try {
        builder.add_mesh(scene.load_tile_mesh(scene.tiles[t]), [&] { ctx.check_cancelled(); });
      } catch (const scene::SceneIndexError& e) {
        throw scene::SceneIndexError("tile '" + scene.tiles[t].id + "': " + e.what());
      }
      ctx.progress(double(t + 1) / scene.tiles.size(), "tile " + scene.tiles[t].id);
    }
    auto built = std::make_shared<scene::SceneIndex>(builder.finish());
    const core::FileStamp stamp = built->save(vdb);
    core::write_file_atomically(manifest, [&](std::ostream& out) {
      out << nlohmann::json{{"fingerprint", fingerprint},
                            {"voxel_size", voxel},
                            {"file", {{"name", vdb.filename().string()},
                                      {"size", stamp.size},
                                      {"checksum", core::to_hex(stamp.checksum)}}}}
                 .dump(1)
          << '\n';
    });
    return built;
  }

  double voxel_size_;
  std::int64_t resolution_;
};

}  // namespace

void register_scene_index(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "SceneIndex";
  t.doc = "Once per run: an index of the whole scene's surfaces that answers occlusion queries for a tile "
          "without holding the other tiles' meshes.";
  t.scope = graph::Scope::Global;
  t.inputs = {ports::scene_index::kScene.spec()};
  t.outputs = {ports::scene_index::kIndex.spec()};
  t.produced_on_first_rank = true;
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "SceneIndex";
  d.impl = "vdb";
  d.version = kVersion;
  d.default_impl = true;
  d.doc =
      "Builds a conservative OpenVDB occupancy grid over all tile meshes (one tile in memory at a "
      "time) for cross-tile occlusion queries; persisted as global_dir/scene_index.vdb and reused "
      "while the meshes and parameters are unchanged.";
  d.params = scene_index_params().specs();
  d.concurrency = 1;
  d.create = [](const graph::Params& p) { return std::make_unique<SceneIndexNode>(scene_index_params().read(p)); };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
