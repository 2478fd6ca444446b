#pragma once
// The run report: one self-contained HTML page (pictures as PNG files beside it) that a person would
// rather look at than read the logs: tile layout, per-tile patch and adjustment maps, textured views
// of the tile borders before/after, and where the time went.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "scene/mesh.h"

namespace utx::report {

struct TileSummary {
  std::string id;
  std::string status;  // "done", "skipped" (unchanged since the last run), "failed"
  std::string error;   // failed tiles: node and cause
  scene::Box3 box;
  std::map<std::string, double> numbers;       // faces, patches, untextured faces, atlas fill, ...
  std::map<std::string, double> node_seconds;  // per node instance
  // Pictures relative to the report folder; empty when not drawn.
  std::string patch_map;
  std::string adjustment_map;
  std::string textured;
};

struct BorderView {
  std::string title;   // e.g. "border 0_0 | 1_0"
  std::string before;  // picture of the baseline (or unadjusted) result
  std::string after;   // picture of this run
};

struct RunSummary {
  std::string pipeline;
  std::string scene;
  double wall_seconds = 0;
  double peak_rss_mib = 0;
  std::map<std::string, double> global_node_seconds;
  std::vector<TileSummary> tiles;
  std::vector<Eigen::Vector3d> camera_centres;
  std::vector<BorderView> borders;
  std::string before_label = "baseline";
  nlohmann::json evaluation;  // utexgen eval's numbers, when available
};

// Writes `dir/index.html` atomically.
void write_html_report(const RunSummary& run, const std::filesystem::path& dir);

}  // namespace utx::report
