#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "graph/harness.h"
#include "nodes/coarse_visibility/testing/visibility_test_scene.h"
#include "nodes/common/scene_index_packet.h"
#include "scene/index/scene_index.h"
#include "scene/raycaster.h"
#include "tests/nodes/visibility_registry.h"

namespace utx::nodes {
namespace {

using testing::box;
using testing::horizontal_plane;
using testing::merge;
using testing::wall_x;

graph::Registry& registry() { return visibility_registry(); }

// Rolling terrain z = 0.5 sin(x) cos(0.7 y) over [0, 10]^2.
scene::TriangleMesh terrain(int n) {
  scene::TriangleMesh m = horizontal_plane(0, 10, 0, 10, 0, n);
  for (auto& v : m.vertices) v.z() = 0.5f * std::sin(v.x()) * std::cos(0.7f * v.y());
  return m;
}

TEST(SceneIndex, SegmentThroughAWallHitsItAndOneAboveDoesNot) {
  scene::SceneIndex::Builder builder(0.05);
  builder.add_mesh(wall_x(6, -3, 3, 0, 4, 4));
  const scene::SceneIndex index = builder.finish();
  const Eigen::Vector3f dir(-1, 0, 0);
  const float t = index.first_hit({10, 0, 2}, dir, 0, 10);
  EXPECT_NEAR(t, 4.0f, 2 * 0.05f);
  EXPECT_LE(t, 4.0f);  // conservative: never behind the surface
  EXPECT_FALSE(index.blocked({10, 0, 4.2f}, dir, 0, 10));  // passes above the wall
  EXPECT_FALSE(index.blocked({10, 0, 2}, dir, 0, 3.5f));    // stops before it
  EXPECT_FALSE(index.blocked({10, 0, 2}, dir, 4.5f, 10));   // starts behind it
  EXPECT_GT(index.active_voxels(), 0u);
  EXPECT_GT(index.memory_bytes(), 0u);
}

// The index must never miss what exact ray casting hits, nor report it late.
TEST(SceneIndex, NeverMissesAnExactHitOnTerrain) {
  const scene::TriangleMesh mesh = terrain(40);
  scene::SceneIndex::Builder builder(0.05);
  builder.add_mesh(mesh);
  const scene::SceneIndex index = builder.finish();
  scene::RayCaster exact;
  exact.add_mesh(mesh);
  exact.commit();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> xy(0, 10), z(-1, 2);
  int exact_hits = 0, false_alarms = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3f a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    const float length = (b - a).norm();
    const Eigen::Vector3f d = (b - a) / length;
    const scene::RayHit hit = exact.intersect(a, d, 0, length);
    const float t = index.first_hit(a, d, 0, length);
    if (hit.hit()) {
      ++exact_hits;
      ASSERT_LE(t, hit.t + 1e-4f) << "segment " << i;
    } else if (std::isfinite(t)) {
      ++false_alarms;
    }
  }
  EXPECT_GT(exact_hits, 500);
  EXPECT_LT(false_alarms, 3000 / 20);  // grazing passes within a voxel only
}

TEST(SceneIndex, SavedIndexLoadsWithTheSameAnswers) {
  scene::SceneIndex::Builder builder(0.1);
  builder.add_mesh(terrain(20));
  const scene::SceneIndex index = builder.finish();
  testing::TestScene tmp;
  const auto path = tmp.dir() / "index.vdb";
  index.save(path);
  const scene::SceneIndex loaded = scene::SceneIndex::load(path);
  EXPECT_EQ(loaded.active_voxels(), index.active_voxels());
  EXPECT_DOUBLE_EQ(loaded.voxel_size(), index.voxel_size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> xy(0, 10), z(-1, 2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3f a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    const Eigen::Vector3f d = (b - a).normalized();
    EXPECT_EQ(loaded.first_hit(a, d, 0, (b - a).norm()), index.first_hit(a, d, 0, (b - a).norm()));
  }
}

TEST(SceneIndex, LoadingGarbageNamesTheFile) {
  testing::TestScene tmp;
  const auto path = tmp.dir() / "broken.vdb";
  std::ofstream(path) << "not a vdb file";
  try {
    scene::SceneIndex::load(path);
    FAIL() << "no exception";
  } catch (const scene::SceneIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.vdb"), std::string::npos) << e.what();
  }
}

// A short write once left a truncated index that every later run failed to load. The completion
// record (size + checksum) catches it before loading, and the index is rebuilt with a warning.
TEST(SceneIndexNode, TruncatedOrAlteredIndexIsRebuiltWithAWarning) {
  testing::TestScene s;
  s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 4), box(0, -2, -1, 4, 2, 1));
  const SceneContext ctx = s.context();
  graph::NodeHarness first(registry(), "SceneIndex");
  first.input("scene", ctx).run();
  const auto path = first.output<SceneIndexPacket>("index").path;
  const auto voxels = first.output<SceneIndexPacket>("index").index->active_voxels();
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);

  graph::NodeHarness truncated(registry(), "SceneIndex");
  truncated.input("scene", ctx).run();
  EXPECT_EQ(truncated.stats().at("recomputed"), 1.0);
  ASSERT_EQ(truncated.warnings().size(), 1u);
  EXPECT_NE(truncated.warnings()[0].find("does not match its completion record"), std::string::npos) << truncated.warnings()[0];
  EXPECT_EQ(truncated.output<SceneIndexPacket>("index").index->active_voxels(), voxels);

  graph::NodeHarness intact(registry(), "SceneIndex");
  intact.input("scene", ctx).run();
  EXPECT_EQ(intact.stats().at("recomputed"), 0.0);
  EXPECT_TRUE(intact.warnings().empty());
}

TEST(SceneIndexNode, BuildsFromAllTilesOnceAndReusesTheFile) {
  testing::TestScene s;
  s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 4), box(0, -2, -1, 4, 2, 1));
  s.add_tile("b", merge({horizontal_plane(4, 8, -2, 2, 0, 4), wall_x(6, -2, 2, 0, 3, 3)}), box(4, -2, -1, 8, 2, 4));
  const SceneContext ctx = s.context();
  graph::NodeHarness first(registry(), "SceneIndex");
  first.input("scene", ctx).run();
  EXPECT_EQ(first.stats().at("recomputed"), 1.0);
  const SceneIndexPacket& built = first.output<SceneIndexPacket>("index");
  EXPECT_NEAR(built.index->voxel_size(), 8.0 / 2048, 1e-9);
  EXPECT_TRUE(built.index->blocked({7, 0, 1}, {-1, 0, 0}, 0, 2));  // tile b's wall
  EXPECT_TRUE(built.index->blocked({2, 0, 1}, {0, 0, -1}, 0, 2));  // tile a's ground
  const auto written = std::filesystem::last_write_time(built.path);

  graph::NodeHarness second(registry(), "SceneIndex");
  second.input("scene", ctx).run();
  EXPECT_EQ(second.stats().at("recomputed"), 0.0);
  EXPECT_EQ(std::filesystem::last_write_time(built.path), written);
  EXPECT_EQ(second.output<SceneIndexPacket>("index").index->active_voxels(), built.index->active_voxels());

  graph::NodeHarness coarser(registry(), "SceneIndex");
  coarser.param("resolution", 256).input("scene", ctx).run();
  EXPECT_EQ(coarser.stats().at("recomputed"), 1.0);
}

TEST(SceneIndex, BuildDoesNotDependOnTheNumberOfThreads) {
  const scene::TriangleMesh mesh = terrain(60);
  auto build = [&] {
    scene::SceneIndex::Builder b(0.02);
    b.add_mesh(mesh);
    return b.finish();
  };
  const scene::SceneIndex parallel = build();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const scene::SceneIndex serial = build();
  EXPECT_EQ(parallel.active_voxels(), serial.active_voxels());
  EXPECT_EQ(parallel.bounds().min, serial.bounds().min);
  EXPECT_EQ(parallel.bounds().max, serial.bounds().max);
}

}  // namespace
}  // namespace utx::nodes
