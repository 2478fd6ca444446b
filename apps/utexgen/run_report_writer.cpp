#include "apps/utexgen/run_report_writer.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "core/atomic_file.h"
#include "report/run_folder_report.h"

namespace utx::app {
namespace {

void write_json_atomically(const std::filesystem::path& file, const nlohmann::json& j) {
  core::write_file_atomically(file, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace

double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      double kib = 0;
      fields >> kib;
      return kib / 1024.0;
    }
  return 0;
}

RunReportWriter::RunReportWriter(std::filesystem::path out, std::string pipeline, std::string scene_path,
                                 const scene::Scene& scene)
    : out_(std::move(out)), pipeline_(std::move(pipeline)), scene_path_(std::move(scene_path)), scene_(scene) {}

std::filesystem::path RunReportWriter::record_file(const std::string& tile) const {
  return out_ / "records" / (tile + ".json");
}

void RunReportWriter::tile_finished(const graph::TileOutcome& outcome) { tile_failed_before_start(outcome.report); }

void RunReportWriter::tile_failed_before_start(const graph::TileReport& tile) {
  write_json_atomically(record_file(tile.tile), graph::tile_report_to_json(tile));
}

bool RunReportWriter::finish(const graph::RunReport& report, bool write_report) {
  nlohmann::json run = report.to_json();
  run["pipeline_file"] = pipeline_;
  run["scene"] = scene_path_;
  run["views"] = scene_.views.size();
  // Everything was computed in the local frame: the user's coordinates minus this (docs/scene-format.md).
  run["local_origin"] = {scene_.origin.x(), scene_.origin.y(), scene_.origin.z()};
  run["held_out_views"] = held_out_;
  run["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  run["peak_rss_mib"] = peak_rss_mib();  // of this process (rank 0 of a distributed run)
  run["ranks"] = ranks_;
  // Skipped tiles keep the record of the run that made them, so run.json always covers every tile.
  for (const auto& id : skipped_) {
    std::ifstream in(record_file(id));
    nlohmann::json previous = nlohmann::json::parse(in, nullptr, false);
    if (previous.is_discarded()) previous = {{"tile", id}};
    previous["status"] = "skipped";
    run["tiles"].push_back(previous);
  }
  write_json_atomically(out_ / "run.json", run);
  if (!write_report) return true;
  try {
    report::write_run_folder_report(out_, scene_, {});
  } catch (const std::exception& e) {
    std::cerr << "utexgen run: the report could not be written: " << e.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace utx::app
