#pragma once
// `utexgen synth`: a complete aerial-survey scene with its ground truth (layout: docs/synth.md).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "synth/preset.h"

namespace utx::synth {

struct SynthOptions {
  double pose_noise_m = 0;    // std. dev. of the error added to the written camera centres
  double pose_noise_deg = 0;  // std. dev. of the error added to the written camera rotations
  double photo_noise = 0.01;  // std. dev. of the pixel noise, linear RGB
  double tile_overlap = 0.01; // fraction of the tile size each tile mesh extends into its neighbours
  // Extension of the survey photos: "jpg" (what drone cameras deliver, quality 95) or "png"
  // (lossless, but several times slower for the pipeline to decode per pixel).
  std::string photo_format = "jpg";
  std::function<void(const std::string& step, double fraction)> progress;  // optional
};

struct SynthSummary {
  std::size_t photos = 0, eval_cameras = 0, faces = 0, tiles = 0, cars = 0;
};

// Writes the scene into `out`, which must not exist or be empty. Everything is written into a
// temporary sibling folder first and renamed at the end, so a failure leaves no partial scene.
SynthSummary generate_scene(const Preset& preset, std::uint64_t seed, const SynthOptions& options,
                            const std::filesystem::path& out);

}  // namespace utx::synth
