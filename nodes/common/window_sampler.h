#pragma once
// Mean linear colour of a window around the projection of a 3D point into a photo (paper,
// equation 1): either n x n pixels of that photo, or a small square on the surface projected into
// it, which covers the same piece of surface in every photo. Requests are grouped by photo and
// band of rows so that each region of a photo is read once per call through the shared image
// cache; photos run in parallel and every result depends only on its own request, so the output
// does not depend on the thread count.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "scene/image_store.h"
#include "scene/scene.h"

namespace utx::nodes {

// What "the n x n window" is. Pixels: n x n pixels of each photo, which cover more ground in a far
// or oblique photo than in a near nadir one, so next to an edge (a kerb, a roof line) the photos
// average different mixes of its two sides and the target leans towards the coarser photos.
// Surface: one square on the surface per vertex, n x n points spaced by the pixel footprint of the
// vertex's finest candidate photo, sampled in every photo; the same piece of surface everywhere.
// Its size and orientation depend only on the vertex's position, normal and candidate set.
enum class WindowFootprint { Pixels, Surface };

// Half sides of a square on the surface, sampled at cell centres; zero: no square.
struct SurfaceSquare {
  Eigen::Vector3d half_u = Eigen::Vector3d::Zero(), half_v = Eigen::Vector3d::Zero();
};

struct WindowRequest {
  WindowRequest() = default;
  WindowRequest(std::uint32_t view_index, const Eigen::Vector3d& point, const SurfaceSquare& surface = {})
      : view(view_index), position(point), square(surface) {}

  std::uint32_t view = 0;  // index into Scene::views
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // The surface square centred on `position` to sample; none: the n x n pixel window around the
  // projection instead.
  SurfaceSquare square;
  bool on_surface() const { return !square.half_u.isZero() || !square.half_v.isZero(); }
};

struct WindowSample {
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  bool valid = false;  // false when the point is behind the camera or the window lies outside the photo
};

// The surface square of a window at `position`: perpendicular to `normal` (any length), n points
// per side spaced by the pixel footprint (depth / focal) of the finest of `views` there. Zero when
// no view has the point in front or the normal is degenerate (a pixel window is used instead).
SurfaceSquare surface_square(const scene::Scene& scene, const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                             std::span<const std::uint32_t> views, int window);

// `window` is the side n of the square window: for a pixel window the n pixels per axis whose
// centres are nearest to the projection (COLMAP convention: pixel i's centre is at i + 0.5); for a
// surface window n points per axis, or about one per pixel where the square spans fewer than n,
// each looked up bilinearly. Pixels or points outside the photo are left out of the mean.
std::vector<WindowSample> sample_windows(const scene::Scene& scene, const scene::ImageStore& images,
                                         std::span<const WindowRequest> requests, int window);

}  // namespace utx::nodes
