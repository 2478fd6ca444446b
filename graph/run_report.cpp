#include "graph/run_report.h"

#include <algorithm>
#include <sstream>

namespace utx::graph {

const char* to_string(NodeRunStatus status) {
  switch (status) {
    case NodeRunStatus::Ok: return "ok";
    case NodeRunStatus::Failed: return "failed";
    case NodeRunStatus::Cancelled: return "cancelled";
    case NodeRunStatus::Skipped: return "skipped";
  }
  return "?";
}

const char* to_string(TileStatus status) {
  switch (status) {
    case TileStatus::Done: return "done";
    case TileStatus::Failed: return "failed";
    case TileStatus::Cancelled: return "cancelled";
    case TileStatus::NotRun: return "not_run";
  }
  return "?";
}

std::size_t RunReport::count(TileStatus status) const {
  return static_cast<std::size_t>(
      std::count_if(tiles.begin(), tiles.end(), [&](const TileReport& t) { return t.status == status; }));
}

bool RunReport::ok() const {
  return failure.empty() && !cancelled && !stopped_on_error && count(TileStatus::Done) == tiles.size();
}

namespace {

nlohmann::json node_json(const NodeRun& run) {
  nlohmann::json j = {{"node", run.node}, {"status", to_string(run.status)}, {"seconds", run.seconds},
                      {"stats", run.stats}, {"warnings", run.warnings}};
  if (!run.error.empty()) j["error"] = run.error;
  return j;
}

}  // namespace

nlohmann::json RunReport::to_json() const {
  nlohmann::json j;
  j["pipeline"] = pipeline;
  j["ok"] = ok();
  j["seconds"] = seconds;
  j["cancelled"] = cancelled;
  j["stopped_on_error"] = stopped_on_error;
  if (!failure.empty()) j["failure"] = failure;
  j["global_nodes"] = nlohmann::json::array();
  for (const auto& n : global_nodes) j["global_nodes"].push_back(node_json(n));
  j["tiles"] = nlohmann::json::array();
  for (const auto& t : tiles) {
    nlohmann::json tj = {{"tile", t.tile}, {"status", to_string(t.status)}, {"seconds", t.seconds}};
    if (t.status == TileStatus::Failed) {
      tj["failed_node"] = t.failed_node;
      tj["error"] = t.error;
    }
    tj["nodes"] = nlohmann::json::array();
    for (const auto& n : t.nodes) tj["nodes"].push_back(node_json(n));
    j["tiles"].push_back(std::move(tj));
  }
  return j;
}

std::string RunReport::summary() const {
  std::ostringstream out;
  out << "tiles: " << count(TileStatus::Done) << " done, " << count(TileStatus::Failed) << " failed, "
      << count(TileStatus::Cancelled) << " cancelled, " << count(TileStatus::NotRun) << " not run (of "
      << tiles.size() << ")";
  if (cancelled) out << "; run cancelled";
  if (stopped_on_error) out << "; stopped at the first failure (on_error: stop)";
  out << "\n";
  if (!failure.empty()) out << "run failed: " << failure << "\n";
  for (const auto& t : tiles)
    if (t.status == TileStatus::Failed) out << "tile " << t.tile << " failed in node " << t.failed_node << ": " << t.error << "\n";
  std::string not_run;
  for (const auto& t : tiles)
    if (t.status == TileStatus::NotRun || t.status == TileStatus::Cancelled) not_run += " " + t.tile;
  if (!not_run.empty() && (cancelled || stopped_on_error || !failure.empty()))
    out << "did not run to completion:" << not_run << "\n";
  return out.str();
}

}  // namespace utx::graph
