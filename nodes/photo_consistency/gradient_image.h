#pragma once
// Sobel gradient magnitude of the luminance of a photo region, computed once per region so that
// every face of the tile seen by that photo integrates over the same values.

#include <cstddef>
#include <vector>

#include "scene/image_store.h"

namespace utx::nodes {

class GradientImage {
 public:
  // Luminance is Rec. 709 on linear RGB. Neighbours outside the region repeat its border pixels,
  // so a region read with a 1-pixel margin gives exact values everywhere but at the photo border.
  explicit GradientImage(const scene::ImageRegion& region);

  // Magnitude at photo pixel (x, y), scaled so that a ramp rising by 1 per pixel gives 1.
  float at(int x, int y) const {
    return magnitude_[static_cast<std::size_t>(y - rect_.y0) * rect_.width() + (x - rect_.x0)];
  }

 private:
  scene::PixelRect rect_;
  std::vector<float> magnitude_;
};

}  // namespace utx::nodes
