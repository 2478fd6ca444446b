#include "nodes/photo_consistency/gradient_image.h"

namespace utx::nodes {

GradientImage::GradientImage(const scene::ImageRegion& region) : rect_(region.rect()) {
  const int w = rect_.width();
  const int h = rect_.height();
  if (w <= 0 || h <= 0) return;
  std::vector<float> luminance(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f c = region.rgb(rect_.x0 + x, rect_.y0 + y);
      luminance[static_cast<std::size_t>(y) * w + x] = luminance_of(c.data());
    }
  magnitude_.resize(luminance.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) magnitude_[static_cast<std::size_t>(y) * w + x] = sobel_magnitude(luminance.data(), w, h, x, y);
}

}  // namespace utx::nodes
