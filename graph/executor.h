#pragma once
// Runs a validated Pipeline on tbb::flow::graph.
//
//   1. Every node instance is created once from its parameters (descriptor.create).
//   2. Global nodes run once, in dependency order; their outputs are shared read-only with tiles.
//   3. Tiles stream through the graph: tile source (input_node) -> limiter_node (at most
//      max_tiles_in_flight tiles between entering and finishing) -> one function_node per per-tile
//      node (its declared concurrency) -> key-matching joins on the tile where a node has several
//      per-tile predecessors -> a completion node that reports the tile and frees a limiter slot.
//   4. After-tiles nodes run once, in dependency order, when every tile has finished (also when
//      some failed; not after a cancel or an "on_error": "stop" stop). With no tiles at all, only
//      the global nodes they depend on run.
//
// A node that throws fails its tile only: that tile's downstream nodes are skipped, the other
// tiles go on; with "on_error": "stop" no new tile starts after the first failure. When the
// cancel flag rises no new tile starts and running nodes see NodeContext::cancelled(); a node
// that throws Cancelled (check_cancelled) marks its tile cancelled, not failed.
//
// Typical use (apps/utexgen/cmd_run.cpp):
//   Executor executor(pipeline);                      // throws ValidationError if unusable
//   ExecutorOptions options;
//   options.cancel = &sigint_flag;
//   options.progress = sink.get();
//   options.on_tile_done = [&](const TileOutcome& t) { write_manifest(t.report); };
//   RunReport report = executor.run({{"scene", scene_packet}},
//                                   TileSource{ids, [&](const std::string& id) {
//                                     return std::map<std::string, Packet>{{"tile", load_tile(id)}};
//                                   }}, options);
//   return report.ok() ? 0 : 1;

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph/pipeline.h"
#include "graph/progress.h"
#include "graph/run_report.h"
#include "graph/tile_results.h"
#include "graph/work_share.h"

namespace utx::graph {

// The tiles of a run. `load` is called when a tile enters the graph (so at most
// max_tiles_in_flight tiles are loaded at once), possibly from several threads at once, and returns
// the packets of the per-tile run sources ({"tile": ...}). If it throws, the tile fails with node
// "<tile source>".
struct TileSource {
  std::vector<std::string> tile_ids;
  std::function<std::map<std::string, Packet>(const std::string& tile_id)> load;
  // Which tile comes next, as an index into tile_ids, asked each time the graph has room for one
  // more tile (so a process never holds a tile it cannot start); nullopt when there is none left.
  // Empty: every tile, in order. A distributed run hands tiles out through it (docs/distributed.md).
  std::function<std::optional<std::size_t>()> next;
};

inline constexpr const char* kTileSourceNode = "<tile source>";

// Handed to on_tile_done when a tile finished (done, failed or cancelled).
struct TileOutcome {
  const TileReport& report;
  std::size_t index;  // position in TileSource::tile_ids
  // Outputs no per-tile node consumes, as "node.port" (what the tile produced, e.g. "bake.result"),
  // plus the tile's per-tile source packets by source name ("tile"). Consumed intermediate
  // packets were released on the way and are not here.
  const std::map<std::string, Packet>& outputs;
};

struct ExecutorOptions {
  int max_tiles_in_flight = 0;                 // 0: the pipeline's value
  const std::atomic<bool>* cancel = nullptr;   // raised by e.g. a SIGINT handler
  ProgressSink* progress = nullptr;
  // Called once per finished tile, never twice at the same time (calls are serialised), from
  // whichever thread finished the tile. An exception it throws fails that tile's report entry
  // (after the node's error, if a node had failed the tile already).
  std::function<void(const TileOutcome&)> on_tile_done;
  // How the ranks of a distributed run share the global nodes' work; null: one process.
  WorkShare* share = nullptr;
  // Called once the tile phase is over here, before the after-tiles nodes: a distributed run
  // waits there for the tiles of the other ranks.
  std::function<void()> after_tile_phase;
  // False on the ranks of a distributed run that do not write the run's shared products.
  bool run_after_tiles_nodes = true;
  // Where finished tiles are recorded (graph/tile_results.h): before on_tile_done, a done tile's
  // key is stored and a tile that did not finish has its outdated results dropped. A failure
  // there fails the tile's report entry like one of on_tile_done. Unset: nothing is recorded.
  KeptResults kept_results;
};

class Executor {
 public:
  // Keeps a reference to `pipeline` (and through it to the registry's descriptors).
  explicit Executor(const Pipeline& pipeline);

  // `global_sources` holds a packet for every global run source the pipeline uses.
  // Never throws for a node's failure: everything that went wrong is in the report.
  RunReport run(const std::map<std::string, Packet>& global_sources, const TileSource& tiles,
                const ExecutorOptions& options = {});

  // Outputs of the global nodes of the last run() ("node.port"), e.g. for the caller to persist.
  const std::map<std::string, Packet>& global_outputs() const { return global_outputs_; }

 private:
  const Pipeline& pipeline_;
  std::map<std::string, Packet> global_outputs_;
};

}  // namespace utx::graph
