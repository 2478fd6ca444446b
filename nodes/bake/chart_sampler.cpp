#include "nodes/bake/chart_sampler.h"

#include <algorithm>
#include <cmath>

#include "nodes/bake/raster.h"
#include "scene/image_write.h"

namespace utx::nodes::bake {

scene::PixelRect chart_photo_rect(const Chart& chart, int image_width, int image_height) {
  // One pixel of margin for the bilinear footprint.
  scene::PixelRect rect;
  rect.x0 = static_cast<int>(std::floor(chart.origin.x() / chart.scale)) - 1;
  rect.y0 = static_cast<int>(std::floor(chart.origin.y() / chart.scale)) - 1;
  rect.x1 = static_cast<int>(std::ceil((chart.origin.x() + chart.width) / chart.scale)) + 1;
  rect.y1 = static_cast<int>(std::ceil((chart.origin.y() + chart.height) / chart.scale)) + 1;
  rect.x0 = std::clamp(rect.x0, 0, image_width - 1);
  rect.y0 = std::clamp(rect.y0, 0, image_height - 1);
  rect.x1 = std::clamp(rect.x1, rect.x0 + 1, image_width);
  rect.y1 = std::clamp(rect.y1, rect.y0 + 1, image_height);
  return rect;
}

std::size_t bake_chart(const Chart& chart, const scene::ImageRegion& photo, const std::vector<Eigen::Vector3f>& adjustment,
                       AdjustmentModel model, int padding, PageImage& page) {
  const int w = chart.width, h = chart.height;
  const std::size_t texels = static_cast<std::size_t>(w) * h;
  std::vector<Eigen::Vector3f> color(texels, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> filled(texels, 0);

  const auto sample = [&](int i, int j, double wa, double wb, double wc, const std::array<std::uint32_t, 3>& c) {
    const Eigen::Vector2d pixel = (Eigen::Vector2d(i + 0.5, j + 0.5) + chart.origin) / chart.scale;
    const Eigen::Vector3f adjust = static_cast<float>(wa) * adjustment[c[0]] + static_cast<float>(wb) * adjustment[c[1]] +
                                   static_cast<float>(wc) * adjustment[c[2]];
    const std::size_t t = static_cast<std::size_t>(j) * w + i;
    color[t] = apply_adjustment(photo.bilinear(pixel.x(), pixel.y()), adjust, model).cwiseMax(0.0f).cwiseMin(1.0f);
    filled[t] = 1;
  };

  std::size_t covered = 0;
  std::vector<std::uint32_t> faces_without_texels;
  for (std::size_t k = 0; k < chart.faces.size(); ++k) {
    const auto& c = chart.corners[k];
    const long n = rasterize_triangle(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]], w, h,
                                      [&](int i, int j, double wa, double wb, double wc) { sample(i, j, wa, wb, wc, c); });
    covered += static_cast<std::size_t>(n);
    if (n == 0) faces_without_texels.push_back(static_cast<std::uint32_t>(k));
  }
  // A face smaller than a texel still gets the texel under its centroid, so a chart made only of
  // slivers (grazing views) is not left to the chart mean.
  for (auto k : faces_without_texels) {
    const auto& c = chart.corners[k];
    const Eigen::Vector2d centroid = (chart.texel_uv[c[0]] + chart.texel_uv[c[1]] + chart.texel_uv[c[2]]) / 3.0;
    const int i = std::clamp(static_cast<int>(std::floor(centroid.x())), 0, w - 1);
    const int j = std::clamp(static_cast<int>(std::floor(centroid.y())), 0, h - 1);
    if (filled[static_cast<std::size_t>(j) * w + i]) continue;
    sample(i, j, 1.0 / 3, 1.0 / 3, 1.0 / 3, c);
    ++covered;
  }

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (std::size_t t = 0; t < texels; ++t)
    if (filled[t]) {
      sum += color[t].cast<double>();
      ++count;
    }
  const Eigen::Vector3f mean = count ? Eigen::Vector3f((sum / static_cast<double>(count)).cast<float>())
                                     : Eigen::Vector3f::Constant(0.5f);

  // Dilation: each round, an empty texel next to filled ones takes their mean (decided from the
  // previous round only, so the result does not depend on the scan order).
  std::vector<std::uint8_t> next = filled;
  for (int round = 0; round < padding; ++round) {
    bool changed = false;
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t t = static_cast<std::size_t>(j) * w + i;
        if (filled[t]) continue;
        Eigen::Vector3f acc = Eigen::Vector3f::Zero();
        int n = 0;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int x = i + di, y = j + dj;
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            const std::size_t u = static_cast<std::size_t>(y) * w + x;
            if (!filled[u]) continue;
            acc += color[u];
            ++n;
          }
        }
        if (n == 0) continue;
        color[t] = acc / static_cast<float>(n);
        next[t] = 1;
        changed = true;
      }
    }
    filled = next;
    if (!changed) break;
  }

  for (int j = 0; j < h; ++j) {
    std::uint8_t* row = &page.srgb8[(static_cast<std::size_t>(chart.y + j) * page.width + chart.x) * 3];
    for (int i = 0; i < w; ++i) {
      const std::size_t t = static_cast<std::size_t>(j) * w + i;
      const Eigen::Vector3f& c = filled[t] ? color[t] : mean;
      row[3 * i + 0] = scene::srgb8_from_linear(c.x());
      row[3 * i + 1] = scene::srgb8_from_linear(c.y());
      row[3 * i + 2] = scene::srgb8_from_linear(c.z());
    }
  }
  return covered;
}

}  // namespace utx::nodes::bake
