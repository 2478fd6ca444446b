#pragma once
// What a run did: per node and tile, its status, wall time, statistics and warnings. Tiles are
// listed in the order they were given, whatever order they finished in.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace utx::graph {

enum class NodeRunStatus { Ok, Failed, Cancelled, Skipped };
enum class TileStatus { Done, Failed, Cancelled, NotRun };

const char* to_string(NodeRunStatus status);
const char* to_string(TileStatus status);

struct NodeRun {
  std::string node;
  NodeRunStatus status = NodeRunStatus::Skipped;
  double seconds = 0;
  std::map<std::string, double> stats;
  std::vector<std::string> warnings;
  std::string error;  // Failed only
};

struct TileReport {
  std::string tile;
  TileStatus status = TileStatus::NotRun;
  std::string failed_node;  // Failed: the node that threw ("<tile source>" when loading failed)
  std::string error;        // Failed: the cause
  double seconds = 0;       // from entering the graph to the last node
  int rank = 0;             // the process of a distributed run that ran it (docs/distributed.md)
  std::vector<NodeRun> nodes;  // the per-tile nodes in pipeline order; empty when NotRun
};

// One tile's entry of run.json, and back (a distributed run sends its tiles' reports to rank 0 so).
// from_json throws std::invalid_argument naming what is missing or unknown.
nlohmann::json tile_report_to_json(const TileReport& tile);
TileReport tile_report_from_json(const nlohmann::json& j);

// How busy the process kept the cores while its tiles ran: CPU time of all its threads over the
// phase's wall time and worker threads. What idles a core there (a last long tile, a node that
// runs one tile at a time, waits on I/O) shows as a busy fraction below 1.
struct TilePhaseLoad {
  double wall_seconds = 0;
  double cpu_seconds = 0;
  int threads = 0;
  double busy_fraction() const { return wall_seconds > 0 && threads > 0 ? cpu_seconds / (wall_seconds * threads) : 0.0; }
};

struct RunReport {
  std::string pipeline;
  std::vector<NodeRun> global_nodes;  // global nodes, then after-tiles nodes, in the order they ran
  std::vector<TileReport> tiles;
  std::string failure;           // a run-level failure (node creation, a global node)
  bool cancelled = false;        // the cancel flag was raised
  bool stopped_on_error = false; // "on_error": "stop" ended the run early
  double seconds = 0;
  TilePhaseLoad tile_phase;      // zero when no tile ran in this process

  std::size_t count(TileStatus status) const;
  // True when every tile is Done and nothing failed or was cancelled.
  bool ok() const;
  nlohmann::json to_json() const;
  // Human-readable: counts, then one line per failed tile and per tile that did not run.
  std::string summary() const;
};

}  // namespace utx::graph
