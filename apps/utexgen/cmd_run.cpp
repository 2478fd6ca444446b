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
#include "distributed/run_ranks.h"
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

// What a run is given, every part of it checked before any work.
struct RunInputs {
  graph::Pipeline pipeline;
  std::string pipeline_origin;
  std::shared_ptr<scene::Scene> scene;
  std::vector<std::string> held_out;
};

std::optional<RunInputs> pipeline_or_problems(const RunOptions& options, NodeRegistry& nodes) {
  graph::Diagnostics diagnostics;
  nodes.load_plugins(diagnostics);
  std::optional<graph::Pipeline> pipeline;
  RunInputs inputs;
  if (options.pipeline.empty()) {
    inputs.pipeline_origin = "<built-in utexgen.json>";
    pipeline = graph::load_pipeline_text(default_pipeline_json(), ".", nodes.registry(), nodes.plugins(),
                                         nodes::texturing_run_sources(), options.overrides, diagnostics);
  } else {
    inputs.pipeline_origin = options.pipeline;
    pipeline = load_pipeline_file(options.pipeline, nodes, options.overrides, diagnostics);
  }
  if (!pipeline) {
    std::cerr << diagnostics.format(inputs.pipeline_origin);
    std::cerr << "utexgen run: " << diagnostics.size() << " problem(s) in the pipeline; nothing was run\n";
    return std::nullopt;
  }
  for (const auto& note : pipeline->notes) std::cerr << inputs.pipeline_origin << ": " << note << "\n";
  inputs.pipeline = std::move(*pipeline);
  return inputs;
}

// The scene, less the held-out photos; false (after saying why) when it cannot be run.
bool load_run_scene(const RunOptions& options, RunInputs& inputs) {
  auto scene = std::make_shared<scene::Scene>();
  try {
    *scene = scene::load_scene(options.scene);
  } catch (const scene::SceneError& e) {
    std::cerr << "utexgen run: " << e.what() << "\nnothing was run\n";
    return false;
  }
  if (scene->tiles.empty()) {
    std::cerr << "utexgen run: scene '" << options.scene << "' has no tiles (its scene.json names no tiles.json, or "
              << "that lists none; `utexgen tile` cuts a mesh into tiles); nothing was run\n";
    return false;
  }
  if (scene->views.empty()) {
    std::cerr << "utexgen run: scene '" << options.scene << "' has no photos (its camera model lists no images, or "
              << "none of them is usable); nothing was run\n";
    return false;
  }
  if (options.holdout_fold >= 0 && options.holdout_fold >= options.holdout) {
    std::cerr << "utexgen run: --holdout-fold " << options.holdout_fold << " must be below --holdout " << options.holdout
              << "\nnothing was run\n";
    return false;
  }
  if (options.holdout > 0) {
    inputs.held_out = apply_holdout(*scene, options.holdout, options.holdout_fold);
    if (scene->views.empty()) {
      std::cerr << "utexgen run: --holdout " << options.holdout << " leaves none of the " << inputs.held_out.size()
                << " photos to texture with\nnothing was run\n";
      return false;
    }
  }
  for (const auto& id : options.only_tiles)
    if (std::none_of(scene->tiles.begin(), scene->tiles.end(), [&](const scene::Tile& t) { return t.id == id; })) {
      std::cerr << "utexgen run: --tiles names '" << id << "', which is not a tile of " << options.scene << "\n";
      return false;
    }
  inputs.scene = std::move(scene);
  return true;
}

// The output folder, locked for this run and cleared of what a killed run left behind, by rank 0
// alone while the other ranks wait; then the tiles whose meshes are broken, which fail before the
// global stage reads every mesh (the other ranks read the record of rank 0's check).
std::vector<graph::TileReport> prepare_output(const std::filesystem::path& out, scene::Scene& scene,
                                              distributed::RunRanks& ranks, std::optional<OutputLock>& lock) {
  std::vector<graph::TileReport> broken;
  ranks.share().on_first_rank("<output folder>", [&] {
    lock.emplace(out);
    if (!lock->taken_over_from().empty())
      std::cerr << "utexgen run: took over the lock of a run that is no longer running (" << lock->taken_over_from() << ")\n";
    create_output_folders({out / "tiles", out / "global", out / "records"});
    const std::vector<std::filesystem::path> leftovers = remove_leftovers(out);
    if (!leftovers.empty())
      std::cerr << "utexgen run: removed " << leftovers.size() << " leftover(s) of an interrupted run (e.g. "
                << leftovers.front().string() << ")\n";
    broken = check_tile_meshes(scene, out / "global" / "mesh_check.json", /*write_record=*/true);
  });
  if (!ranks.lead()) broken = check_tile_meshes(scene, out / "global" / "mesh_check.json", /*write_record=*/false);
  return broken;
}

// The tiles this run is about (--tiles, or all), by id; a broken tile outside them is not reported.
struct SelectedTiles {
  std::vector<std::string> ids;
  std::map<std::string, const scene::Tile*> by_id;
};
SelectedTiles select_tiles(const RunOptions& options, const scene::Scene& scene,
                           std::vector<graph::TileReport>& broken) {
  const auto selected = [&](const std::string& id) {
    return options.only_tiles.empty() ||
           std::find(options.only_tiles.begin(), options.only_tiles.end(), id) != options.only_tiles.end();
  };
  SelectedTiles tiles;
  for (const auto& tile : scene.tiles)
    if (selected(tile.id)) {
      tiles.ids.push_back(tile.id);
      tiles.by_id[tile.id] = &tile;
    }
  std::erase_if(broken, [&](const graph::TileReport& r) { return !selected(r.tile); });
  return tiles;
}

std::unique_ptr<graph::ProgressSink> make_progress(const std::string& kind, bool lead) {
  // The display is rank 0's; it learns of the other ranks' tiles from their reports.
  if (!lead) return nullptr;
  if (kind == "json") return graph::make_json_lines_progress(std::cout);
  if (kind == "bar" || (kind == "auto" && isatty(STDERR_FILENO) != 0)) return graph::make_terminal_progress(std::cerr);
  return nullptr;
}

graph::TileSource tile_source(const std::vector<std::string>& to_run, const SelectedTiles& tiles,
                              std::shared_ptr<const scene::Scene> scene, const std::filesystem::path& out) {
  graph::TileSource source;
  source.tile_ids = to_run;
  source.load = [&tiles, scene, out](const std::string& id) {
    const scene::Tile& tile = *tiles.by_id.at(id);
    nodes::TileInput input;
    input.id = id;
    input.tile = &tile;
    input.mesh = std::make_shared<const scene::TriangleMesh>(scene->load_tile_mesh(tile));
    for (std::size_t v : scene->tile_views(tile)) input.views.push_back(static_cast<std::uint32_t>(v));
    input.output_dir = out / "tiles" / id;
    return std::map<std::string, graph::Packet>{{"tile", graph::Packet::make(std::move(input))}};
  };
  return source;
}

// Ctrl-C and SIGTERM raise g_interrupted while installed: they stop the tiles, never the writing
// of what the tiles did.
class InterruptHandlers {
 public:
  InterruptHandlers() {
    g_interrupted.store(false);
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptHandlers() { restore(); }
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;
  void restore() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
};

// The tile phase: the global nodes, the tiles whose kept results are out of date (the framework
// skips the others), the after-tiles nodes; every rank's tiles merged into rank 0's report.
graph::RunReport run_tiles(const RunOptions& options, const RunInputs& inputs, const SelectedTiles& tiles,
                           bool any_broken, TileFolderResults& kept, RunReportWriter& writer,
                           distributed::RunRanks& ranks) {
  const std::filesystem::path out = options.out;
  const std::uint64_t scene_key = scene_inputs_key(*inputs.scene);
  const graph::TilePlan plan = graph::plan_tiles(
      inputs.pipeline, tiles.ids,
      [&](const std::string& id, core::Fnv1a64& key) { add_tile_source_fields(key, scene_key, *tiles.by_id.at(id)); },
      kept, options.force);
  if (ranks.lead())
    for (const std::string& line : kept.damaged()) std::cerr << "utexgen run: warning: " << line << "; the tile runs again\n";
  writer.set_skipped(plan.skipped);

  const auto images = std::make_shared<scene::ImageStore>(scene::ImageStore::Options{options.cache_mib});
  const nodes::SceneContext scene_context{inputs.scene, images, out / "global", out};
  const std::unique_ptr<graph::ProgressSink> progress = make_progress(options.progress, ranks.lead());
  graph::ExecutorOptions exec_options;
  exec_options.cancel = &g_interrupted;
  exec_options.progress = progress.get();
  exec_options.max_tiles_in_flight = options.tiles_in_flight;
  exec_options.run_after_tiles_nodes = ranks.lead();
  exec_options.kept_results = {&kept, &plan.keys};
  graph::TileSource source = tile_source(plan.to_run, tiles, inputs.scene, out);
  distributed::RunRanks::TilePhase phase = ranks.wire_tile_phase(
      exec_options, source, largest_first(plan.to_run, tiles.by_id), inputs.pipeline.on_error == graph::OnError::Stop,
      {[&](const graph::TileOutcome& outcome) { writer.tile_finished(outcome); },
       [&writer](const graph::TileReport& tile) { writer.tile_finished_elsewhere(tile); }});

  graph::RunReport report;
  // After-tiles nodes (the tileset) run even when every tile is unchanged: they keep their own
  // records of what is up to date.
  const bool after_tiles = std::any_of(inputs.pipeline.nodes.begin(), inputs.pipeline.nodes.end(),
                                       [](const graph::PipelineNode& n) { return n.scope() == graph::Scope::AfterTiles; });
  if (plan.to_run.empty() && !any_broken && !after_tiles) {
    std::cerr << "utexgen run: all " << plan.skipped.size() << " tile(s) unchanged since the last run; nothing to do\n";
  } else if (!plan.to_run.empty() || after_tiles) {
    graph::Executor executor(inputs.pipeline);
    report = executor.run({{"scene", graph::Packet::make(scene_context)}}, source, exec_options);
  }
  phase.finish(report);
  return report;
}

// Rank 0's end of the run: the record and the report, what to look at, and the exit status.
int finish_run(const RunOptions& options, graph::RunReport& report, std::vector<graph::TileReport>& broken,
               TileFolderResults& kept, RunReportWriter& writer, InterruptHandlers& interrupts) {
  const std::filesystem::path out = options.out;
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
  interrupts.restore();
  for (const auto& node : report.global_nodes)
    for (const auto& warning : node.warnings) std::cerr << "warning: " << node.node << ": " << warning << "\n";
  std::cerr << report.summary();
  if (!writer.skipped().empty()) std::cerr << writer.skipped().size() << " tile(s) skipped: unchanged since the last run\n";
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
}

// A rank other than 0: rank 0 records and reports the whole run; this rank's status is its part's.
int own_part_status(const graph::RunReport& report) {
  if (report.cancelled || g_interrupted.load()) return 130;
  const bool ok = report.failure.empty() && report.count(graph::TileStatus::Failed) == 0 &&
                  report.count(graph::TileStatus::Cancelled) == 0;
  return ok ? 0 : 1;
}

int run_pipeline(const RunOptions& options, distributed::RunRanks& ranks) {
  std::optional<tbb::global_control> thread_limit;
  if (options.threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, options.threads);
  NodeRegistry nodes(options.plugin_dirs);
  std::optional<RunInputs> inputs = pipeline_or_problems(options, nodes);
  if (!inputs || !load_run_scene(options, *inputs)) return 2;

  const std::filesystem::path out = options.out;
  std::optional<OutputLock> lock;
  try {
    std::vector<graph::TileReport> broken = prepare_output(out, *inputs->scene, ranks, lock);
    const SelectedTiles tiles = select_tiles(options, *inputs->scene, broken);
    TileFolderResults kept(out / "tiles");
    RunReportWriter writer(out, inputs->pipeline_origin, options.scene, *inputs->scene);
    writer.set_held_out(inputs->held_out);
    writer.set_ranks(ranks.count());
    InterruptHandlers interrupts;
    graph::RunReport report = run_tiles(options, *inputs, tiles, !broken.empty(), kept, writer, ranks);
    if (!ranks.lead()) return own_part_status(report);
    return finish_run(options, report, broken, kept, writer, interrupts);
  } catch (const OutputFolderError& e) {
    std::cerr << "utexgen run: " << e.what() << "\nnothing was run\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    // A write of the run itself (run.json, a tile record, a key) failed: the full disk, a
    // read-only or vanished folder. std::filesystem errors name their paths.
    std::cerr << "utexgen run: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

// One process, or one rank of `mpirun -np N utexgen run ...`.
int run_command(const RunOptions& options) {
  if (!distributed::launched_with_several_ranks()) {
    distributed::RunRanks one_process;
    return run_pipeline(options, one_process);
  }
  std::unique_ptr<distributed::RunRanks> ranks;
  try {
    ranks = distributed::RunRanks::start_mpi(&g_interrupted);
  } catch (const std::exception& e) {
    std::cerr << "utexgen run: " << e.what() << "; nothing was run\n";
    return 2;
  }
  const int status = run_pipeline(options, *ranks);
  // Status 2: this rank found a problem before its run began; the others may already wait in a
  // stage it will never reach.
  if (status == 2) ranks->could_not_start();
  return status;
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
