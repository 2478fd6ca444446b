#pragma once
// A face's projection into one photo, and the pixels whose centres it covers.
// Pixel (i, j) covers [i, i+1) x [j, j+1); its centre is (i + 0.5, j + 0.5) (COLMAP convention).

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "scene/image_store.h"

namespace utx::nodes {

struct ProjectedTriangle {
  std::array<Eigen::Vector2f, 3> corners;

  float area() const {
    const Eigen::Vector2f a = corners[1] - corners[0];
    const Eigen::Vector2f b = corners[2] - corners[0];
    return 0.5f * std::abs(a.x() * b.y() - a.y() * b.x());
  }
  Eigen::Vector2f centroid() const { return (corners[0] + corners[1] + corners[2]) / 3.0f; }
};

// First pixel index whose centre is at or after `coordinate`, kept within [lo, hi] (as a float
// first: projections of vertices near the camera plane can be far outside any int).
inline int first_centre_at_or_after(float coordinate, int lo, int hi) {
  const float clamped = std::clamp(std::ceil(coordinate - 0.5f), static_cast<float>(lo), static_cast<float>(hi));
  return static_cast<int>(clamped);
}

// Calls visit(x, y) for every pixel inside `clip` whose centre lies in the triangle, row by row,
// left to right (a fixed order, so sums over the pixels are reproducible). A centre exactly on the
// shared edge of two triangles belongs to one of them only (half-open spans).
template <class Visit>
void for_each_covered_pixel(const ProjectedTriangle& tri, const scene::PixelRect& clip, Visit&& visit) {
  const auto& c = tri.corners;
  const float y_min = std::min({c[0].y(), c[1].y(), c[2].y()});
  const float y_max = std::max({c[0].y(), c[1].y(), c[2].y()});
  const int row_begin = first_centre_at_or_after(y_min, clip.y0, clip.y1);
  const int row_end = first_centre_at_or_after(y_max, clip.y0, clip.y1);
  for (int row = row_begin; row < row_end; ++row) {
    const float y = static_cast<float>(row) + 0.5f;
    float x_left = INFINITY, x_right = -INFINITY;
    int crossings = 0;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector2f& a = c[e];
      const Eigen::Vector2f& b = c[(e + 1) % 3];
      if (a.y() == b.y()) continue;
      if (y < std::min(a.y(), b.y()) || y >= std::max(a.y(), b.y())) continue;
      const float x = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      x_left = std::min(x_left, x);
      x_right = std::max(x_right, x);
      ++crossings;
    }
    if (crossings < 2) continue;
    const int col_begin = first_centre_at_or_after(x_left, clip.x0, clip.x1);
    const int col_end = first_centre_at_or_after(x_right, clip.x0, clip.x1);
    for (int col = col_begin; col < col_end; ++col) visit(col, row);
  }
}

}  // namespace utx::nodes
