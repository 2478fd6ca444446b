// `utexgen run [PIPELINE.json] --scene SCENE --out DIR`: every tile of a scene through the pipeline,
// with bounded tiles in flight, progress, per-tile outputs in OUT/tiles/<id>/, OUT/run.json, an
// HTML report in OUT/report/, and reruns that skip tiles whose inputs have not changed.

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include "apps/utexgen/commands.h"
#include "apps/utexgen/default_pipeline.h"
#include "apps/utexgen/node_registry.h"
#include "apps/utexgen/option_checks.h"
#include "apps/utexgen/output_folder.h"
#include "apps/utexgen/pipeline_file.h"
#include "apps/utexgen/run_report_writer.h"
#include "apps/utexgen/tile_inputs_key.h"
#include "core/atomic_file.h"
#include "distributed/launcher.h"
#ifdef UTEXGEN_WITH_MPI
#include "distributed/mpi_run.h"
#endif
#include "eval/holdout.h"
#include "graph/executor.h"
#include "graph/pipeline_load.h"
#include "graph/progress.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/run_sources.h"
#include "scene/image_store.h"
#include "scene/scene.h"
#include "scene/tile_box_reach.h"

namespace utx::app {
namespace {

std::atomic<bool> g_interrupted{false};

constexpr const char* kMeshCheck = "<mesh check>";

extern "C" void on_interrupt(int) { g_interrupted.store(true); }

struct RunOptions {
  std::string pipeline;
  std::string scene;
  std::string out;
  std::vector<std::string> overrides;
  std::vector<std::string> plugin_dirs;
  std::vector<std::string> only_tiles;
  int threads = 0;
  int holdout = 0;
  int holdout_fold = -1;
  int tiles_in_flight = 0;
  // Each photo region is read by three nodes of a tile and by the neighbouring tiles, so a larger
  // cap saves decoding and costs memory; the cap bounds the photo part of the peak, not the whole
  // (the default's trade-off on medium: docs/results.md, Memory).
  std::size_t cache_mib = 256;
  std::string progress = "auto";
  bool force = false;
  bool report = true;
};

// Removes the held-out photos from the scene, so no node can see them.
std::vector<std::string> apply_holdout(scene::Scene& scene, int k, int fold) {
  std::vector<std::string> names;
  for (const auto& v : scene.views) names.push_back(v.name);
  const std::vector<std::string> held = eval::held_out_views(names, k, fold);
  const std::set<std::string> held_set(held.begin(), held.end());
  std::erase_if(scene.views, [&](const scene::View& v) { return held_set.count(v.name) > 0; });
  for (auto& tile : scene.tiles) std::erase_if(tile.cameras, [&](const std::string& c) { return held_set.count(c) > 0; });
  return held;
}

// "size:mtime" of a mesh file, the same stamp the global products' fingerprints use.
std::string mesh_file_stamp(const std::filesystem::path& mesh) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(mesh, ec);
  if (ec) return {};
  const auto time = std::filesystem::last_write_time(mesh, ec);
  if (ec) return {};
  return std::to_string(size) + ":" + std::to_string(time.time_since_epoch().count());
}

// One tile mesh, checked: its stamp ("size:mtime"), its bounds in the user's frame, and what is
// wrong with it (a problem fails the tile, a warning is printed).
struct MeshCheck {
  std::string stamp, problem, warning;
  scene::Box3 bounds;
};

// The bounds `record` (mesh_check.json's entry of the mesh) holds for a mesh of this stamp.
std::optional<scene::Box3> recorded_bounds(const nlohmann::json& record, const std::string& stamp) {
  if (stamp.empty() || !record.is_object() || record.value("stamp", std::string()) != stamp) return std::nullopt;
  const nlohmann::json b = record.value("bounds", nlohmann::json());
  if (!b.is_array() || b.size() != 6 || !std::all_of(b.begin(), b.end(), [](const nlohmann::json& x) { return x.is_number(); }))
    return std::nullopt;
  scene::Box3 box;
  box.min = {b[0].get<double>(), b[1].get<double>(), b[2].get<double>()};
  box.max = {b[3].get<double>(), b[4].get<double>(), b[5].get<double>()};
  return box;
}

MeshCheck check_tile_mesh(const scene::Scene& scene, const scene::Tile& tile, const nlohmann::json& previous) {
  MeshCheck check;
  check.stamp = mesh_file_stamp(tile.mesh_path);
  const std::string key = tile.mesh_path.string();
  const std::optional<scene::Box3> known =
      previous.is_object() && previous.contains(key) ? recorded_bounds(previous[key], check.stamp) : std::nullopt;
  // Recorded in the user's frame, checked in the local one (that of the boxes).
  const auto shifted = [](scene::Box3 box, const Eigen::Vector3d& by) {
    if (!box.empty()) {
      box.min += by;
      box.max += by;
    }
    return box;
  };
  scene::Box3 local;
  if (known) {
    check.bounds = *known;
    local = shifted(*known, -scene.origin);
  } else {
    try {
      local = scene.load_tile_mesh(tile).bounds();
    } catch (const std::exception& e) {
      check.problem = e.what();
      return check;
    }
    check.bounds = shifted(local, scene.origin);
  }
  const scene::TileBoxReach reach = scene::tile_box_reach(tile.box, local);
  std::ostringstream what;
  what << "mesh '" << key << "' reaches " << reach.beyond << " beyond the tile's box in tiles.json";
  if (reach.too_far()) {
    what << ", more than the " << reach.allowed
         << " a tile's overlap may take (a quarter of the box's longest side): a stray vertex, or the wrong box";
    check.problem = what.str();
  } else if (reach.outside()) {
    check.warning = what.str();
  }
  return check;
}

// Loads every tile mesh before the global stage reads them all: a broken mesh then fails its own
// tile, with its cause, instead of the global stage and with it every tile. So does a mesh reaching
// far beyond its tile box (scene/tile_box_reach.h), whose stray vertices would stretch every
// tile's depth ranges and the scene index; one reaching a little beyond is run with a warning.
// Meshes that loaded in an earlier run and are unchanged since (OUT/global/mesh_check.json, with
// their bounds, so an edited box is checked again) are not read again, so a rerun of a large
// scene does not load every mesh once more.
std::vector<graph::TileReport> check_tile_meshes(scene::Scene& scene, const std::filesystem::path& record_file,
                                                bool write_record) {
  std::ifstream in(record_file);
  const nlohmann::json previous = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  std::vector<MeshCheck> checks(scene.tiles.size());
  tbb::parallel_for(std::size_t{0}, scene.tiles.size(),
                    [&](std::size_t i) { checks[i] = check_tile_mesh(scene, scene.tiles[i], previous); });
  std::vector<graph::TileReport> broken;
  std::vector<scene::Tile> usable;
  nlohmann::json checked = nlohmann::json::object();
  for (std::size_t i = 0; i < scene.tiles.size(); ++i) {
    const MeshCheck& c = checks[i];
    // Every rank checks; the lead alone speaks.
    if (write_record && !c.warning.empty())
      std::cerr << "utexgen run: warning: tile '" << scene.tiles[i].id << "': " << c.warning << '\n';
    if (c.problem.empty()) {
      if (!c.stamp.empty()) {
        const scene::Box3& b = c.bounds;
        checked[scene.tiles[i].mesh_path.string()] = {
            {"stamp", c.stamp}, {"bounds", {b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()}}};
      }
      usable.push_back(std::move(scene.tiles[i]));
      continue;
    }
    graph::TileReport r;
    r.tile = scene.tiles[i].id;
    r.status = graph::TileStatus::Failed;
    r.failed_node = kMeshCheck;
    r.error = c.problem;
    broken.push_back(std::move(r));
  }
  scene.tiles = std::move(usable);
  if (write_record) core::write_file_atomically(record_file, [&](std::ostream& out) { out << checked.dump(1) << "\n"; });
  return broken;
}

// Tiles that Bake finished in this run without a single face textured from a photo (a scene whose
// cameras all look away, poses in another frame): "done" would hide that nothing was textured.
struct UntexturedTiles {
  std::vector<std::string> ids;
  std::size_t baked = 0;  // tiles baked in this run
};
UntexturedTiles untextured_tiles(const graph::RunReport& report) {
  UntexturedTiles found;
  for (const graph::TileReport& tile : report.tiles) {
    if (tile.status != graph::TileStatus::Done) continue;
    for (const graph::NodeRun& node : tile.nodes) {
      const auto faces = node.stats.find("bake_faces");
      if (faces == node.stats.end()) continue;
      ++found.baked;
      const auto stat = [&](const char* name) {
        const auto it = node.stats.find(name);
        return it == node.stats.end() ? 0.0 : it->second;
      };
      if (faces->second > 0 && faces->second - stat("bake_filled_faces") - stat("bake_untextured_faces") <= 0)
        found.ids.push_back(tile.tile);
    }
  }
  return found;
}

#ifdef UTEXGEN_WITH_MPI
using Distributed = distributed::MpiRun;
#else
// Never made: without MPI there is only the one process.
struct Distributed {
  int rank() const { return 0; }
  int ranks() const { return 1; }
};
#endif

#ifdef UTEXGEN_WITH_MPI
// Rank 0's display of a distributed run: its executor knows only rank 0's tiles when it finishes,
// so the end of the run is announced once the other ranks' reports are merged in.
class RunEndAfterMerge final : public graph::ProgressSink {
 public:
  explicit RunEndAfterMerge(graph::ProgressSink& sink) : sink_(sink) {}
  void run_started(const std::string& pipeline, std::size_t tiles) override { sink_.run_started(pipeline, tiles); }
  void node_started(const std::string& node, const std::string& tile) override { sink_.node_started(node, tile); }
  void node_finished(const std::string& node, const std::string& tile, graph::NodeRunStatus status) override {
    sink_.node_finished(node, tile, status);
  }
  void progress(const graph::ProgressEvent& event) override { sink_.progress(event); }
  void tile_finished(const std::string& tile, graph::TileStatus status) override { sink_.tile_finished(tile, status); }
  void run_finished(const graph::RunReport&) override {}
  void merged_run_finished(const graph::RunReport& report) { sink_.run_finished(report); }

 private:
  graph::ProgressSink& sink_;
};

// Mesh files larger first: the proxy for a tile's work that a distributed run hands out by.
std::vector<std::size_t> largest_first(const std::vector<std::string>& ids,
                                       const std::map<std::string, const scene::Tile*>& tile_by_id) {
  std::vector<std::uintmax_t> bytes(ids.size(), 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(tile_by_id.at(ids[i])->mesh_path, ec);
    if (!ec) bytes[i] = size;
  }
  std::vector<std::size_t> order(ids.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bytes[a] > bytes[b]; });
  return order;
}
#endif

int run_pipeline(const RunOptions& options, Distributed* ranks) {
  // Rank 0 of a distributed run (or the only process) writes what belongs to the whole run.
  const bool lead = ranks == nullptr || ranks->rank() == 0;
  graph::WorkShare* share = &graph::single_process_share();
#ifdef UTEXGEN_WITH_MPI
  if (ranks != nullptr) share = &ranks->share();
#endif
  std::optional<tbb::global_control> thread_limit;
  if (options.threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, options.threads);

  // 1. Everything that can be wrong with the input is checked before any work.
  NodeRegistry nodes(options.plugin_dirs);
  graph::Diagnostics diagnostics;
  nodes.load_plugins(diagnostics);
  std::optional<graph::Pipeline> pipeline;
  std::string pipeline_origin;
  if (options.pipeline.empty()) {
    pipeline_origin = "<built-in utexgen.json>";
    pipeline = graph::load_pipeline_text(default_pipeline_json(), ".", nodes.registry(), nodes.plugins(),
                                         nodes::texturing_run_sources(), options.overrides, diagnostics);
  } else {
    pipeline_origin = options.pipeline;
    pipeline = load_pipeline_file(options.pipeline, nodes, options.overrides, diagnostics);
  }
  if (!pipeline) {
    std::cerr << diagnostics.format(pipeline_origin);
    std::cerr << "utexgen run: " << diagnostics.size() << " problem(s) in the pipeline; nothing was run\n";
    return 2;
  }
  for (const auto& note : pipeline->notes) std::cerr << pipeline_origin << ": " << note << "\n";

  auto scene = std::make_shared<scene::Scene>();
  try {
    *scene = scene::load_scene(options.scene);
  } catch (const scene::SceneError& e) {
    std::cerr << "utexgen run: " << e.what() << "\nnothing was run\n";
    return 2;
  }
  if (scene->tiles.empty()) {
    std::cerr << "utexgen run: scene '" << options.scene << "' has no tiles (its scene.json names no tiles.json, or "
              << "that lists none; `utexgen tile` cuts a mesh into tiles); nothing was run\n";
    return 2;
  }
  if (scene->views.empty()) {
    std::cerr << "utexgen run: scene '" << options.scene << "' has no photos (its camera model lists no images, or "
              << "none of them is usable); nothing was run\n";
    return 2;
  }
  std::vector<std::string> held_out;
  if (options.holdout_fold >= 0 && options.holdout_fold >= options.holdout) {
    std::cerr << "utexgen run: --holdout-fold " << options.holdout_fold << " must be below --holdout " << options.holdout
              << "\nnothing was run\n";
    return 2;
  }
  if (options.holdout > 0) {
    held_out = apply_holdout(*scene, options.holdout, options.holdout_fold);
    if (scene->views.empty()) {
      std::cerr << "utexgen run: --holdout " << options.holdout << " leaves none of the " << held_out.size()
                << " photos to texture with\nnothing was run\n";
      return 2;
    }
  }
  for (const auto& id : options.only_tiles)
    if (std::none_of(scene->tiles.begin(), scene->tiles.end(), [&](const scene::Tile& t) { return t.id == id; })) {
      std::cerr << "utexgen run: --tiles names '" << id << "', which is not a tile of " << options.scene << "\n";
      return 2;
    }

  const std::filesystem::path out = options.out;
  std::optional<OutputLock> lock;
  try {
    // 2. The output folder: locked for this run, cleared of what a killed run left behind; by rank
    //    0 alone, the other ranks wait for it.
    // 3. Broken meshes fail their tiles before the global stage, which reads every mesh; the other
    //    ranks then read the record of rank 0's check and load only what it did not.
    std::vector<graph::TileReport> broken;
    share->on_first_rank("<output folder>", [&] {
      lock.emplace(out);
      if (!lock->taken_over_from().empty())
        std::cerr << "utexgen run: took over the lock of a run that is no longer running (" << lock->taken_over_from() << ")\n";
      create_output_folders({out / "tiles", out / "global", out / "records"});
      const std::vector<std::filesystem::path> leftovers = remove_leftovers(out);
      if (!leftovers.empty())
        std::cerr << "utexgen run: removed " << leftovers.size() << " leftover(s) of an interrupted run (e.g. "
                  << leftovers.front().string() << ")\n";
      broken = check_tile_meshes(*scene, out / "global" / "mesh_check.json", /*write_record=*/true);
    });
    if (!lead) broken = check_tile_meshes(*scene, out / "global" / "mesh_check.json", /*write_record=*/false);

    std::vector<const scene::Tile*> tiles;
    for (const auto& tile : scene->tiles)
      if (options.only_tiles.empty() ||
          std::find(options.only_tiles.begin(), options.only_tiles.end(), tile.id) != options.only_tiles.end())
        tiles.push_back(&tile);
    std::erase_if(broken, [&](const graph::TileReport& r) {
      return !options.only_tiles.empty() &&
             std::find(options.only_tiles.begin(), options.only_tiles.end(), r.tile) == options.only_tiles.end();
    });

    std::map<std::string, const scene::Tile*> tile_by_id;
    for (const auto* t : tiles) tile_by_id[t->id] = t;

    // 4. The framework skips the tiles whose kept key matches their key now.
    const std::uint64_t scene_key = scene_inputs_key(*scene);
    TileFolderResults kept(out / "tiles");
    std::vector<std::string> tile_ids;
    for (const auto* tile : tiles) tile_ids.push_back(tile->id);
    const graph::TilePlan plan = graph::plan_tiles(
        *pipeline, tile_ids,
        [&](const std::string& id, core::Fnv1a64& key) { add_tile_source_fields(key, scene_key, *tile_by_id.at(id)); },
        kept, options.force);
    const std::vector<std::string>& to_run = plan.to_run;
    const std::vector<std::string>& skipped = plan.skipped;
    if (lead)
      for (const std::string& line : kept.damaged())
        std::cerr << "utexgen run: warning: " << line << "; the tile runs again\n";

    auto images = std::make_shared<scene::ImageStore>(scene::ImageStore::Options{options.cache_mib});
    nodes::SceneContext scene_context{scene, images, out / "global", out};

    std::unique_ptr<graph::ProgressSink> progress;
    const bool terminal = isatty(STDERR_FILENO) != 0;
    if (!lead) {
      // The display is rank 0's; it learns of this rank's tiles from their reports.
    } else if (options.progress == "json") {
      progress = graph::make_json_lines_progress(std::cout);
    } else if (options.progress == "bar" || (options.progress == "auto" && terminal)) {
      progress = graph::make_terminal_progress(std::cerr);
    }

    RunReportWriter writer(out, pipeline_origin, options.scene, *scene);
    writer.set_held_out(held_out);
    writer.set_skipped(skipped);
    writer.set_ranks(ranks != nullptr ? ranks->ranks() : 1);

    // Installed until the run record and the report are written: Ctrl-C stops the tiles, never
    // the writing of what they did.
    g_interrupted.store(false);
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);

    graph::ExecutorOptions exec_options;
    exec_options.cancel = &g_interrupted;
    exec_options.progress = progress.get();
    exec_options.max_tiles_in_flight = options.tiles_in_flight;
    exec_options.share = share;
#ifdef UTEXGEN_WITH_MPI
    std::optional<RunEndAfterMerge> merged_progress;
    if (ranks != nullptr && progress) exec_options.progress = &merged_progress.emplace(*progress);
#endif
    exec_options.run_after_tiles_nodes = lead;
    // Reports of the tiles other ranks ran, by tile id (rank 0 of a distributed run).
    std::mutex remote_mutex;
    std::map<std::string, graph::TileReport> remote_reports;
    exec_options.kept_results = {&kept, &plan.keys};
    exec_options.on_tile_done = [&](const graph::TileOutcome& outcome) {
#ifdef UTEXGEN_WITH_MPI
      if (ranks != nullptr && !lead) {
        ranks->send_to_first_rank({{"tile_report", graph::tile_report_to_json(outcome.report)}});
        return;
      }
      if (ranks != nullptr && outcome.report.status == graph::TileStatus::Failed && pipeline->on_error == graph::OnError::Stop)
        ranks->halt_tiles();
#endif
      writer.tile_finished(outcome);
    };
#ifdef UTEXGEN_WITH_MPI
    // The handler reads this scope's writer and reports: it goes with them.
    struct HandlerReset {
      Distributed* ranks;
      ~HandlerReset() {
        if (ranks != nullptr) ranks->set_message_handler({});
      }
    } handler_reset{lead ? ranks : nullptr};
    if (ranks != nullptr && lead)
      ranks->set_message_handler([&](int rank, const nlohmann::json& message) {
        graph::TileReport tile = graph::tile_report_from_json(message.at("tile_report"));
        if (tile.status == graph::TileStatus::Failed && pipeline->on_error == graph::OnError::Stop) ranks->halt_tiles();
        if (tile.status == graph::TileStatus::Failed && tile.error.find("(rank ") == std::string::npos)
          tile.error += " (rank " + std::to_string(rank) + ")";
        writer.tile_finished_elsewhere(tile);
        if (progress) progress->tile_finished(tile.tile, tile.status);
        std::lock_guard guard(remote_mutex);
        remote_reports[tile.tile] = std::move(tile);
      });
#endif

    graph::TileSource source;
    source.tile_ids = to_run;
#ifdef UTEXGEN_WITH_MPI
    // A distributed run: whether this rank reached the end of the tile phase with the others, and
    // what failed on some rank's run, if anything.
    bool tile_phase_over = false;
    std::string ranks_failure;
    if (ranks != nullptr) {
      source.next = [&, order = largest_first(to_run, tile_by_id)]() -> std::optional<std::size_t> {
        const auto k = ranks->next_tile(order.size());
        if (!k) return std::nullopt;
        return order.at(*k);
      };
      exec_options.after_tile_phase = [&] {
        ranks_failure = ranks->tiles_finished({});
        tile_phase_over = true;
      };
    }
#endif
    source.load = [&](const std::string& id) {
      const scene::Tile& tile = *tile_by_id.at(id);
      nodes::TileInput input;
      input.id = id;
      input.tile = &tile;
      input.mesh = std::make_shared<const scene::TriangleMesh>(scene->load_tile_mesh(tile));
      for (std::size_t v : scene->tile_views(tile)) input.views.push_back(static_cast<std::uint32_t>(v));
      input.output_dir = out / "tiles" / id;
      return std::map<std::string, graph::Packet>{{"tile", graph::Packet::make(std::move(input))}};
    };

    graph::RunReport report;
    // After-tiles nodes (the tileset) run even when every tile is unchanged: they keep their own
    // records of what is up to date.
    const bool after_tiles = std::any_of(pipeline->nodes.begin(), pipeline->nodes.end(),
                                         [](const graph::PipelineNode& n) { return n.scope() == graph::Scope::AfterTiles; });
    if (to_run.empty() && broken.empty() && !after_tiles) {
      std::cerr << "utexgen run: all " << skipped.size() << " tile(s) unchanged since the last run; nothing to do\n";
    } else if (!to_run.empty() || after_tiles) {
      graph::Executor executor(*pipeline);
      report = executor.run({{"scene", graph::Packet::make(scene_context)}}, source, exec_options);
    }
#ifdef UTEXGEN_WITH_MPI
    if (ranks != nullptr) {
      if (!tile_phase_over) {
        // The run ended before its tile phase (a global node failed, a cancel): the others must not
        // wait for this rank in a stage it will not reach.
        if (!report.failure.empty()) ranks->stop_everything(report.failure);
        ranks_failure = ranks->tiles_finished(report.failure);
      }
      if (report.failure.empty() && !ranks_failure.empty()) report.failure = ranks_failure;
      std::lock_guard guard(remote_mutex);
      for (graph::TileReport& tile : report.tiles) {
        auto it = remote_reports.find(tile.tile);
        if (it != remote_reports.end()) tile = std::move(it->second);
      }
      if (merged_progress) merged_progress->merged_run_finished(report);
    }
#endif
    if (!lead) {
      // Rank 0 records and reports the whole run; this rank's status is that of its own part.
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      if (report.cancelled || g_interrupted.load()) return 130;
      const bool own_part_ok = report.failure.empty() && report.count(graph::TileStatus::Failed) == 0 &&
                               report.count(graph::TileStatus::Cancelled) == 0;
      return own_part_ok ? 0 : 1;
    }
    for (graph::TileReport& r : broken) {
      // Their old results, if any, were made from another mesh.
      kept.drop_outdated(r.tile, std::nullopt);
      writer.tile_failed_before_start(r);
      report.tiles.push_back(std::move(r));
    }

    bool report_written = false;
    try {
      report_written = writer.finish(report, options.report);
    } catch (const std::exception&) {
      // The run's own failure comes first (a full disk fails the tileset, then run.json): it is
      // what the user has to act on, and run.json, which would have held it, is not there.
      std::cerr << report.summary();
      throw;
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    for (const auto& node : report.global_nodes)
      for (const auto& warning : node.warnings) std::cerr << "warning: " << node.node << ": " << warning << "\n";
    std::cerr << report.summary();
    if (!skipped.empty()) std::cerr << skipped.size() << " tile(s) skipped: unchanged since the last run\n";
    std::cerr << "results: " << (out / "tiles").string() << "\nrun record: " << (out / "run.json").string() << "\n";
    if (options.report && report_written) std::cerr << "report: " << (out / "report" / "index.html").string() << "\n";
    const UntexturedTiles untextured = untextured_tiles(report);
    for (const std::string& id : untextured.ids)
      std::cerr << "warning: tile " << id << ": no face got a photo (no camera of the tile sees it: check the poses, "
                << "their frame against the meshes', and the tile's camera list)\n";
    if (report.cancelled || g_interrupted.load()) return 130;
    if (!report_written) return 1;
    if (untextured.baked > 0 && untextured.ids.size() == untextured.baked) {
      std::cerr << "utexgen run: no face of the " << untextured.baked << " tile(s) baked got a photo\n";
      return 1;
    }
    return report.ok() ? 0 : 1;
  } catch (const OutputFolderError& e) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::cerr << "utexgen run: " << e.what() << "\nnothing was run\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    // A write of the run itself (run.json, a tile record, a key) failed: the full disk, a
    // read-only or vanished folder. std::filesystem errors name their paths.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::cerr << "utexgen run: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

// One process, or one rank of `mpirun -np N utexgen run ...`.
int run_command(const RunOptions& options) {
  if (!distributed::launched_with_several_ranks()) return run_pipeline(options, nullptr);
#ifdef UTEXGEN_WITH_MPI
  std::unique_ptr<distributed::MpiRun> ranks;
  try {
    ranks = distributed::MpiRun::start(&g_interrupted);
  } catch (const std::exception& e) {
    std::cerr << "utexgen run: " << e.what() << "\nnothing was run\n";
    return 2;
  }
  const int status = run_pipeline(options, ranks.get());
  // Status 2: this rank found a problem before its run began; the others may already wait in a
  // stage it will never reach.
  if (status == 2) ranks->stop_everything("rank " + std::to_string(ranks->rank()) + " could not start its run");
  return status;
#else
  std::cerr << "utexgen run: started as one of several MPI ranks, but this utexgen was built without MPI "
               "(install libopenmpi-dev and build again); nothing was run\n";
  return 2;
#endif
}

void add_run_command(CLI::App& app, CommandStatus& status) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Texture every tile of a scene with a pipeline");
  run->add_option("pipeline", options->pipeline, "Pipeline JSON file (default: the built-in utexgen.json)");
  run->add_option("--scene", options->scene,
                  "scene.json or its folder, a .nvm or Bundler .out file, or an OpenDroneMap project folder")
      ->required();
  run->add_option("--out", options->out, "Output folder")->required();
  run->add_option("--set", options->overrides, "Override a parameter: NODE.PARAM=VALUE (repeatable)");
  run->add_option("--threads", options->threads, "Worker threads (default: all cores)")->check(whole_number(1, 4096));
  run->add_option("--tiles-in-flight", options->tiles_in_flight, "Tiles processed at once (default: the pipeline's)")
      ->check(whole_number(1, 4096));
  run->add_option("--plugin-dir", options->plugin_dirs, "Folder of plugins to load (repeatable)");
  run->add_option("--tiles", options->only_tiles, "Only these tile ids (repeatable)");
  run->add_option("--holdout", options->holdout, "Leave out every K-th photo (sorted by name), for utexgen eval --holdout K")
      ->check(holdout_count());
  run->add_option("--holdout-fold", options->holdout_fold, "Leave out the photos at index F modulo K instead (0..K-1)")
      ->check(whole_number(0, 999));
  run->add_option("--cache-mib", options->cache_mib, "Image cache memory cap in MiB")->check(whole_number(16, 1 << 20));
  run->add_option("--progress", options->progress, "Progress display: auto, bar, json or none")
      ->check(CLI::IsMember({"auto", "bar", "json", "none"}));
  run->add_flag("--force", options->force, "Redo every tile, even unchanged ones");
  run->add_flag("!--no-report", options->report, "Do not write the HTML report");
  run->callback([options, &status] { status.exit_code = run_command(*options); });
}

}  // namespace utx::app
