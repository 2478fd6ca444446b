#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/common/labeling.h"
#include "nodes/common/texture_patches.h"
#include "nodes/mvc_interpolate/register.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "nodes/vertex_adjust/register.h"
#include "nodes/vertex_adjust/testing/colour_test_scene.h"

namespace utx::nodes {
namespace {

using testing::grid_mesh;

graph::Registry colour_registry() {
  graph::Registry registry;
  register_vertex_adjust(registry);
  register_mvc_interpolate(registry);
  return registry;
}

// Looks at the plane z = 0 from above and from the side (tilted by 25 degrees about x), so the
// projection of the plane into the photo is a true perspective map, not an affine one.
scene::Camera tilted_camera() {
  scene::Intrinsics k;
  k.width = 400;
  k.height = 300;
  k.fx = k.fy = 300;
  k.cx = 200;
  k.cy = 150;
  const double angle = 25.0 * M_PI / 180.0;
  const Eigen::Matrix3d down = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Matrix3d tilt;
  tilt << 1, 0, 0, 0, std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle);
  const Eigen::Matrix3d rotation = tilt * down;
  const Eigen::Vector3d center(2.0, -2.5, 8.0);
  return scene::Camera(k, rotation, -rotation * center);
}

// A mesh whose inner vertices are moved off the regular grid (deterministically), so the test does
// not rely on the symmetry of a regular triangulation.
scene::TriangleMesh jittered_grid(int n, double spacing) {
  scene::TriangleMesh mesh = grid_mesh(n, n, spacing);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      auto& v = mesh.vertices[static_cast<std::size_t>(j * (n + 1) + i)];
      v.x() += static_cast<float>(0.3 * spacing * std::sin(1.7 * i + 2.3 * j));
      v.y() += static_cast<float>(0.3 * spacing * std::cos(0.9 * i - 1.3 * j));
    }
  return mesh;
}

struct Fixture {
  testing::TempDir dir{"utx_mvc"};
  std::shared_ptr<scene::Scene> scene;
  SceneContext context;
  explicit Fixture(std::vector<scene::Camera> cameras) {
    std::vector<testing::PixelColour> photos(cameras.size(), [](double, double) { return Eigen::Vector3f(0.5f, 0.5f, 0.5f); });
    scene = testing::make_scene(dir.path(), cameras, photos);
    context = testing::scene_context(scene);
  }
};

const TexturePatches& run_mvc(graph::NodeHarness& harness, const Fixture& fixture, const scene::TriangleMesh& mesh,
                              TexturePatches patches) {
  harness.input("scene", fixture.context).input("tile", testing::tile_input("t", mesh, *fixture.scene));
  harness.input("patches", std::move(patches)).run();
  return harness.output<TexturePatches>("patches");
}

Eigen::Vector2d pixel_of(const scene::Camera& camera, const Eigen::Vector3f& point) {
  Eigen::Vector2d pixel;
  EXPECT_TRUE(camera.project(point.cast<double>(), pixel));
  return pixel;
}

Eigen::Vector3f linear_in_pixels(const Eigen::Vector2d& p) {
  return {static_cast<float>(0.002 * p.x() - 0.3), static_cast<float>(-0.001 * p.y() + 0.1),
          static_cast<float>(0.0005 * (p.x() + 2 * p.y()))};
}

// Sets every boundary adjustment of every patch to f(projection into the patch's photo).
void set_boundary(TexturePatches& patches, const scene::Scene& scene, const scene::TriangleMesh& mesh,
                  const std::function<Eigen::Vector3f(const Eigen::Vector2d&)>& f) {
  for (auto& patch : patches.patches)
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      if (patch.boundary[i])
        patch.adjustment[i] = f(pixel_of(scene.views[static_cast<std::size_t>(patch.view)].camera, mesh.vertices[patch.vertices[i]]));
}

void expect_linear_reproduced(const TexturePatch& patch, const scene::Camera& camera, const scene::TriangleMesh& mesh,
                              std::size_t& inner) {
  for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
    if (patch.boundary[i]) continue;
    ++inner;
    const Eigen::Vector3f expected = linear_in_pixels(pixel_of(camera, mesh.vertices[patch.vertices[i]]));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(patch.adjustment[i][c], expected[c], 1e-5) << "vertex " << patch.vertices[i];
  }
}

Labeling labels(const scene::TriangleMesh& mesh, int view) {
  Labeling labeling;
  labeling.face_view.assign(mesh.num_faces(), view);
  return labeling;
}

TEST(MeanValueInterpolation, ReproducesAFunctionLinearInTheEmbeddingExactly) {
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh mesh = jittered_grid(12, 0.4);
  TexturePatches patches = build_texture_patches(mesh, labels(mesh, 0), 1);
  set_boundary(patches, *fixture.scene, mesh, linear_in_pixels);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  const TexturePatches& out = run_mvc(harness, fixture, mesh, patches);
  EXPECT_TRUE(out.adjustments_complete);
  std::size_t inner = 0;
  expect_linear_reproduced(out.patches[0], fixture.scene->views[0].camera, mesh, inner);
  EXPECT_EQ(inner, 11u * 11u);
}

TEST(MeanValueInterpolation, LargePatchWithAThousandBoundaryVerticesKeepsLinearPrecision) {
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh mesh = jittered_grid(150, 0.033);
  TexturePatches patches = build_texture_patches(mesh, labels(mesh, 0), 1);
  set_boundary(patches, *fixture.scene, mesh, linear_in_pixels);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  std::size_t inner = 0;
  expect_linear_reproduced(run_mvc(harness, fixture, mesh, patches).patches[0], fixture.scene->views[0].camera, mesh,
                           inner);
  EXPECT_EQ(inner, 149u * 149u);
}

TEST(MeanValueInterpolation, PatchWithAHoleKeepsLinearPrecisionAndTheMaximumPrinciple) {
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh mesh = jittered_grid(10, 0.4);
  Labeling labeling = labels(mesh, 0);
  for (int j = 4; j < 6; ++j)
    for (int i = 3; i < 7; ++i) labeling.face_view[2 * (j * 10 + i)] = labeling.face_view[2 * (j * 10 + i) + 1] = kNoView;
  TexturePatches patches = build_texture_patches(mesh, labeling, 1);
  ASSERT_EQ(patches.patches.size(), 1u);
  auto registry = colour_registry();
  const scene::Camera& camera = fixture.scene->views[0].camera;

  set_boundary(patches, *fixture.scene, mesh, linear_in_pixels);
  {
    graph::NodeHarness harness(registry, "MVCInterpolate");
    std::size_t inner = 0;
    expect_linear_reproduced(run_mvc(harness, fixture, mesh, patches).patches[0], camera, mesh, inner);
    EXPECT_EQ(inner, 9u * 9u - 3u * 5u);  // the hole's 3 x 5 vertices lie on its loop or outside the patch
  }

  // Outer loop at 1, hole loop at 0: every inner value lies strictly between, and not all alike.
  auto& patch = patches.patches[0];
  for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
    const std::uint32_t v = patch.vertices[i];
    const int x = static_cast<int>(v % 11), y = static_cast<int>(v / 11);
    const bool outer = x == 0 || y == 0 || x == 10 || y == 10;
    if (patch.boundary[i]) patch.adjustment[i] = Eigen::Vector3f::Constant(outer ? 1.0f : 0.0f);
  }
  graph::NodeHarness harness(registry, "MVCInterpolate");
  const TexturePatch& out = run_mvc(harness, fixture, mesh, patches).patches[0];
  float low = 1, high = 0;
  for (std::size_t i = 0; i < out.vertices.size(); ++i) {
    if (out.boundary[i]) continue;
    EXPECT_GT(out.adjustment[i].x(), 0.0f);
    EXPECT_LT(out.adjustment[i].x(), 1.0f);
    low = std::min(low, out.adjustment[i].x());
    high = std::max(high, out.adjustment[i].x());
  }
  EXPECT_GT(high - low, 0.3f);
}

TEST(MeanValueInterpolation, SingleFacePatchKeepsItsBoundaryAdjustments) {
  Fixture fixture({tilted_camera(), tilted_camera()});
  const scene::TriangleMesh mesh = grid_mesh(3, 3, 0.5);
  Labeling labeling = labels(mesh, 0);
  labeling.face_view[8] = 1;  // the first triangle of the middle quad
  TexturePatches patches = build_texture_patches(mesh, labeling, 2);
  ASSERT_EQ(patches.patches.size(), 2u);
  const TexturePatch& single = patches.patches[1];
  ASSERT_EQ(single.faces.size(), 1u);
  EXPECT_THAT(single.boundary, ::testing::Each(1));
  set_boundary(patches, *fixture.scene, mesh, linear_in_pixels);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  const TexturePatches& out = run_mvc(harness, fixture, mesh, patches);
  EXPECT_TRUE(out.adjustments_complete);
  EXPECT_EQ(out.patches[1].adjustment, patches.patches[1].adjustment);
  std::size_t inner = 0;
  expect_linear_reproduced(out.patches[0], fixture.scene->views[0].camera, mesh, inner);
  EXPECT_EQ(inner, 1u);  // 3 of the 4 grid-inner vertices touch the single face
}

TEST(MeanValueInterpolation, BoundaryVerticesWithoutATargetAreFilledFromTheirNeighbours) {
  // VertexAdjust clears the flag of boundary vertices it found no colour target for; what they
  // hold must not leak into the result, and a constant is reproduced exactly there too.
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh mesh = jittered_grid(12, 0.4);
  TexturePatches patches = build_texture_patches(mesh, labels(mesh, 0), 1);
  const Eigen::Vector3f constant(0.05f, -0.02f, 0.01f);
  set_boundary(patches, *fixture.scene, mesh, [&](const Eigen::Vector2d&) { return constant; });
  TexturePatch& patch = patches.patches[0];
  std::vector<std::size_t> freed;
  for (std::size_t i = 0, k = 0; i < patch.vertices.size(); ++i)
    if (patch.boundary[i] && k++ % 3 == 0) {
      patch.boundary[i] = 0;
      patch.adjustment[i] = Eigen::Vector3f::Constant(5.0f);
      freed.push_back(i);
    }
  ASSERT_GT(freed.size(), 10u);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  const TexturePatches& out = run_mvc(harness, fixture, mesh, patches);
  for (std::size_t i = 0; i < patch.vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.patches[0].adjustment[i][c], constant[c], 1e-5) << "vertex " << i;
}

TEST(MeanValueInterpolation, PatchWithoutAnyGivenVertexStaysAtZero) {
  Fixture fixture({tilted_camera(), tilted_camera()});
  const scene::TriangleMesh mesh = grid_mesh(3, 3, 0.5);
  Labeling labeling = labels(mesh, 0);
  labeling.face_view[8] = 1;
  TexturePatches patches = build_texture_patches(mesh, labeling, 2);
  ASSERT_EQ(patches.patches.size(), 2u);
  set_boundary(patches, *fixture.scene, mesh, linear_in_pixels);
  TexturePatch& single = patches.patches[1];
  std::fill(single.boundary.begin(), single.boundary.end(), 0);
  std::fill(single.adjustment.begin(), single.adjustment.end(), Eigen::Vector3f::Constant(1.0f));
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  const TexturePatches& out = run_mvc(harness, fixture, mesh, patches);
  EXPECT_THAT(out.patches[1].adjustment, ::testing::Each(Eigen::Vector3f::Zero()));
  std::size_t inner = 0;
  expect_linear_reproduced(out.patches[0], fixture.scene->views[0].camera, mesh, inner);
}

TEST(MeanValueInterpolation, CompleteInputPassesThroughUnchanged) {
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh mesh = grid_mesh(3, 3, 0.5);
  TexturePatches patches = build_texture_patches(mesh, labels(mesh, 0), 1);
  for (auto& a : patches.patches[0].adjustment) a = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  patches.adjustments_complete = true;
  const graph::Packet packet = graph::Packet::make(patches);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  harness.input("scene", fixture.context).input("tile", testing::tile_input("t", mesh, *fixture.scene));
  harness.input("patches", packet).run();
  EXPECT_EQ(harness.output_packet("patches").ptr<TexturePatches>(), packet.ptr<TexturePatches>());
}

TEST(MeanValueInterpolation, RejectsPatchesOfAnotherMesh) {
  Fixture fixture({tilted_camera()});
  const scene::TriangleMesh small = grid_mesh(2, 2, 0.5), large = grid_mesh(3, 3, 0.5);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "MVCInterpolate");
  EXPECT_THAT([&] { run_mvc(harness, fixture, small, build_texture_patches(large, labels(large, 0), 1)); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("patch 0 names face 8, but the tile mesh has 8 faces")));
}

// VertexAdjust + MVCInterpolate: photos that differ by constant offsets end up on one colour
// (ground + mean offset) everywhere, inner vertices included.
TEST(GlobalReferenceWithMvc, ConstantOffsetsAreRemovedEverywhere) {
  testing::TempDir dir("utx_mvc");
  const std::vector<scene::Camera> cameras = {testing::down_camera(257, 257, 50, {2, 2, 10}),
                                              testing::down_camera(257, 257, 50, {2.4, 2, 10})};
  const std::vector<Eigen::Vector3f> offsets = {{0, 0, 0}, {0.2f, -0.1f, 0.1f}};
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < 2; ++k)
    photos.push_back(testing::photo_of_plane(cameras[k], [o = offsets[k]](double x, double y) {
      return Eigen::Vector3f(Eigen::Vector3f(0.3f + 0.05f * x, 0.4f, 0.5f - 0.02f * y) + o);
    }));
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(6, 6, 0.5, {0.5, 0.5});
  Labeling labeling = labels(mesh, 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if ((f / 2) % 6 >= 3) labeling.face_view[f] = 1;
  const TileInput tile = testing::tile_input("t", mesh, *scene);

  auto registry = colour_registry();
  graph::NodeHarness adjust(registry, "VertexAdjust");
  adjust.param("pinned", "patch_borders");  // the paper's split: targets on patch borders, MVC inside
  adjust.input("scene", context).input("tile", tile).input("candidates", testing::all_see(mesh, {0, 1}));
  adjust.input("labeling", labeling).run();
  graph::NodeHarness mvc(registry, "MVCInterpolate");
  mvc.input("scene", context).input("tile", tile).input("patches", adjust.output_packet("patches")).run();
  const auto& out = mvc.output<TexturePatches>("patches");
  ASSERT_EQ(out.patches.size(), 2u);
  const Eigen::Vector3f mean_offset = 0.5f * (offsets[0] + offsets[1]);
  std::size_t inner = 0;
  for (const auto& patch : out.patches) {
    const Eigen::Vector3f expected = mean_offset - offsets[static_cast<std::size_t>(patch.view)];
    for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
      inner += !patch.boundary[i];
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(patch.adjustment[i][c], expected[c], 2e-5);
    }
  }
  EXPECT_GT(inner, 0u);
  EXPECT_EQ(mvc.stats().count("patch_seam"), 0u);  // off by default: it reads photos again

  // The patch-seam stat: the photos' offset difference (|(0.2, -0.1, 0.1)| = 0.245) before, ~0 after.
  graph::NodeHarness measured(registry, "MVCInterpolate");
  measured.param("measure_patch_seams", true);
  measured.input("scene", context).input("tile", tile).input("patches", adjust.output_packet("patches")).run();
  EXPECT_NEAR(measured.stats().at("patch_seam_unadjusted"), 0.245, 0.01);
  EXPECT_LT(measured.stats().at("patch_seam"), 0.005);
  EXPECT_GT(measured.stats().at("patch_seam_samples"), 10.0);
}

}  // namespace
}  // namespace utx::nodes
