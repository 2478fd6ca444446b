#pragma once
// Sobel gradient magnitude of the luminance of linear RGB, at one pixel of a luminance buffer: the
// face sampler evaluates it only at the pixels faces cover, band by band.

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace utx::nodes {

// Rec. 709 luminance of linear RGB.
inline float luminance_of(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

// Magnitude at (x, y) of a w x h luminance buffer (row-major), scaled so that a ramp rising by 1
// per pixel gives 1. Neighbours outside the buffer repeat its border pixels.
inline float sobel_magnitude(const float* luminance, int w, int h, int x, int y) {
  auto lum = [&](int xx, int yy) {
    xx = std::clamp(xx, 0, w - 1);
    yy = std::clamp(yy, 0, h - 1);
    return luminance[static_cast<std::size_t>(yy) * w + xx];
  };
  const float gx = (lum(x + 1, y - 1) + 2 * lum(x + 1, y) + lum(x + 1, y + 1)) -
                   (lum(x - 1, y - 1) + 2 * lum(x - 1, y) + lum(x - 1, y + 1));
  const float gy = (lum(x - 1, y + 1) + 2 * lum(x, y + 1) + lum(x + 1, y + 1)) -
                   (lum(x - 1, y - 1) + 2 * lum(x, y - 1) + lum(x + 1, y - 1));
  // A unit ramp gives 8 with the raw kernel.
  return std::sqrt(gx * gx + gy * gy) / 8.0f;
}

}  // namespace utx::nodes
