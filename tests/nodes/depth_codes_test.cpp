#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/harness.h"
#include "nodes/coarse_visibility/testing/visibility_test_scene.h"
#include "nodes/common/depth_codes.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/view_culling.h"
#include "nodes/depth_render/depth_rasteriser.h"
#include "tests/nodes/visibility_registry.h"

namespace utx::nodes {
namespace {

using ::testing::HasSubstr;
using testing::box;
using testing::horizontal_plane;
using testing::look_at;

// The depths of an aerial survey: far larger than their range (caliterra's run: 26.6 to 65.8 m).
constexpr float kNearest = 26.6f, kFarthest = 65.8f;
// CoarseVisibility's default zone of uncertainty is 0.1 % of the depth range, and a face within
// half of it behind the map counts as the map's own surface.
constexpr double kDefaultZone = 0.001 * (kFarthest - kNearest);

TEST(DepthCodes, RoundTripErrorStaysWithinItsBoundFarBelowTheDepthTestsZone) {
  const DepthCodes codes = DepthCodes::spanning(kNearest, kFarthest);
  float worst = 0;
  for (int i = 0; i <= 1'000'000; ++i) {
    const float d = kNearest + (kFarthest - kNearest) * static_cast<float>(i) / 1e6f;
    const float back = codes.decode(codes.encode(d));
    ASSERT_TRUE(std::isfinite(back)) << d;
    worst = std::max(worst, std::abs(back - d));
  }
  EXPECT_LE(worst, codes.max_error());
  EXPECT_NEAR(codes.decode(codes.encode(kNearest)), kNearest, 1e-5);
  EXPECT_NEAR(codes.decode(codes.encode(kFarthest)), kFarthest, 1e-5);
  // The bound is what the depth test adds to its margins: a hundredth of the zone at most, where a
  // half float at 65.8 m errs by up to 1/32 m, most of the zone (0.039 m).
  EXPECT_LT(codes.max_error(), 0.01 * kDefaultZone);
}

TEST(DepthCodes, OrderOfDepthsIsKeptSoTheNearestSurfaceStaysNearest) {
  const DepthCodes codes = DepthCodes::spanning(kNearest, kFarthest);
  std::uint16_t previous = 0;
  for (int i = 0; i <= 200'000; ++i) {
    const std::uint16_t code = codes.encode(kNearest + (kFarthest - kNearest) * static_cast<float>(i) / 2e5f);
    ASSERT_LE(previous, code) << i;
    previous = code;
  }
  EXPECT_EQ(previous, DepthCodes::kLargestDepthCode);
}

TEST(DepthCodes, NoSurfaceOneDepthAndDepthsOutsideTheRange) {
  const DepthCodes codes = DepthCodes::spanning(kNearest, kFarthest);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(codes.encode(inf), DepthCodes::kNoSurface);
  EXPECT_EQ(codes.encode(std::numeric_limits<float>::quiet_NaN()), DepthCodes::kNoSurface);
  EXPECT_TRUE(std::isinf(codes.decode(DepthCodes::kNoSurface)));
  // Clamped to the range, never taken for "no surface".
  EXPECT_EQ(codes.encode(1000.0f), DepthCodes::kLargestDepthCode);
  EXPECT_EQ(codes.encode(1.0f), 0);
  // A map that saw one depth only (a wall straight ahead) keeps it exactly.
  const DepthCodes flat = DepthCodes::spanning(7.25f, 7.25f);
  EXPECT_EQ(flat.decode(flat.encode(7.25f)), 7.25f);
  EXPECT_TRUE(std::isinf(flat.decode(flat.encode(inf))));
}

// Ground seen obliquely (depths varying over the map) with sky above the horizon (no surface).
struct ObliqueGround {
  testing::TestScene scene;
  scene::Camera camera = look_at({-4, 0, 3}, {4, 0, 0}, Eigen::Vector3d::UnitZ());
  ObliqueGround() {
    scene.add_view("oblique", camera);
    scene.add_tile("a", horizontal_plane(0, 12, -4, 4, 0, 24), box(0, -4, -1, 12, 4, 1));
  }
};

TEST(DepthRender, StoredMapHoldsTheRenderedDepthsWithinItsBoundCompressed) {
  ObliqueGround g;
  const SceneContext ctx = g.scene.context();
  graph::NodeHarness h(visibility_registry(), "DepthRender");
  h.param("resolution", 1.0).input("scene", ctx).run();
  const DepthMaps& maps = h.output<DepthMaps>("depth");
  const DepthMapInfo& info = maps.views[0];

  // The same rendering, kept in memory as floats.
  DepthBuffer expected = make_depth_buffer(g.camera, 1.0);
  const scene::TriangleMesh mesh = ctx.scene->load_tile_mesh(ctx.scene->tiles[0]);
  rasterise_depth(mesh, make_face_blocks(mesh), g.camera, expected);

  const scene::ImageRegion stored = maps.read(0);
  ASSERT_EQ(stored.data().size(), expected.depth.size());
  std::size_t empty = 0, surface = 0;
  for (std::size_t i = 0; i < expected.depth.size(); ++i) {
    const float want = expected.depth[i], got = stored.data()[i];
    if (std::isinf(want)) {
      ++empty;
      EXPECT_TRUE(std::isinf(got)) << "pixel " << i;
    } else {
      ++surface;
      EXPECT_LE(std::abs(got - want), info.codes.max_error()) << "pixel " << i;
    }
  }
  EXPECT_GT(empty, 1000u);
  EXPECT_GT(surface, 10000u);
  EXPECT_NEAR(maps.min_depth, *std::min_element(expected.depth.begin(), expected.depth.end()), 1e-6);
  // Two bytes a pixel before compression; a smooth surface deflates to much less.
  EXPECT_EQ(info.path.extension(), ".tif");
  EXPECT_LT(std::filesystem::file_size(info.path), expected.depth.size() * 2 / 3);
}

void flip_byte_in_the_middle(const std::filesystem::path& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  const auto middle = static_cast<std::streamoff>(std::filesystem::file_size(file) / 2);
  f.seekg(middle);
  char c = 0;
  f.get(c);
  f.seekp(middle);
  f.put(static_cast<char>(c ^ 0x5a));
}

TEST(DepthRender, AlteredOrTruncatedMapIsDetectedAndRenderedAgain) {
  ObliqueGround g;
  const SceneContext ctx = g.scene.context();
  graph::NodeHarness first(visibility_registry(), "DepthRender");
  first.input("scene", ctx).run();
  const std::filesystem::path map = first.output<DepthMaps>("depth").views[0].path;
  const std::vector<float> rendered = first.output<DepthMaps>("depth").read(0).data();

  flip_byte_in_the_middle(map);
  graph::NodeHarness flipped(visibility_registry(), "DepthRender");
  flipped.input("scene", ctx).run();
  EXPECT_EQ(flipped.stats().at("recomputed"), 1.0);
  ASSERT_EQ(flipped.warnings().size(), 1u);
  EXPECT_THAT(flipped.warnings()[0], HasSubstr(map.string() + " does not have the checksum its manifest records"));
  EXPECT_TRUE(flipped.output<DepthMaps>("depth").read(0).data() == rendered);

  std::filesystem::resize_file(map, std::filesystem::file_size(map) - 100);
  graph::NodeHarness truncated(visibility_registry(), "DepthRender");
  truncated.input("scene", ctx).run();
  EXPECT_EQ(truncated.stats().at("recomputed"), 1.0);
  ASSERT_EQ(truncated.warnings().size(), 1u);
  EXPECT_THAT(truncated.warnings()[0], HasSubstr("bytes, not the"));
  EXPECT_TRUE(truncated.output<DepthMaps>("depth").read(0).data() == rendered);

  graph::NodeHarness reused(visibility_registry(), "DepthRender");
  reused.input("scene", ctx).run();
  EXPECT_EQ(reused.stats().at("recomputed"), 0.0);
  EXPECT_TRUE(reused.warnings().empty());
}

TEST(DepthRender, RenderingAgainRemovesMapsOfAnOlderFormatAndOfViewsNoLongerThere) {
  ObliqueGround g;
  const SceneContext ctx = g.scene.context();
  graph::NodeHarness first(visibility_registry(), "DepthRender");
  first.input("scene", ctx).run();
  const std::filesystem::path dir = first.output<DepthMaps>("depth").views[0].path.parent_path();
  // What an earlier version left: float EXR maps, and a map of a view the scene has no more.
  for (const char* name : {"view_00000.exr", "view_00003.exr", "view_00007.tif"}) std::ofstream(dir / name) << "old";
  std::ofstream(dir / "notes.txt") << "not a map";
  // Another rank's map being written (core/atomic_file.h's temporary name) is not stale.
  std::ofstream(dir / "view_00009.tmp4242_0.tif") << "in flight";
  graph::NodeHarness again(visibility_registry(), "DepthRender");
  again.param("resolution", 0.25).input("scene", ctx).run();
  EXPECT_EQ(again.stats().at("recomputed"), 1.0);
  EXPECT_FALSE(std::filesystem::exists(dir / "view_00000.exr"));
  EXPECT_FALSE(std::filesystem::exists(dir / "view_00003.exr"));
  EXPECT_FALSE(std::filesystem::exists(dir / "view_00007.tif"));
  EXPECT_TRUE(std::filesystem::exists(dir / "view_00000.tif"));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "view_00009.tmp4242_0.tif"));
}

}  // namespace
}  // namespace utx::nodes
