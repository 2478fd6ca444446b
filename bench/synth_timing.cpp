// Wall time of `synth` and of truth `eval` (on a perfect reference bake) for one preset:
//   utexgen_synth_timing small|medium [seed]
// Single runs, not a Google Benchmark loop: one medium scene takes minutes.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "eval/evaluate.h"
#include "eval/reference_baker.h"
#include "scene/mesh.h"
#include "synth/generate.h"
#include "synth/tiling.h"
#include "synth/world.h"

namespace fs = std::filesystem;
using namespace utx;

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "small";
  const auto preset = synth::preset_by_name(name);
  if (!preset) return 2;
  const fs::path dir = fs::temp_directory_path() / ("utx_synth_timing_" + std::to_string(::getpid()));
  auto seconds_since = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  auto t0 = std::chrono::steady_clock::now();
  const synth::SynthSummary s = synth::generate_scene(*preset, 1, {}, dir / "scene");
  std::printf("synth %s: %.1f s (%zu photos, %zu faces, %zu tiles)\n", name.c_str(), seconds_since(t0), s.photos, s.faces, s.tiles);

  const synth::World world(*preset, 1);
  t0 = std::chrono::steady_clock::now();
  for (const synth::TileMesh& tile : synth::cut_tiles(scene::load_mesh(dir / "scene/truth/mesh.ply"), world.grid(), 0.01, 0.0, 1)) {
    eval::ReferenceBakeOptions options;
    options.texels_per_face = 8;
    eval::bake_reference(tile.mesh, [&](std::size_t f, const Eigen::Vector3d& p) { return world.true_colour(p, tile.mesh.face_normal(f)); },
                         tile.id, dir / "result/tiles" / tile.id, options);
  }
  std::printf("reference bake: %.1f s\n", seconds_since(t0));
  eval::EvalOptions options;
  options.scene = dir / "scene";
  options.result = dir / "result";
  options.report = dir / "result/eval";
  t0 = std::chrono::steady_clock::now();
  const nlohmann::json r = eval::evaluate_truth(options);
  std::printf("eval %s: %.1f s (PSNR %.2f dB, gross %.4f, seam ratio %.3f)\n", name.c_str(), seconds_since(t0), r["psnr"].get<double>(),
              r["gross_error_rate"].get<double>(), r["seams"]["seam_error_ratio"].get<double>());
  fs::remove_all(dir);
  return 0;
}
