#include "report/top_down_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::report {

void RgbImage::resize(int w, int h, const Eigen::Vector3f& fill) {
  width = w;
  height = h;
  rgb.assign(static_cast<std::size_t>(w) * h * 3, 0.f);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.x();
    rgb[i + 1] = fill.y();
    rgb[i + 2] = fill.z();
  }
}

TopDownView TopDownView::fit(const scene::Box3& region, int max_side) {
  TopDownView v;
  const double w = std::max(region.max.x() - region.min.x(), 1e-9);
  const double h = std::max(region.max.y() - region.min.y(), 1e-9);
  v.pixels_per_unit = max_side / std::max(w, h);
  v.x0 = region.min.x();
  v.y1 = region.max.y();
  v.width = std::max(1, static_cast<int>(std::ceil(w * v.pixels_per_unit)));
  v.height = std::max(1, static_cast<int>(std::ceil(h * v.pixels_per_unit)));
  return v;
}

void rasterize_top_down(const scene::TriangleMesh& mesh, const FaceShader& shade, const TopDownView& view,
                        RgbImage& image, std::vector<float>& zbuffer) {
  if (image.width != view.width || image.height != view.height) image.resize(view.width, view.height, {1, 1, 1});
  const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
  if (zbuffer.size() != pixels) zbuffer.assign(pixels, -std::numeric_limits<float>::infinity());

  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    Eigen::Vector2d p[3];
    float z[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[face[k]];
      p[k] = view.to_pixel(v.x(), v.y());
      z[k] = v.z();
    }
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-12) continue;  // vertical wall or degenerate: invisible from above
    const int xmin = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int xmax = std::min(view.width - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int ymin = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int ymax = std::min(view.height - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int y = ymin; y <= ymax; ++y) {
      for (int x = xmin; x <= xmax; ++x) {
        const Eigen::Vector2d c(x + 0.5, y + 0.5);
        // Barycentrics by signed sub-areas; pixel centres inside (or on an edge) are drawn.
        const double w1 = ((c - p[0]).x() * (p[2] - p[0]).y() - (c - p[0]).y() * (p[2] - p[0]).x()) / area;
        const double w2 = ((p[1] - p[0]).x() * (c - p[0]).y() - (p[1] - p[0]).y() * (c - p[0]).x()) / area;
        const double w0 = 1.0 - w1 - w2;
        if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
        const float depth = static_cast<float>(w0 * z[0] + w1 * z[1] + w2 * z[2]);
        const std::size_t i = static_cast<std::size_t>(y) * view.width + x;
        if (depth <= zbuffer[i]) continue;
        zbuffer[i] = depth;
        const Eigen::Vector3f colour = shade(f, static_cast<float>(w1), static_cast<float>(w2));
        image.rgb[i * 3] = colour.x();
        image.rgb[i * 3 + 1] = colour.y();
        image.rgb[i * 3 + 2] = colour.z();
      }
    }
  }
}

}  // namespace utx::report
