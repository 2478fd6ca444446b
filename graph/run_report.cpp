#include "graph/run_report.h"

#include <algorithm>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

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

template <class Status>
Status status_from_string(const std::string& text, std::initializer_list<Status> all, const char* what) {
  for (Status s : all)
    if (text == to_string(s)) return s;
  std::string message = "unknown ";
  message.append(what).append(" status '").append(text).append("'");
  throw std::invalid_argument(message);
}

NodeRun node_from_json(const nlohmann::json& j) {
  NodeRun run;
  run.node = j.at("node").get<std::string>();
  run.status = status_from_string(j.at("status").get<std::string>(),
                                  {NodeRunStatus::Ok, NodeRunStatus::Failed, NodeRunStatus::Cancelled, NodeRunStatus::Skipped},
                                  "node");
  run.seconds = j.at("seconds").get<double>();
  run.stats = j.at("stats").get<std::map<std::string, double>>();
  run.warnings = j.at("warnings").get<std::vector<std::string>>();
  run.error = j.value("error", std::string());
  return run;
}

}  // namespace

nlohmann::json tile_report_to_json(const TileReport& t) {
  nlohmann::json tj = {{"tile", t.tile}, {"status", to_string(t.status)}, {"seconds", t.seconds}, {"rank", t.rank}};
  if (t.status == TileStatus::Failed) {
    tj["failed_node"] = t.failed_node;
    tj["error"] = t.error;
  }
  tj["nodes"] = nlohmann::json::array();
  for (const auto& n : t.nodes) tj["nodes"].push_back(node_json(n));
  return tj;
}

TileReport tile_report_from_json(const nlohmann::json& j) {
  try {
    TileReport t;
    t.tile = j.at("tile").get<std::string>();
    t.status = status_from_string(j.at("status").get<std::string>(),
                                  {TileStatus::Done, TileStatus::Failed, TileStatus::Cancelled, TileStatus::NotRun}, "tile");
    t.seconds = j.at("seconds").get<double>();
    t.rank = j.value("rank", 0);
    t.failed_node = j.value("failed_node", std::string());
    t.error = j.value("error", std::string());
    for (const auto& n : j.at("nodes")) t.nodes.push_back(node_from_json(n));
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a tile report: ") + e.what());
  }
}

nlohmann::json RunReport::to_json() const {
  nlohmann::json j;
  j["pipeline"] = pipeline;
  j["ok"] = ok();
  j["seconds"] = seconds;
  j["cancelled"] = cancelled;
  j["stopped_on_error"] = stopped_on_error;
  if (!failure.empty()) j["failure"] = failure;
  if (tile_phase.wall_seconds > 0)
    j["tile_phase"] = {{"wall_seconds", tile_phase.wall_seconds},
                       {"cpu_seconds", tile_phase.cpu_seconds},
                       {"threads", tile_phase.threads},
                       {"busy_fraction", tile_phase.busy_fraction()}};
  j["global_nodes"] = nlohmann::json::array();
  for (const auto& n : global_nodes) j["global_nodes"].push_back(node_json(n));
  j["tiles"] = nlohmann::json::array();
  for (const auto& t : tiles) j["tiles"].push_back(tile_report_to_json(t));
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
