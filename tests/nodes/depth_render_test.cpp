#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "graph/harness.h"
#include "nodes/coarse_visibility/testing/visibility_test_scene.h"
#include "nodes/common/depth_maps.h"
#include "tests/nodes/visibility_registry.h"

namespace utx::nodes {
namespace {

using testing::box;
using testing::horizontal_plane;
using testing::look_at;

graph::Registry& registry() { return visibility_registry(); }

// Depth-map value at the depth-map pixel containing the projection of `world`.
float depth_at(const DepthMaps& maps, const scene::Camera& camera, std::uint32_t view, const Eigen::Vector3d& world) {
  Eigen::Vector2d pixel;
  EXPECT_TRUE(camera.project(world, pixel));
  const Eigen::Vector2d q = pixel.cwiseProduct(maps.views[view].scale);
  const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
  const scene::ImageRegion r = maps.read(view, scene::PixelRect{x, y, x + 1, y + 1});
  return *r.pixel(x, y);
}

// Two overlapping tiles seen from straight above at height 8: ground at z = 0 (tile a) and a
// plateau at z = 1 (tile b) over x in [3, 8]. The map holds the nearer surface where they overlap.
struct TwoTiles {
  testing::TestScene scene;
  scene::Camera camera = look_at({4, 0, 8}, {4, 0, 0});
  TwoTiles() {
    scene.add_view("top", camera);
    scene.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 8), box(0, -2, -1, 4, 2, 1));
    scene.add_tile("b", horizontal_plane(3, 8, -2, 2, 1, 8), box(4, -2, -1, 8, 2, 2));
  }
};

TEST(DepthRender, KeepsNearestSurfaceOverAllTilesAndInfWhereEmpty) {
  TwoTiles t;
  graph::NodeHarness h(registry(), "DepthRender");
  h.param("resolution", 1.0).input("scene", t.scene.context()).run();
  const DepthMaps& maps = h.output<DepthMaps>("depth");
  ASSERT_EQ(maps.views.size(), 1u);
  EXPECT_EQ(maps.views[0].width, 200);
  EXPECT_NEAR(depth_at(maps, t.camera, 0, {1.0, 0.3, 0}), 8.0f, 1e-4);   // ground only
  EXPECT_NEAR(depth_at(maps, t.camera, 0, {3.5, -0.4, 0}), 7.0f, 1e-4);  // overlap: plateau nearer
  EXPECT_NEAR(depth_at(maps, t.camera, 0, {6.0, 1.0, 1}), 7.0f, 1e-4);   // plateau only
  EXPECT_TRUE(std::isinf(depth_at(maps, t.camera, 0, {4.0, 3.0, 0})));  // nothing there
  EXPECT_NEAR(maps.min_depth, 7.0f, 1e-4);
  EXPECT_NEAR(maps.max_depth, 8.0f, 1e-4);
}

TEST(DepthRender, HalfResolutionHalvesTheMapAndKeepsDepths) {
  TwoTiles t;
  graph::NodeHarness h(registry(), "DepthRender");
  h.param("resolution", 0.5).input("scene", t.scene.context()).run();
  const DepthMaps& maps = h.output<DepthMaps>("depth");
  EXPECT_EQ(maps.views[0].width, 100);
  EXPECT_EQ(maps.views[0].height, 75);
  EXPECT_NEAR(depth_at(maps, t.camera, 0, {1.0, 0.3, 0}), 8.0f, 1e-4);
  EXPECT_NEAR(depth_at(maps, t.camera, 0, {6.0, 1.0, 1}), 7.0f, 1e-4);
}

TEST(DepthRender, MemoryBudgetOfOneMapPerPassGivesTheSameMaps) {
  // 1000 x 750 maps (3 MB each) against a 1 MiB budget: one camera per pass over the tiles.
  auto make = [](testing::TestScene& s) {
    s.add_view("top", look_at({4, 0, 8}, {4, 0, 0}, Eigen::Vector3d::UnitY(), 1000, 750, 1000));
    s.add_view("side", look_at({-3, 0, 6}, {4, 0, 0}, Eigen::Vector3d::UnitZ(), 1000, 750, 1000));
    s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 8), box(0, -2, -1, 4, 2, 1));
    s.add_tile("b", horizontal_plane(3, 8, -2, 2, 1, 8), box(4, -2, -1, 8, 2, 2));
  };
  testing::TestScene one, other;
  make(one);
  make(other);
  graph::NodeHarness wide(registry(), "DepthRender");
  wide.param("resolution", 1.0).input("scene", one.context()).run();
  graph::NodeHarness narrow(registry(), "DepthRender");
  narrow.param("resolution", 1.0).param("memory_mib", 1).input("scene", other.context()).run();
  EXPECT_EQ(wide.stats().at("camera_batches"), 1.0);
  EXPECT_EQ(narrow.stats().at("camera_batches"), 2.0);
  for (std::uint32_t v = 0; v < 2; ++v) {
    const scene::ImageRegion a = wide.output<DepthMaps>("depth").read(v);
    const scene::ImageRegion b = narrow.output<DepthMaps>("depth").read(v);
    ASSERT_EQ(a.data().size(), b.data().size());
    EXPECT_TRUE(a.data() == b.data()) << "view " << v;
  }
}

TEST(DepthRender, SecondRunReusesMapsUntilAnInputChanges) {
  TwoTiles t;
  const SceneContext ctx = t.scene.context();
  graph::NodeHarness first(registry(), "DepthRender");
  first.input("scene", ctx).run();
  EXPECT_EQ(first.stats().at("recomputed"), 1.0);
  const auto map_path = first.output<DepthMaps>("depth").views[0].path;
  const auto written = std::filesystem::last_write_time(map_path);

  graph::NodeHarness second(registry(), "DepthRender");
  second.input("scene", ctx).run();
  EXPECT_EQ(second.stats().at("recomputed"), 0.0);
  EXPECT_EQ(std::filesystem::last_write_time(map_path), written);
  EXPECT_NEAR(depth_at(second.output<DepthMaps>("depth"), t.camera, 0, {1.0, 0.3, 0}), 8.0f, 1e-4);

  graph::NodeHarness other_resolution(registry(), "DepthRender");
  other_resolution.param("resolution", 0.25).input("scene", ctx).run();
  EXPECT_EQ(other_resolution.stats().at("recomputed"), 1.0);

  // A rewritten tile mesh (new modification time) invalidates the maps.
  const auto& mesh_path = ctx.scene->tiles[0].mesh_path;
  std::filesystem::last_write_time(mesh_path, std::filesystem::last_write_time(mesh_path) + std::chrono::seconds(5));
  graph::NodeHarness after_edit(registry(), "DepthRender");
  after_edit.param("resolution", 0.25).input("scene", ctx).run();
  EXPECT_EQ(after_edit.stats().at("recomputed"), 1.0);
}

}  // namespace
}  // namespace utx::nodes
