// The block culling in front of CoarseVisibility's per-face tests and DepthRender's rasteriser: it
// may only drop what cannot be in the photo, also through lens distortion.
#include <random>

#include <gtest/gtest.h>

#include "nodes/coarse_visibility/testing/visibility_test_scene.h"
#include "nodes/common/view_culling.h"
#include "nodes/depth_render/depth_rasteriser.h"

namespace utx::nodes {
namespace {

scene::Camera with_distortion(const scene::Camera& camera, double k1, double k2, double p1, double p2) {
  scene::Intrinsics k = camera.intrinsics();
  k.model = scene::CameraModel::OpenCV;
  k.k1 = k1, k.k2 = k2, k.p1 = p1, k.p2 = p2;
  return scene::Camera(k, camera.rotation(), camera.translation());
}

// Points scattered over a volume much larger than the field of view, so that both outcomes occur.
void expect_conservative(const scene::Camera& camera) {
  const ViewCone cone(camera);
  ASSERT_TRUE(cone.culls());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-30, 30), z(-5, 5);
  int inside = 0, culled = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    Eigen::Vector2d pixel;
    const bool in_photo = camera.project(p, pixel) && camera.in_image(pixel);
    const bool kept = cone.may_see(p, p);
    if (in_photo) {
      ++inside;
      EXPECT_TRUE(kept) << "point " << p.transpose() << " projects to " << pixel.transpose();
    }
    if (!kept) ++culled;
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(culled, 10000);  // most of the volume is outside the cone
}

TEST(ViewCone, NeverCullsAPointThatProjectsIntoThePinholePhoto) {
  expect_conservative(testing::look_at({3, -4, 20}, {0, 0, 0}));
}

TEST(ViewCone, NeverCullsAPointThatProjectsIntoADistortedPhoto) {
  const scene::Camera pinhole = testing::look_at({3, -4, 20}, {0, 0, 0});
  expect_conservative(with_distortion(pinhole, -0.25, 0.05, 0, 0));  // barrel
  expect_conservative(with_distortion(pinhole, 0.2, 0.0, 0.01, -0.01));  // pincushion + tangential
}

TEST(ViewCone, BoxesStraddlingTheConeAreKept) {
  const scene::Camera camera = testing::look_at({0, 0, 20}, {0, 0, 0});
  const ViewCone cone(camera);
  // The ground footprint is about 10 m wide: a box from far outside into the centre overlaps it.
  EXPECT_TRUE(cone.may_see({-100, -1, -1}, {0.5, 1, 1}));
  EXPECT_FALSE(cone.may_see({50, 50, -1}, {60, 60, 1}));
  EXPECT_FALSE(cone.may_see({-1, -1, 25}, {1, 1, 30}));  // behind the camera
  EXPECT_TRUE(cone.may_see({-1, -1, 10}, {1, 1, 30}));   // through the camera centre
}

TEST(ViewCone, KeepsEverythingWhenTheDistortionFoldsBeforeTheBorder) {
  // With k1 = -2 the distorted radius peaks at 0.27 while the photo's corners are at 0.625: no
  // undistorted ray reaches them, and a cone from the border would be wrong.
  const ViewCone cone(with_distortion(testing::look_at({0, 0, 20}, {0, 0, 0}), -2.0, 0, 0, 0));
  EXPECT_FALSE(cone.culls());
  EXPECT_TRUE(cone.may_see({500, 500, 500}, {501, 501, 501}));
}

TEST(FaceBlocks, EveryFaceInOneBlockAndEveryVertexReportedOnce) {
  const scene::TriangleMesh mesh =
      testing::merge({testing::horizontal_plane(0, 40, 0, 30, 0, 40), testing::wall_x(20, 0, 30, 0, 10, 8)});
  const std::vector<FaceBlock> blocks = make_face_blocks(mesh, 100);
  EXPECT_GT(blocks.size(), 10u);
  std::vector<int> face_count(mesh.num_faces(), 0), own_count(mesh.num_vertices(), 0);
  for (const FaceBlock& b : blocks) {
    EXPECT_TRUE(std::is_sorted(b.faces.begin(), b.faces.end()));
    for (std::uint32_t f : b.faces) {
      ++face_count[f];
      for (std::uint32_t v : mesh.faces[f]) {
        EXPECT_TRUE(std::binary_search(b.vertices.begin(), b.vertices.end(), v));
        const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
        EXPECT_TRUE((p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all());
      }
    }
    for (std::uint32_t v : b.own_vertices) ++own_count[v];
  }
  for (int c : face_count) EXPECT_EQ(c, 1);
  for (int c : own_count) EXPECT_EQ(c, 1);
}

// One block holding the whole mesh: its box contains every face, so nothing can be culled.
std::vector<FaceBlock> one_block(const scene::TriangleMesh& mesh) {
  FaceBlock all;
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) all.faces.push_back(f);
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) all.vertices.push_back(v);
  const scene::Box3 bounds = mesh.bounds();
  all.lo = bounds.min;
  all.hi = bounds.max;
  return {all};
}

TEST(ViewCone, CulledRasterisationDrawsTheSameDepthMap) {
  // A wide terrain with a wall, seen obliquely through a distorted lens: most blocks lie outside
  // the photo, some straddle its border.
  const scene::TriangleMesh mesh =
      testing::merge({testing::horizontal_plane(-60, 60, -60, 60, 0, 120), testing::wall_x(3, -10, 10, 0, 4, 20)});
  const scene::Camera camera =
      with_distortion(testing::look_at({-6, -4, 9}, {4, 2, 0}), -0.12, 0.02, 0.002, -0.001);
  const std::vector<FaceBlock> blocks = make_face_blocks(mesh, 200);
  const ViewCone cone(camera);
  const auto culled = std::count_if(blocks.begin(), blocks.end(),
                                    [&](const FaceBlock& b) { return !cone.may_see(b.lo, b.hi); });
  ASSERT_GT(culled, static_cast<long>(blocks.size() / 2));

  DepthBuffer with_culling = make_depth_buffer(camera, 1.0), without = make_depth_buffer(camera, 1.0);
  const std::size_t drawn = rasterise_depth(mesh, blocks, camera, with_culling);
  EXPECT_EQ(drawn, rasterise_depth(mesh, one_block(mesh), camera, without));
  EXPECT_GT(drawn, 1000u);
  for (std::size_t i = 0; i < without.depth.size(); ++i) ASSERT_EQ(with_culling.depth[i], without.depth[i]) << i;
}

}  // namespace
}  // namespace utx::nodes
