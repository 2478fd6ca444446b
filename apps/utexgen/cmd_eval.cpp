// `utexgen eval`: scores a textured result against a synth scene's truth or held-out photos.

#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "apps/utexgen/option_checks.h"
#include "eval/evaluate.h"
#include "eval/textured_mesh.h"
#include "scene/scene_json.h"
#include "scene/tiles_json.h"

namespace utx::app {

namespace {

// The tile ids the scene lists (none when it names no tiles.json).
std::vector<std::string> scene_tile_ids(const std::filesystem::path& scene_path) {
  const std::filesystem::path file = std::filesystem::is_directory(scene_path) ? scene_path / "scene.json" : scene_path;
  const scene::SceneDescription d = scene::read_scene_json(file);
  std::vector<std::string> ids;
  if (d.tiles)
    for (const scene::Tile& t : scene::read_tiles_json(*d.tiles)) ids.push_back(t.id);
  return ids;
}

int run_eval(eval::EvalOptions options) {
  if (options.report.empty()) options.report = options.result / "eval";
  const auto start = std::chrono::steady_clock::now();
  try {
    const nlohmann::json r = options.holdout > 0 ? eval::evaluate_holdout(options) : eval::evaluate_truth(options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "eval: PSNR " << r["psnr"].get<double>() << " dB, MAE " << r["mae"].get<double>() << ", gross errors "
              << 100.0 * r["gross_error_rate"].get<double>() << " %, coverage " << 100.0 * r["coverage"].get<double>() << " %";
    if (r.contains("seams"))
      std::cout << ", seam ratio " << r["seams"]["seam_error_ratio"].get<double>() << ", seam jump excess "
                << r["seams"]["jump_excess"].get<double>() << " (inside tiles " << r["seams"]["control_excess"].get<double>() << ")";
    if (r.contains("faces") && r["faces"]["faces_json"].get<bool>())
      std::cout << ", visibility errors " << 100.0 * r["faces"]["visibility_error_rate"].get<double>() << " %, occluders "
                << 100.0 * r["faces"]["occluder_rate"].get<double>() << " %";
    std::cout << "\neval: report in " << options.report.string() << " (" << seconds << " s)\n";
    const std::vector<std::string> missing = eval::tiles_without_result(options.result, scene_tile_ids(options.scene));
    if (!missing.empty()) {
      std::cerr << "eval: warning: " << missing.size() << " tile(s) of the scene have no result in "
                << options.result.string() << " (failed, cancelled or not run), so the scores above leave them out:";
      for (const std::string& id : missing) std::cerr << " " << id;
      std::cerr << "\n";
      return 1;
    }
    return 0;
  } catch (const eval::ResultError& e) {
    std::cerr << "eval: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "eval: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace

void add_eval_command(CLI::App& app, CommandStatus& status) {
  auto options = std::make_shared<eval::EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Score a textured result (every *.obj under --result) against truth or held-out photos");
  cmd->add_option("--scene", options->scene, "synth scene folder, or (with --holdout) any folder with scene.json")->required();
  cmd->add_option("--result", options->result, "result folder")->required();
  cmd->add_option("--report", options->report, "report folder (default RESULT/eval)");
  CLI::Option* holdout =
      cmd->add_option("--holdout", options->holdout, "compare with every K-th photo by name (the run must leave them out)")
          ->check(holdout_count());
  cmd->add_option("--holdout-fold", options->holdout_fold, "hold out the photos at index F modulo K instead (0..K-1)")
      ->check(whole_number(0, 999));
  cmd->add_option("--seam-tiles", options->seam_tiles,
                  "with --holdout: the scene whose tile boxes place the border lines (default --scene)")
      ->needs(holdout);
  cmd->add_option("--supersample", options->supersample, "samples per pixel side (default: the preset's, or 2)")
      ->check(whole_number(1, 16));
  cmd->add_option("--gross-threshold", options->gross_threshold, "error counted as gross")->check(real_number(0, 1))->capture_default_str();
  cmd->callback([options, &status] { status.exit_code = run_eval(*options); });
}

}  // namespace utx::app
