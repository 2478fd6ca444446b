#pragma once
// Everything a run leaves besides the tiles: OUT/run.json (per-node and per-tile timings, counts,
// failures), one record per tile in OUT/records/ and the HTML report in OUT/report/.

#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/executor.h"
#include "graph/run_report.h"
#include "scene/scene.h"

namespace utx::app {

class RunReportWriter {
 public:
  RunReportWriter(std::filesystem::path out, std::string pipeline, std::string scene_path, const scene::Scene& scene);

  void set_held_out(std::vector<std::string> views) { held_out_ = std::move(views); }
  void set_skipped(std::vector<std::string> tiles) { skipped_ = std::move(tiles); }
  const std::vector<std::string>& skipped() const { return skipped_; }
  void set_ranks(int ranks) { ranks_ = ranks; }
  // Called as each tile finishes: writes its record, OUT/records/<id>.json (outside OUT/tiles, so
  // a failed or cancelled tile leaves nothing there that could be taken for a result).
  void tile_finished(const graph::TileOutcome& outcome);
  // The record of a tile that failed before it entered the graph (its mesh did not load), or that
  // another rank of a distributed run finished.
  void tile_failed_before_start(const graph::TileReport& tile);
  void tile_finished_elsewhere(const graph::TileReport& tile) { tile_failed_before_start(tile); }
  // Writes run.json (throws core::FileWriteError naming the file and the cause) and, when asked,
  // the report; false when the report could not be written (the reason is printed).
  bool finish(const graph::RunReport& report, bool write_report);

 private:
  std::filesystem::path record_file(const std::string& tile) const;

  std::filesystem::path out_;
  std::string pipeline_;
  std::string scene_path_;
  const scene::Scene& scene_;
  std::vector<std::string> held_out_;
  std::vector<std::string> skipped_;
  int ranks_ = 1;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

// Peak resident set size of this process (VmHWM), MiB; 0 when unknown.
double peak_rss_mib();

}  // namespace utx::app
