#include <vector>

#include <gtest/gtest.h>

#include "nodes/coarse_visibility/depth_test.h"

namespace utx::nodes {
namespace {

// A 4 x 4 depth map of one surface at depth 10, and a face parallel to it at `depth` whose
// centroid projects to the middle of the map.
constexpr float kMapDepth = 10.0f, kZone = 0.1f, kSameSurface = 0.05f;

struct FlatMap {
  scene::ImageRegion region{scene::PixelRect{0, 0, 4, 4}, 1, std::vector<float>(16, kMapDepth)};
  DepthMapWindow window(float stored_error) const { return {&region, 4, 4, kZone, kSameSurface, stored_error}; }
};

ProjectedVertex at(double x, double y, double z) {
  ProjectedVertex v;
  v.q = Eigen::Vector2d(x, y);
  v.z = z;
  v.valid = true;
  return v;
}

DepthVerdict verdict(float face_depth, float stored_error) {
  const FlatMap map;
  return face_depth_verdict(at(0.5, 0.5, face_depth), at(3.5, 0.5, face_depth), at(2.0, 3.5, face_depth), face_depth,
                            map.window(stored_error));
}

TEST(DepthTestMargins, ErrorOfTheStoredDepthsMovesVerdictsOnlyIntoUndecided) {
  // Behind the map by less than same_surface: its surface for an exact map, but the map's surface
  // may really lie 0.02 nearer, which puts the face beyond same_surface.
  EXPECT_EQ(verdict(kMapDepth + 0.04f, 0.0f), DepthVerdict::Visible);
  EXPECT_EQ(verdict(kMapDepth + 0.04f, 0.02f), DepthVerdict::Undecided);
  EXPECT_EQ(verdict(kMapDepth + 0.02f, 0.02f), DepthVerdict::Visible);
  // Behind by more than same_surface, less than the zone: undecided either way.
  EXPECT_EQ(verdict(kMapDepth + 0.06f, 0.0f), DepthVerdict::Undecided);
  EXPECT_EQ(verdict(kMapDepth + 0.06f, 0.02f), DepthVerdict::Undecided);
  // Behind by a little more than the zone: hidden for an exact map, not for one that may be 0.02 off.
  EXPECT_EQ(verdict(kMapDepth + 0.11f, 0.0f), DepthVerdict::Occluded);
  EXPECT_EQ(verdict(kMapDepth + 0.11f, 0.02f), DepthVerdict::Undecided);
  // Far behind or in front: the error changes nothing.
  EXPECT_EQ(verdict(kMapDepth + 1.0f, 0.02f), DepthVerdict::Occluded);
  EXPECT_EQ(verdict(kMapDepth - 1.0f, 0.02f), DepthVerdict::Visible);
}

TEST(DepthTestMargins, VertexJustBeyondTheZoneIsVisibleWhenTheMapMayBeThatFarOff) {
  const FlatMap map;
  const ProjectedVertex v = at(2.0, 2.0, kMapDepth + kZone + 0.01f);
  EXPECT_FALSE(vertex_depth_visible(v, map.window(0.0f)));
  EXPECT_TRUE(vertex_depth_visible(v, map.window(0.02f)));
  EXPECT_FALSE(vertex_depth_visible(at(2.0, 2.0, kMapDepth + kZone + 0.03f), map.window(0.02f)));
}

}  // namespace
}  // namespace utx::nodes
