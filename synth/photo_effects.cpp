#include "synth/photo_effects.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "synth/rng.h"

namespace utx::synth {

PhotoExposure draw_exposure(std::uint64_t seed, std::uint64_t photo_index) {
  Rng rng(seed, Stream::Exposure, photo_index);
  PhotoExposure e;
  e.gain = rng.uniform(0.75, 1.25);
  for (double& w : e.white_balance) w = rng.uniform(0.9, 1.1);
  return e;
}

void apply_photo_effects(std::vector<float>& rgb, int width, const PhotoExposure& exposure, double noise_sigma,
                         std::uint64_t seed, std::uint64_t photo_index) {
  const std::size_t row_floats = static_cast<std::size_t>(width) * 3;
  const std::size_t rows = rgb.size() / row_floats;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t y = range.begin(); y != range.end(); ++y) {
      Rng rng(seed, Stream::PixelNoise, hash_combine(photo_index, y));  // one generator per row: thread-count independent
      for (std::size_t k = 0; k < row_floats; ++k) {
        float& v = rgb[y * row_floats + k];
        const double value = v * exposure.gain * exposure.white_balance[k % 3] + noise_sigma * rng.normal();
        v = static_cast<float>(std::clamp(value, 0.0, 1.0));
      }
    }
  });
}

}  // namespace utx::synth
