#include "apps/utexgen/run_report_writer.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "report/run_folder_report.h"

namespace utx::app {
namespace {

constexpr const char* kTileRecord = "run_record.json";

void write_json_atomically(const std::filesystem::path& file, const nlohmann::json& j) {
  const auto temp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(temp, std::ios::trunc);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + temp.string());
  }
  std::filesystem::rename(temp, file);
}

nlohmann::json tile_json(const graph::TileReport& tile) {
  graph::RunReport single;
  single.tiles.push_back(tile);
  return single.to_json()["tiles"][0];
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

void RunReportWriter::tile_finished(const graph::TileOutcome& outcome) {
  const auto dir = out_ / "tiles" / outcome.report.tile;
  std::filesystem::create_directories(dir);
  write_json_atomically(dir / kTileRecord, tile_json(outcome.report));
}

void RunReportWriter::finish(const graph::RunReport& report, bool write_report) {
  nlohmann::json run = report.to_json();
  run["pipeline_file"] = pipeline_;
  run["scene"] = scene_path_;
  run["views"] = scene_.views.size();
  run["held_out_views"] = held_out_;
  run["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  run["peak_rss_mib"] = peak_rss_mib();
  // Skipped tiles keep the record of the run that made them, so run.json always covers every tile.
  for (const auto& id : skipped_) {
    std::ifstream in(out_ / "tiles" / id / kTileRecord);
    nlohmann::json previous = nlohmann::json::parse(in, nullptr, false);
    if (previous.is_discarded()) previous = {{"tile", id}};
    previous["status"] = "skipped";
    run["tiles"].push_back(previous);
  }
  write_json_atomically(out_ / "run.json", run);
  if (write_report) {
    try {
      report::write_run_folder_report(out_, scene_, {});
    } catch (const std::exception& e) {
      std::cerr << "utexgen run: the report could not be written: " << e.what() << "\n";
    }
  }
}

}  // namespace utx::app
