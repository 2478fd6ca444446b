#pragma once
// What makes photos disagree about a surface's colour: per-photo exposure gain and white balance
// (the cause of colour seams), and sensor noise.

#include <array>
#include <cstdint>
#include <vector>

#include "synth/world.h"

namespace utx::synth {

struct PhotoExposure {
  double gain = 1.0;
  std::array<double, 3> white_balance{1.0, 1.0, 1.0};
};

PhotoExposure draw_exposure(std::uint64_t seed, std::uint64_t photo_index);

// rgb (linear, width*height*3) -> clamp(rgb * gain * wb + noise) in [0, 1].
void apply_photo_effects(std::vector<float>& rgb, int width, const PhotoExposure& exposure, double noise_sigma,
                         std::uint64_t seed, std::uint64_t photo_index);

}  // namespace utx::synth
