// `utexgen report --run OUT [--baseline OUT2]`: (re)draws the HTML report of a finished run, with
// another run of the same scene beside it at the tile borders.

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "report/run_folder_report.h"
#include "scene/scene.h"

namespace utx::app {

void add_report_command(CLI::App& app, CommandStatus& status) {
  struct Options {
    std::string run, scene, baseline, baseline_label = "baseline";
    int picture_size = 512;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Draw the HTML report of a finished run");
  cmd->add_option("--run", options->run, "Output folder of `utexgen run`")->required();
  cmd->add_option("--scene", options->scene, "The run's scene (default: the one named in run.json)");
  cmd->add_option("--baseline", options->baseline, "Another run of the same scene, shown beside this one");
  cmd->add_option("--baseline-label", options->baseline_label, "What to call the baseline in the report");
  cmd->add_option("--picture-size", options->picture_size, "Longer side of each picture, pixels")->check(CLI::Range(64, 8192));
  cmd->callback([options, &status] {
    try {
      std::string scene_path = options->scene;
      if (scene_path.empty()) {
        std::ifstream in(std::filesystem::path(options->run) / "run.json");
        const auto run = nlohmann::json::parse(in, nullptr, false);
        if (run.is_object()) scene_path = run.value("scene", "");
      }
      if (scene_path.empty()) {
        std::cerr << "utexgen report: " << options->run << " has no run.json naming its scene; give --scene\n";
        status.exit_code = 2;
        return;
      }
      const scene::Scene scene = scene::load_scene(scene_path);
      report::FolderReportOptions report_options;
      report_options.baseline = options->baseline;
      report_options.baseline_label = options->baseline_label;
      report_options.picture_size = options->picture_size;
      report::write_run_folder_report(options->run, scene, report_options);
      std::cout << (std::filesystem::path(options->run) / "report" / "index.html").string() << "\n";
    } catch (const scene::SceneError& e) {
      std::cerr << "utexgen report: " << e.what() << "\n";
      status.exit_code = 2;
    } catch (const std::exception& e) {
      std::cerr << "utexgen report: " << e.what() << "\n";
      status.exit_code = 1;
    }
  });
}

}  // namespace utx::app
