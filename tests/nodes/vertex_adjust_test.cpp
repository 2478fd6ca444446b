#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/common/labeling.h"
#include "nodes/common/seam_measure.h"
#include "nodes/common/texture_patches.h"
#include "nodes/vertex_adjust/global_reference.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "nodes/vertex_adjust/pinned_vertices.h"
#include "nodes/vertex_adjust/register.h"
#include "nodes/vertex_adjust/testing/colour_test_scene.h"

namespace utx::nodes {
namespace {

using testing::all_see;
using testing::down_camera;
using testing::grid_mesh;
using testing::photo_of_plane;

// 5 pixels per world unit at height 10; principal point on a pixel centre, so integer world
// coordinates of a camera centred at integer / 0.2-multiple positions project onto pixel centres.
scene::Camera camera_at(double x, double y) { return down_camera(257, 257, 50.0, {x, y, 10.0}); }

graph::Registry colour_registry() {
  graph::Registry registry;
  register_vertex_adjust(registry);
  return registry;
}

// A smooth, linear painting of the ground plane.
Eigen::Vector3f ground(double x, double y) {
  return {static_cast<float>(0.1 + 0.05 * x), static_cast<float>(0.2 + 0.03 * y),
          static_cast<float>(0.3 + 0.01 * (x + y))};
}

testing::PixelColour ground_with_offset(const scene::Camera& camera, Eigen::Vector3f offset) {
  return photo_of_plane(camera, [offset](double x, double y) { return Eigen::Vector3f(ground(x, y) + offset); });
}

Labeling split_labeling(const scene::TriangleMesh& mesh, int nx, int left_view, int right_view) {
  Labeling labeling;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const int column = static_cast<int>((f / 2) % static_cast<std::size_t>(nx));
    labeling.face_view.push_back(column < nx / 2 ? left_view : right_view);
  }
  return labeling;
}

Labeling uniform_labeling(const scene::TriangleMesh& mesh, int view) {
  Labeling labeling;
  labeling.face_view.assign(mesh.num_faces(), view);
  return labeling;
}

const TexturePatches& run_adjust(graph::NodeHarness& harness, const SceneContext& context, const TileInput& tile,
                                 const Candidates& candidates, const Labeling& labeling) {
  harness.input("scene", context).input("tile", tile).input("candidates", candidates).input("labeling", labeling);
  harness.run();
  return harness.output<TexturePatches>("patches");
}

Eigen::Vector3f adjustment_of(const TexturePatch& patch, std::uint32_t vertex) {
  const auto i = patch.local_index(vertex);
  EXPECT_GE(i, 0) << "vertex " << vertex << " not in patch";
  return patch.adjustment[static_cast<std::size_t>(i)];
}

void expect_near(const Eigen::Vector3f& actual, const Eigen::Vector3f& expected, float tolerance) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << "channel " << c;
}

TEST(PatchBuilder, BoundaryIsWherePatchesMeetAndTheMeshEnds) {
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TexturePatches patches = build_texture_patches(mesh, split_labeling(mesh, 4, 0, 1), 2);
  ASSERT_EQ(patches.patches.size(), 2u);
  auto vertex = [](int i, int j) { return static_cast<std::uint32_t>(j * 5 + i); };
  const std::set<std::uint32_t> left_inner = {vertex(1, 1), vertex(1, 2), vertex(1, 3)};
  const std::set<std::uint32_t> right_inner = {vertex(3, 1), vertex(3, 2), vertex(3, 3)};
  for (int p = 0; p < 2; ++p) {
    const TexturePatch& patch = patches.patches[p];
    EXPECT_EQ(patch.faces.size(), 16u);
    EXPECT_EQ(patch.vertices.size(), 15u);
    const auto& inner = p == 0 ? left_inner : right_inner;
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      EXPECT_EQ(patch.boundary[i] == 0, inner.contains(patch.vertices[i])) << "patch " << p << " vertex " << patch.vertices[i];
  }
  EXPECT_EQ(patches.patches[0].view, 0);
  EXPECT_EQ(patches.patches[1].view, 1);
}

TEST(PatchBuilder, SameViewButNotEdgeConnectedMakesTwoPatchesAndUntexturedFacesNone) {
  const scene::TriangleMesh mesh = grid_mesh(3, 1, 1.0);
  Labeling labeling;
  labeling.face_view = {0, 0, kNoView, kNoView, 0, 0};
  const TexturePatches patches = build_texture_patches(mesh, labeling, 1);
  ASSERT_EQ(patches.patches.size(), 2u);
  EXPECT_THAT(patches.patches[0].faces, ::testing::ElementsAre(0u, 1u));
  EXPECT_THAT(patches.patches[1].faces, ::testing::ElementsAre(4u, 5u));
  EXPECT_EQ(patches.face_patch[2], UINT32_MAX);
}

TEST(PatchBuilder, RejectsLabelingOfAnotherMesh) {
  const scene::TriangleMesh mesh = grid_mesh(2, 2, 1.0);
  Labeling labeling;
  labeling.face_view.assign(3, 0);
  EXPECT_THAT([&] { build_texture_patches(mesh, labeling, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("labeling has 3 faces but the tile mesh has 8")));
  labeling.face_view.assign(8, 4);
  EXPECT_THAT([&] { build_texture_patches(mesh, labeling, 2); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("face 0 names view 4")));
}

TEST(GlobalReference, BoundaryTargetIsMeanOfCandidateWindowsAtColmapPixelCentres) {
  // View 0 is a ramp in pixel coordinates, view 1 a constant: the target is their mean. The second
  // camera position puts every projection a quarter pixel left of a pixel centre, so the window
  // must be centred on the pixel that contains the projection.
  const Eigen::Vector3f constant(0.6f, 0.1f, 0.3f);
  auto ramp = [](double x, double y) { return Eigen::Vector3f(x / 257.0, y / 257.0, 0.25f); };
  auto flat = [constant](double, double) { return constant; };
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const Candidates candidates = all_see(mesh, {0, 1});
  for (const Eigen::Vector2d& centre : {Eigen::Vector2d(2, 2), Eigen::Vector2d(2.05, 1.95)}) {
    testing::TempDir dir("utx_colour");
    const scene::Camera camera = camera_at(centre.x(), centre.y());
    auto scene = testing::make_scene(dir.path(), {camera, camera}, {ramp, flat});
    const SceneContext context = testing::scene_context(scene);
    const TileInput tile = testing::tile_input("t", mesh, *scene);
    for (int window : {1, 5}) {
      auto registry = colour_registry();
      graph::NodeHarness harness(registry, "VertexAdjust");
      harness.param("window", window).param("footprint", std::string("pixels"));
      const TexturePatches& patches = run_adjust(harness, context, tile, candidates, uniform_labeling(mesh, 1));
      ASSERT_EQ(patches.patches.size(), 1u);
      EXPECT_FALSE(patches.adjustments_complete);
      const TexturePatch& patch = patches.patches[0];
      for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
        const Eigen::Vector3f& p = mesh.vertices[patch.vertices[i]];
        if (!patch.boundary[i]) {
          expect_near(patch.adjustment[i], Eigen::Vector3f::Zero(), 0);  // left to MVCInterpolate
          continue;
        }
        // (X, Y) projects to (5 (X - cx) + 128.5, -5 (Y - cy) + 128.5); the window's centre is the
        // centre of the pixel containing it.
        const double u = 5.0 * (p.x() - centre.x()) + 128.5, v = -5.0 * (p.y() - centre.y()) + 128.5;
        const Eigen::Vector3f ramp_at_pixel(static_cast<float>((std::floor(u) + 0.5) / 257.0),
                                            static_cast<float>((std::floor(v) + 0.5) / 257.0), 0.25f);
        expect_near(patch.adjustment[i], 0.5f * (ramp_at_pixel - constant), 2e-6f);
      }
    }
  }
}

// A near and a far photo of the same ground, dark left of x = 1.5 and light right of it, without
// any exposure difference: the right adjustment is zero everywhere. Five far pixels span 4 units
// and mix both sides at the vertices next to the edge; the surface square there spans 1 unit in
// both photos and stays on one side, up to the far photo's own blur (its pixels are 0.8 units).
TEST(GlobalReference, SurfaceWindowsAverageTheSameGroundInNearAndFarPhotos) {
  auto edge = [](double x, double) { return Eigen::Vector3f::Constant(x < 1.5 ? 0.2f : 0.8f); };
  const scene::Camera near_camera = down_camera(257, 257, 50.0, {2, 2, 10});  // 5 px per unit
  const scene::Camera far_camera = down_camera(257, 257, 50.0, {2, 2, 40});   // 1.25 px per unit
  testing::TempDir dir("utx_colour");
  auto scene = testing::make_scene(dir.path(), {near_camera, far_camera},
                                   {photo_of_plane(near_camera, edge), photo_of_plane(far_camera, edge)});
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  const Candidates candidates = all_see(mesh, {0, 1});
  auto largest_adjustment_beside_edge = [&](const std::string& footprint) {
    auto registry = colour_registry();
    graph::NodeHarness harness(registry, "VertexAdjust");
    harness.param("footprint", footprint);
    const TexturePatch& patch = run_adjust(harness, context, tile, candidates, uniform_labeling(mesh, 0)).patches.at(0);
    float largest = 0;
    for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
      const Eigen::Vector3f& p = mesh.vertices[patch.vertices[i]];
      if (patch.boundary[i] && (p.x() == 1.0f || p.x() == 2.0f)) largest = std::max(largest, patch.adjustment[i].cwiseAbs().maxCoeff());
    }
    return largest;
  };
  const float pixels = largest_adjustment_beside_edge("pixels");
  const float surface = largest_adjustment_beside_edge("surface");
  EXPECT_GT(pixels, 0.1f);  // the far photo's five pixels reach across the edge
  EXPECT_LT(surface, 0.5f * pixels) << "pixels " << pixels << ", surface " << surface;  // measured: 0.047, 0.12
}

// Photo 1 is exposed 1.5x brighter than photo 0; the patch uses photo 1. An adjustment measured
// on bright ground must also fit darker ground of the same photo (what MVCInterpolate spreads it
// over): as a gain it does, as an offset it overshoots.
TEST(GlobalReference, GainMeasuredOnBrightGroundAlsoFitsDarkGround) {
  const scene::Camera camera = camera_at(2, 2);
  auto bright = [](double, double) { return Eigen::Vector3f(0.4f, 0.5f, 0.6f); };
  auto brighter = [&](double x, double y) { return Eigen::Vector3f(1.5f * bright(x, y)); };
  testing::TempDir dir("utx_colour");
  auto scene = testing::make_scene(dir.path(), {camera, camera},
                                   {photo_of_plane(camera, bright), photo_of_plane(camera, brighter)});
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  const Eigen::Vector3f dark_truth(0.05f, 0.08f, 0.1f);                  // as photo 0 shows it
  const Eigen::Vector3f dark_in_photo1 = 1.5f * dark_truth;               // what the patch's photo shows
  const Eigen::Vector3f dark_target = 0.5f * (dark_truth + dark_in_photo1);  // the mean of the two photos
  for (const std::string model : {"gain", "offset"}) {
    auto registry = colour_registry();
    graph::NodeHarness harness(registry, "VertexAdjust");
    harness.param("model", model);
    const TexturePatches& patches = run_adjust(harness, context, tile, all_see(mesh, {0, 1}), uniform_labeling(mesh, 1));
    EXPECT_EQ(patches.model, model == "gain" ? AdjustmentModel::LogGain : AdjustmentModel::Offset);
    const TexturePatch& patch = patches.patches.at(0);
    const Eigen::Vector3f corrected = apply_adjustment(dark_in_photo1, adjustment_of(patch, 0), patches.model);
    const float error = (corrected - dark_target).cwiseAbs().maxCoeff();
    if (model == "gain") EXPECT_LT(error, 0.01f) << corrected.transpose();
    else EXPECT_GT(error, 0.1f) << corrected.transpose();  // the offset of bright ground: -0.25 * bright
  }
}

TEST(GlobalReference, TwoTilesSharingABorderVertexGetTheSameTarget) {
  testing::TempDir dir("utx_colour");
  const std::vector<scene::Camera> cameras = {camera_at(2, 1), camera_at(2.4, 1.2), camera_at(1.6, 0.8)};
  const std::vector<Eigen::Vector3f> offsets = {{0, 0, 0}, {0.1f, 0.05f, -0.05f}, {0.2f, -0.1f, 0.1f}};
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < 3; ++k) photos.push_back(ground_with_offset(cameras[k], offsets[k]));
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  const SceneContext context = testing::scene_context(scene);
  // Tile A covers [0, 2] x [0, 2] in view 0, tile B [2, 4] x [0, 2] in view 1: they share x = 2.
  const scene::TriangleMesh mesh_a = grid_mesh(2, 2, 1.0, {0, 0});
  const scene::TriangleMesh mesh_b = grid_mesh(2, 2, 1.0, {2, 0});
  const TileInput tile_a = testing::tile_input("a", mesh_a, *scene), tile_b = testing::tile_input("b", mesh_b, *scene);

  auto registry = colour_registry();
  graph::NodeHarness harness_a(registry, "VertexAdjust"), harness_b(registry, "VertexAdjust");
  const TexturePatches& a = run_adjust(harness_a, context, tile_a, all_see(mesh_a, {0, 1, 2}), uniform_labeling(mesh_a, 0));
  const TexturePatches& b = run_adjust(harness_b, context, tile_b, all_see(mesh_b, {0, 1, 2}), uniform_labeling(mesh_b, 1));

  const Eigen::Vector3f mean_offset = (offsets[0] + offsets[1] + offsets[2]) / 3.0f;
  for (int j = 0; j <= 2; ++j) {
    const std::uint32_t in_a = static_cast<std::uint32_t>(j * 3 + 2), in_b = static_cast<std::uint32_t>(j * 3);
    ASSERT_EQ(mesh_a.vertices[in_a], mesh_b.vertices[in_b]);
    // Photo colour + adjustment = ground + mean offset in both tiles, whichever photo each uses.
    const Eigen::Vector3f target_a = offsets[0] + adjustment_of(a.patches[0], in_a);
    const Eigen::Vector3f target_b = offsets[1] + adjustment_of(b.patches[0], in_b);
    expect_near(target_a, mean_offset, 2e-6f);
    expect_near(target_b, mean_offset, 2e-6f);
  }
}

TEST(GlobalReference, BandSharedWithANeighbourTileIsPinnedToTheTargetInBothTiles) {
  testing::TempDir dir("utx_colour");
  const std::vector<scene::Camera> cameras = {camera_at(2, 1), camera_at(3, 1)};
  const std::vector<Eigen::Vector3f> offsets = {{0, 0, 0}, {0.1f, 0.05f, -0.05f}};
  auto scene = testing::make_scene(dir.path(), cameras,
                                   {ground_with_offset(cameras[0], offsets[0]), ground_with_offset(cameras[1], offsets[1])});
  // Tile A covers [0, 3] x [0, 2] in view 0, tile B [2, 5] x [0, 2] in view 1: both hold [2, 3].
  const scene::TriangleMesh mesh_a = grid_mesh(3, 2, 1.0, {0, 0});
  const scene::TriangleMesh mesh_b = grid_mesh(3, 2, 1.0, {2, 0});
  for (const auto& [id, mesh] : {std::pair{"a", &mesh_a}, std::pair{"b", &mesh_b}}) {
    scene::Tile tile;
    tile.id = id;
    for (const auto& v : mesh->vertices) tile.box.extend(v.cast<double>());
    scene->tiles.push_back(tile);
  }
  const SceneContext context = testing::scene_context(scene);
  const TileInput tile_a = testing::tile_input("a", mesh_a, *scene), tile_b = testing::tile_input("b", mesh_b, *scene);
  const Eigen::Vector3f mean_offset = (offsets[0] + offsets[1]) / 2.0f;

  for (const bool pin : {true, false}) {
    SCOPED_TRACE(pin ? "tile_band" : "patch_borders");
    auto registry = colour_registry();
    graph::NodeHarness harness_a(registry, "VertexAdjust"), harness_b(registry, "VertexAdjust");
    for (graph::NodeHarness* h : {&harness_a, &harness_b})
      h->param("pinned", pin ? "tile_band" : "patch_borders").param("band_margin", 0.0);
    const TexturePatch& a = run_adjust(harness_a, context, tile_a, all_see(mesh_a, {0, 1}), uniform_labeling(mesh_a, 0)).patches.at(0);
    const TexturePatch& b = run_adjust(harness_b, context, tile_b, all_see(mesh_b, {0, 1}), uniform_labeling(mesh_b, 1)).patches.at(0);
    // The middle row (y = 1), whose vertices do not lie on a mesh border in y. x = 2 is inside both
    // meshes, on neither mesh border, but in the band the two tiles share.
    const std::uint32_t a_at_2 = 4 + 2, b_at_2 = 4, b_at_3 = 4 + 1, a_at_1 = 4 + 1;
    ASSERT_EQ(mesh_a.vertices[a_at_2], mesh_b.vertices[b_at_2]);
    EXPECT_EQ(a.boundary[static_cast<std::size_t>(a.local_index(a_at_2))], pin ? 1 : 0);
    EXPECT_EQ(b.boundary[static_cast<std::size_t>(b.local_index(b_at_3))], pin ? 1 : 0);
    if (pin) {  // photo colour + adjustment = ground + mean offset in both tiles
      expect_near(offsets[0] + adjustment_of(a, a_at_2), mean_offset, 2e-6f);
      expect_near(offsets[1] + adjustment_of(b, b_at_2), mean_offset, 2e-6f);
      expect_near(offsets[1] + adjustment_of(b, b_at_3), mean_offset, 2e-6f);
    }
    // x = 1 lies in tile A alone: left to interpolation either way.
    EXPECT_EQ(a.boundary[static_cast<std::size_t>(a.local_index(a_at_1))], 0);
  }
  // A margin of 1.5 reaches x = 1, 1 from tile B's box, but not x = 0.
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust");
  harness.param("band_margin", 1.5);
  const TexturePatch& a = run_adjust(harness, context, tile_a, all_see(mesh_a, {0, 1}), uniform_labeling(mesh_a, 0)).patches.at(0);
  EXPECT_EQ(a.boundary[static_cast<std::size_t>(a.local_index(4 + 1))], 1);
  expect_near(offsets[0] + adjustment_of(a, 4 + 1), mean_offset, 2e-6f);
}

TEST(GlobalReference, PinnedAllGivesEveryVertexItsTarget) {
  testing::TempDir dir("utx_colour");
  const std::vector<scene::Camera> cameras = {camera_at(2, 2), camera_at(2.4, 1.6)};
  const std::vector<Eigen::Vector3f> offsets = {{0, 0, 0}, {0.1f, 0.05f, -0.05f}};
  auto scene = testing::make_scene(dir.path(), cameras,
                                   {ground_with_offset(cameras[0], offsets[0]), ground_with_offset(cameras[1], offsets[1])});
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust");
  harness.param("pinned", "all");
  const TexturePatch& patch = run_adjust(harness, context, tile, all_see(mesh, {0, 1}), uniform_labeling(mesh, 1)).patches.at(0);
  const Eigen::Vector3f mean_offset = (offsets[0] + offsets[1]) / 2.0f;
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) {
    EXPECT_EQ(patch.boundary[static_cast<std::size_t>(patch.local_index(v))], 1) << "vertex " << v;
    expect_near(offsets[1] + adjustment_of(patch, v), mean_offset, 2e-6f);
  }
}

TEST(NoAdjustment, AllZeroAndComplete) {
  testing::TempDir dir("utx_colour");
  auto scene = testing::make_scene(dir.path(), {camera_at(2, 2), camera_at(2.4, 2)},
                                   {ground_with_offset(camera_at(2, 2), {0, 0, 0}),
                                    ground_with_offset(camera_at(2.4, 2), {0.3f, 0.3f, 0.3f})});
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust", "none");
  harness.input("scene", testing::scene_context(scene)).input("tile", testing::tile_input("t", mesh, *scene));
  harness.input("labeling", split_labeling(mesh, 4, 0, 1)).run();
  const auto& patches = harness.output<TexturePatches>("patches");
  EXPECT_TRUE(patches.adjustments_complete);
  ASSERT_EQ(patches.patches.size(), 2u);
  for (const auto& patch : patches.patches)
    for (const auto& a : patch.adjustment) EXPECT_EQ(a, Eigen::Vector3f::Zero());
}

TEST(TileLeveling, RemovesAConstantOffsetBetweenTwoPatches) {
  testing::TempDir dir("utx_colour");
  // The two cameras differ by whole pixels, so both see every point at the same sub-pixel phase.
  const std::vector<scene::Camera> cameras = {camera_at(2, 2), camera_at(2.4, 2)};
  const Eigen::Vector3f offset(0.2f, 0.1f, -0.1f);
  auto scene = testing::make_scene(dir.path(), cameras,
                                   {ground_with_offset(cameras[0], {0, 0, 0}), ground_with_offset(cameras[1], offset)});
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  const Labeling labeling = split_labeling(mesh, 4, 0, 1);

  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust", "tile_leveling");
  harness.input("scene", context).input("tile", tile).input("labeling", labeling).run();
  const auto& patches = harness.output<TexturePatches>("patches");
  EXPECT_TRUE(patches.adjustments_complete);
  ASSERT_EQ(patches.patches.size(), 2u);
  // A constant offset is removed by constant adjustments: every vertex of a patch moves alike.
  const Eigen::Vector3f left = patches.patches[0].adjustment[0], right = patches.patches[1].adjustment[0];
  for (const auto& a : patches.patches[0].adjustment) expect_near(a, left, 1e-4f);
  for (const auto& a : patches.patches[1].adjustment) expect_near(a, right, 1e-4f);
  expect_near(left - right, offset, 1e-4f);

  const PatchSeamMeasure after = measure_patch_seams(*scene, *context.images, mesh, patches);
  EXPECT_EQ(after.seam_edges, 4u);  // the vertical edges on x = 2
  EXPECT_NEAR(after.mean_unadjusted, offset.norm(), 1e-5);
  EXPECT_LT(after.mean_difference, 1e-4);
}

TEST(SeamMeasure, UnadjustedSeamIsThePhotosOffset) {
  testing::TempDir dir("utx_colour");
  const std::vector<scene::Camera> cameras = {camera_at(2, 2), camera_at(2.4, 2)};
  const Eigen::Vector3f offset(0.3f, 0.0f, 0.4f);
  auto scene = testing::make_scene(dir.path(), cameras,
                                   {ground_with_offset(cameras[0], {0, 0, 0}), ground_with_offset(cameras[1], offset)});
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  TexturePatches patches = build_texture_patches(mesh, split_labeling(mesh, 4, 0, 1), 2);
  scene::ImageStore images;
  const PatchSeamMeasure none = measure_patch_seams(*scene, images, mesh, patches);
  EXPECT_NEAR(none.mean_difference, 0.5, 1e-5);  // |(0.3, 0, 0.4)|
  // Adding the offset to the left patch closes the seam.
  for (auto& a : patches.patches[0].adjustment) a = offset;
  EXPECT_NEAR(measure_patch_seams(*scene, images, mesh, patches).mean_difference, 0.0, 1e-5);
}

TEST(GlobalReference, BoundaryVertexWithoutCandidatesIsLeftToInterpolation) {
  // Keeping such a vertex at zero pinned its patch to the raw photo colour beside vertices pulled
  // to the target; clearing its flag lets MVCInterpolate fill it from its neighbours.
  testing::TempDir dir("utx_colour");
  const std::vector<scene::Camera> cameras = {camera_at(2, 2), camera_at(2.2, 2.1)};
  auto flat = [](float v) { return [v](double, double) { return Eigen::Vector3f(v, v, v); }; };
  auto scene = testing::make_scene(dir.path(), cameras, {flat(0.3f), flat(0.5f)});
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  Candidates candidates = all_see(mesh, {0, 1});
  const std::uint32_t blind = 0;  // a corner vertex, on the patch boundary
  Candidates without;
  without.face_offsets = candidates.face_offsets;
  without.entries = candidates.entries;
  without.vertex_offsets.push_back(0);
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) {
    if (v != blind)
      for (std::uint32_t view : candidates.of_vertex(v)) without.vertex_views.push_back(view);
    without.vertex_offsets.push_back(static_cast<std::uint32_t>(without.vertex_views.size()));
  }
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust");
  const TexturePatches& patches = run_adjust(harness, context, tile, without, uniform_labeling(mesh, 0));
  ASSERT_EQ(patches.patches.size(), 1u);
  const TexturePatch& patch = patches.patches[0];
  std::size_t given = 0;
  for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
    const bool on_border = mesh.vertices[patch.vertices[i]].x() == 0 || mesh.vertices[patch.vertices[i]].y() == 0 ||
                           mesh.vertices[patch.vertices[i]].x() == 4 || mesh.vertices[patch.vertices[i]].y() == 4;
    if (patch.vertices[i] == blind) {
      EXPECT_EQ(patch.boundary[i], 0) << "the vertex without candidates must be left to MVCInterpolate";
      expect_near(patch.adjustment[i], Eigen::Vector3f::Zero(), 0);
    } else if (on_border) {
      EXPECT_EQ(patch.boundary[i], 1) << "vertex " << patch.vertices[i];
      expect_near(patch.adjustment[i], Eigen::Vector3f::Constant(0.1f), 1e-5);  // mean 0.4 - own 0.3
      ++given;
    }
  }
  EXPECT_EQ(given, 15u);
}

TEST(GlobalReference, SameResultWhateverTheThreadCount) {
  testing::TempDir dir("utx_colour");
  std::vector<scene::Camera> cameras;
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < 4; ++k) {
    cameras.push_back(down_camera(300, 300, 40.0, {3.0 + 0.37 * k, 2.5 - 0.21 * k, 9.0 + k}));
    photos.push_back(photo_of_plane(cameras.back(), [k](double x, double y) {
      return Eigen::Vector3f(0.5f + 0.4f * std::sin(x * 3.1 + k), 0.5f + 0.4f * std::cos(y * 2.3 - k), 0.1f * k);
    }));
  }
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(24, 20, 0.25);
  Labeling labeling;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) labeling.face_view.push_back(static_cast<int>((f * 7 / 13) % 4));
  const TileInput tile = testing::tile_input("t", mesh, *scene);
  const Candidates candidates = all_see(mesh, {0, 1, 2, 3});

  auto registry = colour_registry();
  auto run_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    graph::NodeHarness harness(registry, "VertexAdjust");
    return run_adjust(harness, context, tile, candidates, labeling);
  };
  const TexturePatches one = run_with(1), many = run_with(8);
  ASSERT_EQ(one.patches.size(), many.patches.size());
  ASSERT_GT(one.patches.size(), 10u);
  std::size_t nonzero = 0;
  for (std::size_t p = 0; p < one.patches.size(); ++p) {
    ASSERT_EQ(one.patches[p].adjustment.size(), many.patches[p].adjustment.size());
    for (std::size_t i = 0; i < one.patches[p].adjustment.size(); ++i) {
      EXPECT_EQ(one.patches[p].adjustment[i], many.patches[p].adjustment[i]);
      nonzero += one.patches[p].adjustment[i] != Eigen::Vector3f::Zero();
    }
  }
  EXPECT_GT(nonzero, 100u);
}

TEST(GlobalReference, SameResultWhateverTheBatchOfWindowRequests) {
  testing::TempDir dir("utx_colour");
  std::vector<scene::Camera> cameras;
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < 5; ++k) {
    cameras.push_back(down_camera(300, 300, 40.0, {3.0 + 0.29 * k, 2.5 - 0.17 * k, 9.0 + 0.5 * k}));
    photos.push_back(photo_of_plane(cameras.back(), [k](double x, double y) {
      return Eigen::Vector3f(0.5f + 0.4f * std::sin(x * 2.7 + k), 0.5f + 0.4f * std::cos(y * 1.9 - k), 0.2f);
    }));
  }
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  const SceneContext context = testing::scene_context(scene);
  const scene::TriangleMesh mesh = grid_mesh(20, 16, 0.25);
  Labeling labeling;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) labeling.face_view.push_back(static_cast<int>((f * 5 / 11) % 5));
  const Candidates candidates = all_see(mesh, {0, 1, 2, 3, 4});

  auto adjust_with_batch = [&](std::size_t requests_per_batch) {
    TexturePatches patches = build_texture_patches(mesh, labeling, scene->views.size());
    GlobalReferenceOptions options;
    options.requests_per_batch = requests_per_batch;
    const std::vector<std::uint8_t> every_vertex(mesh.num_vertices(), 1);
    pin_vertices(every_vertex, patches);
    adjust_boundaries_to_global_reference(*scene, *context.images, mesh, candidates, options, patches);
    return patches;
  };
  // One view per batch, a few views per batch (cut inside no view), and everything at once.
  const TexturePatches whole = adjust_with_batch(std::size_t{1} << 30);
  std::size_t nonzero = 0;
  for (const std::size_t batch : {std::size_t{1}, std::size_t{700}}) {
    const TexturePatches batched = adjust_with_batch(batch);
    ASSERT_EQ(whole.patches.size(), batched.patches.size());
    for (std::size_t p = 0; p < whole.patches.size(); ++p) {
      EXPECT_EQ(whole.patches[p].boundary, batched.patches[p].boundary) << "batch " << batch << ", patch " << p;
      ASSERT_EQ(whole.patches[p].adjustment.size(), batched.patches[p].adjustment.size());
      for (std::size_t i = 0; i < whole.patches[p].adjustment.size(); ++i) {
        EXPECT_EQ(whole.patches[p].adjustment[i], batched.patches[p].adjustment[i]) << "batch " << batch;
        nonzero += whole.patches[p].adjustment[i] != Eigen::Vector3f::Zero();
      }
    }
  }
  EXPECT_GT(nonzero, 100u);
}

TEST(GlobalReference, RejectsCandidatesOfAnotherMesh) {
  testing::TempDir dir("utx_colour");
  auto scene = testing::make_scene(dir.path(), {camera_at(2, 2)}, {ground_with_offset(camera_at(2, 2), {0, 0, 0})});
  const scene::TriangleMesh mesh = grid_mesh(4, 4, 1.0);
  auto registry = colour_registry();
  graph::NodeHarness harness(registry, "VertexAdjust");
  EXPECT_THAT([&] { run_adjust(harness, testing::scene_context(scene), testing::tile_input("t", mesh, *scene),
                               all_see(grid_mesh(2, 2, 1.0), {0}), uniform_labeling(mesh, 0)); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("candidates cover 9 vertices but the tile mesh has 25")));
}

}  // namespace
}  // namespace utx::nodes
