// `utexgen synth`: writes a synthetic aerial scene with its ground truth (docs/synth.md).

#include <chrono>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "apps/utexgen/option_checks.h"
#include "apps/utexgen/grid_arg.h"
#include "synth/generate.h"
#include "synth/preset.h"

namespace utx::app {

namespace {

struct SynthArgs {
  std::string preset = "tiny";
  std::uint64_t seed = 1;
  std::string out;
  std::string tiles;  // "NXxNY", empty: the preset's grid
  synth::SynthOptions options;
};

int run_synth(const SynthArgs& args) {
  const auto preset = synth::preset_by_name(args.preset);
  if (!preset) {
    std::cerr << "synth: unknown preset '" << args.preset << "' (tiny, small, medium, large)\n";
    return 2;
  }
  synth::Preset chosen = *preset;
  if (!args.tiles.empty()) {
    int nx = 0, ny = 0;
    if (!parse_grid(args.tiles, nx, ny) || nx < 1 || ny < 1) {
      std::cerr << "synth: --tiles '" << args.tiles << "' is not a grid like 4x4\n";
      return 2;
    }
    chosen = synth::with_tile_grid(chosen, nx, ny);
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    const synth::SynthSummary s = synth::generate_scene(chosen, args.seed, args.options, args.out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "synth: wrote " << args.out << ": " << s.photos << " photos, " << s.eval_cameras << " evaluation cameras, "
              << s.faces << " faces in " << s.tiles << " tiles, " << s.cars << " cars, in " << seconds << " s\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "synth: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace

void add_synth_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "Write a synthetic aerial scene with ground truth for testing and evaluation");
  cmd->add_option("--preset", args->preset, "tiny | small | medium | large")->capture_default_str();
  cmd->add_option("--seed", args->seed, "random seed; same preset and seed give identical files")
      ->check(whole_number(0, 999999999999LL))
      ->capture_default_str();
  cmd->add_option("--tiles", args->tiles, "tile grid NXxNY instead of the preset's, same tile size and survey density");
  cmd->add_option("--out", args->out, "output folder (must not exist or be empty)")->required();
  cmd->add_option("--pose-noise-m", args->options.pose_noise_m, "std. dev. of camera centre error written to the model (m)")
      ->check(real_number(0, 100))
      ->capture_default_str();
  cmd->add_option("--pose-noise-deg", args->options.pose_noise_deg, "std. dev. of camera rotation error written (degrees)")
      ->check(real_number(0, 45))
      ->capture_default_str();
  cmd->add_option("--photo-noise", args->options.photo_noise, "std. dev. of pixel noise, linear RGB")->check(real_number(0, 1))->capture_default_str();
  cmd->add_option("--photo-format", args->options.photo_format, "survey photo files: jpg (quality 95, as drones write) or png")
      ->check(CLI::IsMember({"jpg", "png"}))
      ->capture_default_str();
  cmd->callback([args, &status] { status.exit_code = run_synth(*args); });
}

}  // namespace utx::app
