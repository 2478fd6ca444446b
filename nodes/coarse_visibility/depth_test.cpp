#include "nodes/coarse_visibility/depth_test.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace utx::nodes {
namespace {

// The 2x2 depth-map pixels whose centres surround q, clamped at the map's border: columns x0, x1
// and rows y0, y1 (equal at the border).
struct Surrounding {
  int x0, y0, x1, y1;
  Surrounding(const Eigen::Vector2d& q, int width, int height) {
    // Clamped to [0, size - 1] first, so truncation is the floor.
    x0 = static_cast<int>(std::clamp(q.x() - 0.5, 0.0, double(width - 1)));
    y0 = static_cast<int>(std::clamp(q.y() - 0.5, 0.0, double(height - 1)));
    x1 = std::min(x0 + 1, width - 1);
    y1 = std::min(y0 + 1, height - 1);
  }
  std::array<std::array<int, 2>, 4> pixels() const { return {{{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}}}; }
};

// The relative term absorbs float rounding between the rasteriser's evaluation and ours.
bool on_or_in_front(float face, float map, float same_surface) { return face <= map + same_surface + 1e-6f * map; }

}  // namespace

DepthVerdict face_depth_verdict(const ProjectedVertex& a, const ProjectedVertex& b, const ProjectedVertex& c,
                                float centroid_depth, const DepthMapWindow& map) {
  const ScreenTriangle tri(a, b, c);
  const Surrounding around((a.q + b.q + c.q) / 3.0, map.width, map.height);
  int in_front = 0, behind = 0;
  for (const auto& [x, y] : around.pixels()) {
    const float stored = map.depth(x, y);
    if (!std::isfinite(stored)) {  // nothing rendered there: nothing in front either
      ++in_front;
    } else {
      const float face = tri.valid() ? tri.depth_at(Eigen::Vector2d(x + 0.5, y + 0.5)) : centroid_depth;
      // Visible only if on the map's surface for every depth the stored one stands for, occluded
      // only if behind every one of them.
      if (on_or_in_front(face, stored, map.same_surface - map.stored_error)) ++in_front;
      else if (face > stored + map.zone + map.stored_error) ++behind;
      else return DepthVerdict::Undecided;  // inside the zone: neither all in front nor all behind
    }
    if (in_front > 0 && behind > 0) return DepthVerdict::Undecided;  // a silhouette
  }
  return in_front == 4 ? DepthVerdict::Visible : DepthVerdict::Occluded;
}

bool vertex_depth_visible(const ProjectedVertex& v, const DepthMapWindow& map) {
  const Surrounding around(v.q, map.width, map.height);
  const double fx = std::clamp(v.q.x() - 0.5 - around.x0, 0.0, 1.0);
  const double fy = std::clamp(v.q.y() - 0.5 - around.y0, 0.0, 1.0);
  double nearest_sample = std::numeric_limits<double>::infinity();
  auto inverse_depth = [&](int x, int y) {
    const float stored = map.depth(x, y);
    if (!std::isfinite(stored)) return 0.0;  // nothing rendered: infinitely far
    nearest_sample = std::min(nearest_sample, double(stored));
    return 1.0 / stored;
  };
  const double interpolated =
      (1 - fy) * ((1 - fx) * inverse_depth(around.x0, around.y0) + fx * inverse_depth(around.x1, around.y0)) +
      fy * ((1 - fx) * inverse_depth(around.x0, around.y1) + fx * inverse_depth(around.x1, around.y1));
  if (!(interpolated > 0)) return true;
  const double surface = 1.0 / interpolated;
  // An error e in each sample moves the surface interpolated in 1/depth by at most (to first order)
  // e * surface / (nearest sample): its derivative in each sample is weight * (surface / sample)^2.
  const double error = map.stored_error * surface / nearest_sample;
  return v.z <= surface + map.zone + error + 1e-6 * surface;
}

scene::PixelRect depth_window(const std::vector<ProjectedVertex>& projected, int width, int height) {
  double x_lo = std::numeric_limits<double>::infinity(), y_lo = x_lo, x_hi = -x_lo, y_hi = -x_lo;
  for (const ProjectedVertex& v : projected) {
    if (!v.valid) continue;
    x_lo = std::min(x_lo, v.q.x());
    y_lo = std::min(y_lo, v.q.y());
    x_hi = std::max(x_hi, v.q.x());
    y_hi = std::max(y_hi, v.q.y());
  }
  if (!(x_lo <= x_hi)) return {};
  // Clamped as doubles first: a vertex close to the camera plane projects arbitrarily far.
  auto clamp_x = [&](double x) { return static_cast<int>(std::clamp(std::floor(x), 0.0, double(width))); };
  auto clamp_y = [&](double y) { return static_cast<int>(std::clamp(std::floor(y), 0.0, double(height))); };
  scene::PixelRect rect{clamp_x(x_lo - 1), clamp_y(y_lo - 1), std::min(width, clamp_x(x_hi + 1) + 1),
                        std::min(height, clamp_y(y_hi + 1) + 1)};
  return rect;
}

}  // namespace utx::nodes
