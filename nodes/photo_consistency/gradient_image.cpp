#include "nodes/photo_consistency/gradient_image.h"

#include <algorithm>
#include <cmath>

namespace utx::nodes {

GradientImage::GradientImage(const scene::ImageRegion& region) : rect_(region.rect()) {
  const int w = rect_.width();
  const int h = rect_.height();
  if (w <= 0 || h <= 0) return;
  std::vector<float> luminance(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f c = region.rgb(rect_.x0 + x, rect_.y0 + y);
      luminance[static_cast<std::size_t>(y) * w + x] = 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
    }
  auto lum = [&](int x, int y) {
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return luminance[static_cast<std::size_t>(y) * w + x];
  };
  magnitude_.resize(luminance.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float gx = (lum(x + 1, y - 1) + 2 * lum(x + 1, y) + lum(x + 1, y + 1)) -
                       (lum(x - 1, y - 1) + 2 * lum(x - 1, y) + lum(x - 1, y + 1));
      const float gy = (lum(x - 1, y + 1) + 2 * lum(x, y + 1) + lum(x + 1, y + 1)) -
                       (lum(x - 1, y - 1) + 2 * lum(x, y - 1) + lum(x + 1, y - 1));
      // A unit ramp gives 8 with the raw kernel.
      magnitude_[static_cast<std::size_t>(y) * w + x] = std::sqrt(gx * gx + gy * gy) / 8.0f;
    }
}

}  // namespace utx::nodes
