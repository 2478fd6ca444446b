#pragma once
// One sink for everything a run reports while it goes: tiles and nodes starting and finishing,
// and the fraction events of long nodes. Implementations are thread-safe and throttle what they
// print; start/finish events are never dropped by the JSON sink.

#include <chrono>
#include <iosfwd>
#include <memory>
#include <string>

#include "graph/node.h"
#include "graph/run_report.h"

namespace utx::graph {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void run_started(const std::string& pipeline, std::size_t total_tiles) = 0;
  virtual void node_started(const std::string& node, const std::string& tile) = 0;  // tile empty: global
  virtual void node_finished(const std::string& node, const std::string& tile, NodeRunStatus status) = 0;
  virtual void progress(const ProgressEvent& event) = 0;
  virtual void tile_finished(const std::string& tile, TileStatus status) = 0;
  virtual void run_finished(const RunReport& report) = 0;
};

// One updating line on `terminal` (stderr): tiles done/total, failures, running nodes with their
// fraction. Redrawn at most once per `min_interval`.
std::unique_ptr<ProgressSink> make_terminal_progress(std::ostream& terminal,
                                                     std::chrono::milliseconds min_interval = std::chrono::milliseconds(100));

// One JSON object per line: {"event": "node_started"|"node_finished"|"progress"|"tile_finished"|
// "run_started"|"run_finished", "node", "tile", "fraction", "status", ...}. Progress events of one
// (node, tile) are written at most once per `min_interval`, except the first and fraction 1.
std::unique_ptr<ProgressSink> make_json_lines_progress(std::ostream& out,
                                                       std::chrono::milliseconds min_interval = std::chrono::milliseconds(200));

}  // namespace utx::graph
