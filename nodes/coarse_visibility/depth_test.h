#pragma once
// The depth-map half of the coarse test. A face is compared with the global depth map at the four
// depth-map pixel centres around its projected centroid, using its own plane's depth at each
// centre (exactly what DepthRender stored if the face won that pixel):
//   all four in front of the map, or behind it by at most `same_surface` -> Visible
//   all four behind the map by more than `zone`                          -> Occluded
//   otherwise (inside the zone, or a silhouette)                         -> Undecided, for RayRefine.
// The error of the stored depths narrows `same_surface` and widens `zone` (and the vertex test's
// margin), so the quantisation only ever moves a pair into Undecided, for RayRefine's exact test.
// `same_surface` < `zone`: a face that close behind the map at every sample is on the surface the
// map saw (its own, or a neighbour tile's slightly different copy of it), not hidden by it.

#include "nodes/common/screen_triangle.h"
#include "scene/image_store.h"

namespace utx::nodes {

enum class DepthVerdict { Visible, Undecided, Occluded };

struct DepthMapWindow {
  const scene::ImageRegion* region = nullptr;  // must cover every pixel asked for
  int width = 0, height = 0;                   // of the whole depth map
  float zone = 0;                              // zone of uncertainty, scene units
  float same_surface = 0;                      // depth differences taken as the same surface
  // Bound of the error of the stored depths (DepthCodes::max_error): a verdict must hold for every
  // depth within it of the stored one.
  float stored_error = 0;
  float depth(int x, int y) const { return *region->pixel(x, y); }
};

DepthVerdict face_depth_verdict(const ProjectedVertex& a, const ProjectedVertex& b, const ProjectedVertex& c,
                                float centroid_depth, const DepthMapWindow& map);

// Tile-independent: uses only the vertex's position and the global depth map. Visible unless the
// vertex lies behind the map's surface at its position by more than the zone, that surface being
// the bilinear interpolation of 1/depth between the four surrounding samples: exact on a plane
// (1/z is affine on screen), and nearer than the far side at a silhouette, so a vertex just behind
// an edge counts as hidden. (Comparing with the deepest of the four samples instead let 1.2 % of
// the medium scene's vertex pairs through although truly occluded; see docs/visibility.md.)
bool vertex_depth_visible(const ProjectedVertex& v, const DepthMapWindow& map);

// The window of depth-map pixels covering these projections, plus a one-pixel border.
scene::PixelRect depth_window(const std::vector<ProjectedVertex>& projected, int width, int height);

}  // namespace utx::nodes
