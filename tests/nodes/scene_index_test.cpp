#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <random>

#include <Eigen/Geometry>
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

// Distance from p to triangle abc, by projection onto the plane and, outside the triangle, the
// nearest of its three edges: a different construction from the index's own.
double distance_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  auto to_segment = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
    const Eigen::Vector3d d = e - s;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (s + t * d)).norm();
  };
  const double edges = std::min({to_segment(a, b), to_segment(b, c), to_segment(c, a)});
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() == 0) return edges;
  const Eigen::Vector3d unit = n.normalized();
  const Eigen::Vector3d q = p - unit * unit.dot(p - a);
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  return inside ? std::abs(unit.dot(p - a)) : edges;
}

// The index's contract, voxel by voxel: of the voxels a triangle's bounding box overlaps, one is
// active exactly when its centre lies within half a voxel diagonal of the triangle; no other is.
// Triangles of every shape: flat, steep, slivers, degenerate.
TEST(SceneIndex, MarksExactlyTheVoxelsWithinHalfADiagonalOfEachTriangle) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(0.0, 6.0);
  const double voxel = 0.5;
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::Vector3d a(coord(rng), coord(rng), coord(rng)), b(coord(rng), coord(rng), coord(rng)),
        c(coord(rng), coord(rng), coord(rng));
    if (trial % 8 == 1) c = a + 0.37 * (b - a);                            // degenerate: collinear
    if (trial % 8 == 2) c = a + Eigen::Vector3d(0.01, -0.02, 0.015);      // sliver
    if (trial % 8 == 3) c.z() = b.z() = a.z();                             // horizontal
    if (trial % 8 == 4) c.x() = b.x() = a.x();                             // wall
    scene::TriangleMesh mesh;
    mesh.vertices = {a.cast<float>(), b.cast<float>(), c.cast<float>()};
    mesh.faces = {{0, 1, 2}};
    scene::SceneIndex::Builder builder(voxel);
    builder.add_mesh(mesh);
    const scene::SceneIndex index = builder.finish();
    const Eigen::Vector3d fa = mesh.vertices[0].cast<double>() / voxel, fb = mesh.vertices[1].cast<double>() / voxel,
                          fc = mesh.vertices[2].cast<double>() / voxel;
    const Eigen::Vector3d lo = fa.cwiseMin(fb).cwiseMin(fc), hi = fa.cwiseMax(fb).cwiseMax(fc);
    auto in_box = [&](int i, int j, int k) {
      const Eigen::Vector3d corner(i, j, k);
      return (corner.array() <= hi.array()).all() && ((corner.array() + 1.0) > lo.array()).all();
    };
    std::size_t expected = 0;
    for (int k = -2; k < 16; ++k)
      for (int j = -2; j < 16; ++j)
        for (int i = -2; i < 16; ++i) {
          const Eigen::Vector3d centre(i + 0.5, j + 0.5, k + 0.5);
          const double d = distance_to_triangle(centre, fa, fb, fc);
          if (std::abs(d * d - 0.75) < 1e-9) continue;  // on the boundary: either answer is right
          const bool inside = d * d < 0.75 && in_box(i, j, k);
          expected += inside;
          // A short segment inside the voxel only: it is blocked exactly when the voxel is active.
          const Eigen::Vector3f from = ((centre - Eigen::Vector3d(0.25, 0.1, 0.05)) * voxel).cast<float>();
          const float length = static_cast<float>(0.5 * voxel);
          ASSERT_EQ(index.blocked(from, Eigen::Vector3f(1, 0.4f, 0.2f).normalized(), 0, length * 0.9f), inside)
              << "trial " << trial << ", voxel " << i << " " << j << " " << k << ", distance " << d;
        }
    EXPECT_EQ(index.active_voxels(), expected) << "trial " << trial;
  }
}

// A vertex far from the rest (a stray point of a reconstruction) makes long slivers: indexing
// them costs their projected area, so this finishes; a cost growing with the cube of the
// distance would not finish in the test's time limit.
TEST(SceneIndex, AVertexFarAboveTheRestIsIndexedAlongItsSlivers) {
  scene::TriangleMesh mesh = terrain(20);
  const std::size_t stray = mesh.vertices.size() / 2 + 7;
  mesh.vertices[stray] += Eigen::Vector3f(300, 200, 2000);
  scene::SceneIndex::Builder builder(0.05);
  builder.add_mesh(mesh);
  const scene::SceneIndex index = builder.finish();
  EXPECT_GT(index.bounds().max.z(), 1999.0);
  // Along the sliver, halfway up, the index reports the surface.
  const Eigen::Vector3f mid = 0.5f * (mesh.vertices[stray] + mesh.vertices[stray + 1]);
  EXPECT_TRUE(index.blocked(mid + Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(0, 0, 1), 0, 2));
}

TEST(SceneIndex, AVertexBeyondTheIndexRangeIsAnErrorNotUndefinedBehaviour) {
  scene::TriangleMesh mesh = terrain(4);
  mesh.vertices[3].z() = 3e38f;
  scene::SceneIndex::Builder builder(0.05);
  try {
    builder.add_mesh(mesh);
    FAIL() << "a vertex at 3e38 was indexed";
  } catch (const scene::SceneIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 "), std::string::npos) << e.what();
  }
}

TEST(SceneIndex, BuildStopsWhenCancelled) {
  const scene::TriangleMesh mesh = terrain(200);
  scene::SceneIndex::Builder builder(0.02);
  struct Stop : std::runtime_error {
    Stop() : std::runtime_error("stop") {}
  };
  std::atomic<int> checks{0};
  EXPECT_THROW(builder.add_mesh(mesh,
                                [&] {
                                  if (++checks == 2) throw Stop{};
                                }),
               Stop);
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
