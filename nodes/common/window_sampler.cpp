#include "nodes/common/window_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

namespace utx::nodes {

namespace {

// Bands of this many rows bound how much of a photo one read brings into memory at once. A
// photo's bands are read top to bottom by one task: JPEG and PNG decode sequentially, so reading
// in any other order (or from two threads) makes a full cache decode the same rows again.
inline constexpr int kBandRows = 256;

struct WindowPlan {
  scene::PixelRect rect;  // clipped to the photo; empty when nothing of the window is visible
  std::uint32_t view = 0;
  int band = 0;
};

// The photo pixels a surface window's points can fall on: the bounding box of its projected
// corners plus a pixel for bilinear neighbours and for lens curvature between the corners.
WindowPlan plan_surface_window(const scene::Camera& camera, const WindowRequest& request, WindowPlan plan) {
  double x_lo = std::numeric_limits<double>::infinity(), y_lo = x_lo, x_hi = -x_lo, y_hi = -x_lo;
  for (const double a : {-1.0, 1.0})
    for (const double b : {-1.0, 1.0}) {
      Eigen::Vector2d pixel;
      const Eigen::Vector3d corner = request.position + a * request.square.half_u + b * request.square.half_v;
      if (!camera.project(corner, pixel) || !pixel.allFinite()) return plan;
      x_lo = std::min(x_lo, pixel.x()), x_hi = std::max(x_hi, pixel.x());
      y_lo = std::min(y_lo, pixel.y()), y_hi = std::max(y_hi, pixel.y());
    }
  if (x_lo > camera.width() || y_lo > camera.height() || x_hi < 0 || y_hi < 0) return plan;
  plan.rect = {std::max(static_cast<int>(std::floor(x_lo)) - 1, 0), std::max(static_cast<int>(std::floor(y_lo)) - 1, 0),
               std::min(static_cast<int>(std::ceil(x_hi)) + 1, camera.width()),
               std::min(static_cast<int>(std::ceil(y_hi)) + 1, camera.height())};
  if (plan.rect.empty()) plan.rect = {};
  plan.band = plan.rect.y0 / kBandRows;
  return plan;
}

WindowPlan plan_window(const scene::Scene& scene, const WindowRequest& request, int window) {
  WindowPlan plan;
  plan.view = request.view;
  const scene::Camera& camera = scene.views[request.view].camera;
  if (request.on_surface()) return plan_surface_window(camera, request, plan);
  Eigen::Vector2d pixel;
  if (!camera.project(request.position, pixel) || !std::isfinite(pixel.x()) || !std::isfinite(pixel.y()))
    return plan;
  // First pixel whose centre is among the n nearest: floor(p - n/2 + 0.5).
  const double half = 0.5 * window;
  const double fx0 = std::floor(pixel.x() - half + 0.5), fy0 = std::floor(pixel.y() - half + 0.5);
  if (fx0 > camera.width() || fy0 > camera.height() || fx0 + window < 0 || fy0 + window < 0) return plan;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  plan.rect = {std::max(x0, 0), std::max(y0, 0), std::min(x0 + window, camera.width()),
               std::min(y0 + window, camera.height())};
  if (plan.rect.empty()) {
    plan.rect = {};
    return plan;
  }
  plan.band = plan.rect.y0 / kBandRows;
  return plan;
}

WindowSample window_mean(const scene::ImageRegion& region, const scene::PixelRect& rect) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) sum += region.rgb(x, y).cast<double>();
  const double count = static_cast<double>(rect.width()) * rect.height();
  return {(sum / count).cast<float>(), true};
}

WindowSample surface_window_mean(const scene::Camera& camera, const WindowRequest& request, int window,
                                 const scene::ImageRegion& region) {
  // The square spans a few pixels, over which the projection is affine to far below a pixel:
  // three projections give every point's position.
  Eigen::Vector2d centre, along_u, along_v;
  if (!camera.project(request.position, centre) || !camera.project(request.position + request.square.half_u, along_u) ||
      !camera.project(request.position + request.square.half_v, along_v))
    return {};
  const Eigen::Vector2d du = along_u - centre, dv = along_v - centre;
  // n points per side where the square spans n pixels (the finest photo); where it spans fewer
  // (a coarser photo), about one per pixel: more would only resample the same bilinear surface.
  const double side_px = 2.0 * std::max(du.norm(), dv.norm());
  const int points = std::clamp(static_cast<int>(std::ceil(side_px - 1e-6)), 1, window);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  const scene::PixelRect& r = region.rect();
  for (int j = 0; j < points; ++j)
    for (int i = 0; i < points; ++i) {
      const double a = (2.0 * i + 1.0) / points - 1.0, b = (2.0 * j + 1.0) / points - 1.0;
      const Eigen::Vector2d pixel = centre + a * du + b * dv;
      if (!(pixel.x() >= r.x0 && pixel.y() >= r.y0 && pixel.x() <= r.x1 && pixel.y() <= r.y1)) continue;
      sum += region.bilinear(pixel.x(), pixel.y()).cast<double>();
      ++count;
    }
  if (count == 0) return {};
  return {(sum / count).cast<float>(), true};
}

}  // namespace

SurfaceSquare surface_square(const scene::Scene& scene, const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                             std::span<const std::uint32_t> views, int window) {
  double finest = std::numeric_limits<double>::infinity();  // metres per pixel
  for (const std::uint32_t view : views) {
    const scene::Camera& camera = scene.views[view].camera;
    const double depth = camera.depth(position);
    if (depth > 0) finest = std::min(finest, depth / std::max(camera.intrinsics().fx, camera.intrinsics().fy));
  }
  const double length = normal.norm();
  if (!std::isfinite(finest) || !(length > 0)) return {};  // pixel window instead
  const Eigen::Vector3d n = normal / length;
  // A fixed rule for the square's rotation about the normal: its first side is perpendicular to
  // the world axis least aligned with the normal.
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d u = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
  const double half = 0.5 * window * finest;
  return {half * u, half * n.cross(u)};
}

std::vector<WindowSample> sample_windows(const scene::Scene& scene, const scene::ImageStore& images,
                                         std::span<const WindowRequest> requests, int window) {
  if (window < 1) throw std::invalid_argument("window size must be at least 1 pixel, got " + std::to_string(window));
  std::vector<WindowPlan> plans(requests.size());
  tbb::parallel_for(std::size_t{0}, requests.size(), [&](std::size_t i) {
    if (requests[i].view >= scene.views.size())
      throw std::invalid_argument("window request names view " + std::to_string(requests[i].view) +
                                  ", but the scene has " + std::to_string(scene.views.size()) + " views");
    plans[i] = plan_window(scene, requests[i], window);
  });

  std::vector<std::size_t> order;
  order.reserve(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i)
    if (!plans[i].rect.empty()) order.push_back(i);
  auto band_key = [&](std::size_t i) { return std::make_pair(plans[i].view, plans[i].band); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::make_tuple(band_key(a), a) < std::make_tuple(band_key(b), b);
  });
  std::vector<std::size_t> view_begin;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (k == 0 || plans[order[k]].view != plans[order[k - 1]].view) view_begin.push_back(k);
  view_begin.push_back(order.size());

  std::vector<WindowSample> samples(requests.size());
  const auto sample_band = [&](std::size_t begin, std::size_t end) {
    scene::PixelRect bounds = plans[order[begin]].rect;
    for (std::size_t k = begin + 1; k < end; ++k) {
      const scene::PixelRect& r = plans[order[k]].rect;
      bounds = {std::min(bounds.x0, r.x0), std::min(bounds.y0, r.y0), std::max(bounds.x1, r.x1),
                std::max(bounds.y1, r.y1)};
    }
    const scene::ImageRegion region = images.read_rgb(scene.views[plans[order[begin]].view].image_path, bounds);
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = order[k];
      const scene::PixelRect& r = plans[i].rect;
      // read_rgb returns only the part inside the file; a photo smaller than its camera says
      // would otherwise be read out of bounds.
      if (!region.contains_pixel(r.x0, r.y0) || !region.contains_pixel(r.x1 - 1, r.y1 - 1))
        throw scene::ImageError(scene.views[plans[i].view].image_path.string() + ": photo is smaller than its camera (" +
                                std::to_string(scene.views[plans[i].view].camera.width()) + "x" +
                                std::to_string(scene.views[plans[i].view].camera.height()) + ")");
      const WindowRequest& request = requests[i];
      samples[i] = request.on_surface()
                       ? surface_window_mean(scene.views[request.view].camera, request, window, region)
                       : window_mean(region, r);
    }
  };
  // Photos in descending view order: PhotoConsistency has just read this tile's photos in
  // ascending order, so the last ones are those still in a cache smaller than the tile's photo set
  // (cyclic access in the same order would miss on every photo; docs/changelog.md).
  const std::size_t num_views = view_begin.size() - 1;
  tbb::parallel_for(std::size_t{0}, num_views, [&](std::size_t r) {
    const std::size_t v = num_views - 1 - r;
    std::size_t begin = view_begin[v];
    for (std::size_t k = begin + 1; k <= view_begin[v + 1]; ++k)
      if (k == view_begin[v + 1] || plans[order[k]].band != plans[order[begin]].band) {
        sample_band(begin, k);
        begin = k;
      }
  });
  return samples;
}

}  // namespace utx::nodes
