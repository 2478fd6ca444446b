#pragma once
// Photos whose every sample is known: the PhotoStrips and DecodedPhoto tests read windows of them
// and count the pixels that come back wrong.

#include <cmath>
#include <filesystem>
#include <vector>

#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::scene::testing {

// The sRGB code of channel c at (x, y) of photo `seed`: varies along both axes, so a row or column
// taken from the wrong place shows.
inline int code_at(int x, int y, int c, int seed) { return (x * 7 + y * 13 + c * 61 + seed * 31) % 256; }

// An 8-bit PNG storing exactly code_at (linear values chosen to round back to those codes).
inline void write_coded_png(const std::filesystem::path& path, int w, int h, int seed) {
  std::vector<float> linear;
  linear.reserve(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) linear.push_back(srgb_to_linear(static_cast<float>(code_at(x, y, c, seed)) / 255.0f));
  write_image(path, w, h, 3, linear, Encoding::Srgb8);
}

// Number of pixels of `region` whose value is not the linearised code of the photo.
inline int wrong_pixels(const ImageRegion& region, int seed) {
  int wrong = 0;
  const PixelRect& r = region.rect();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const float expected = srgb_to_linear(static_cast<float>(code_at(x, y, c, seed)) / 255.0f);
        if (std::abs(region.pixel(x, y)[c] - expected) > 1e-6f) {
          ++wrong;
          break;
        }
      }
  return wrong;
}

}  // namespace utx::scene::testing
