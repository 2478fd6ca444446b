#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "graph/harness.h"
#include "nodes/coarse_visibility/testing/visibility_test_scene.h"
#include "nodes/common/candidates.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/scene_index_packet.h"
#include "tests/nodes/visibility_registry.h"

namespace utx::nodes {
namespace {

using testing::box;
using testing::horizontal_plane;
using testing::look_at;
using testing::merge;
using testing::wall_x;

graph::Registry& registry() { return visibility_registry(); }

bool has_view(const Candidates& c, std::size_t face, std::uint32_t view) {
  for (const Candidate& e : c.of_face(face))
    if (e.view == view) return true;
  return false;
}
const Candidate* entry(const Candidates& c, std::size_t face, std::uint32_t view) {
  for (const Candidate& e : c.of_face(face))
    if (e.view == view) return &e;
  return nullptr;
}
std::size_t face_nearest(const scene::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  std::size_t best = 0;
  for (std::size_t f = 1; f < mesh.num_faces(); ++f)
    if ((mesh.face_centroid(f) - p).norm() < (mesh.face_centroid(best) - p).norm()) best = f;
  return best;
}

DepthMaps render(const SceneContext& ctx) {
  graph::NodeHarness h(registry(), "DepthRender");
  h.input("scene", ctx).run();
  return h.output<DepthMaps>("depth");
}
SceneIndexPacket build_index(const SceneContext& ctx) {
  graph::NodeHarness h(registry(), "SceneIndex");
  h.input("scene", ctx).run();
  return h.output<SceneIndexPacket>("index");
}

// Tile a: ground. Tile b: more ground and a 4 m wall at x = 6 that hides all of tile a from the
// oblique camera at (10, 0, 5); the top camera sees tile a unobstructed.
struct WallScene {
  testing::TestScene scene;
  WallScene() {
    scene.add_view("oblique", look_at({10, 0, 5}, {2, 0, 0}, Eigen::Vector3d::UnitZ()));
    scene.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
    scene.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 8), box(0, -2, -1, 4, 2, 2));
    scene.add_tile("b", merge({horizontal_plane(4, 8, -2, 2, 0, 8), wall_x(6, -3, 3, 0, 4, 6)}),
                   box(4, -3, -1, 8, 3, 5));
  }
};

TEST(CoarseVisibility, WallInNeighbourTileHidesTheFacesBehindIt) {
  WallScene w;
  const SceneContext ctx = w.scene.context();
  const TileInput tile = w.scene.tile("a");
  graph::NodeHarness h(registry(), "CoarseVisibility");
  h.input("scene", ctx).input("tile", tile).input("depth", render(ctx)).run();
  const Candidates& c = h.output<Candidates>("candidates");
  ASSERT_EQ(c.num_faces(), tile.mesh->num_faces());
  for (std::size_t f = 0; f < c.num_faces(); ++f) {
    EXPECT_FALSE(has_view(c, f, 0)) << "face " << f << " seen through the wall";
    const Candidate* top = entry(c, f, 1);
    ASSERT_NE(top, nullptr) << "face " << f;
    EXPECT_EQ(top->status, PairStatus::Visible);
    EXPECT_NEAR(top->cos_angle, 1.0, 0.15);
    EXPECT_GT(top->projected_area, 0.0f);
  }
  ASSERT_EQ(c.num_vertices(), tile.mesh->num_vertices());
  for (std::size_t v = 0; v < c.num_vertices(); ++v) {
    const auto views = c.of_vertex(v);
    EXPECT_EQ(std::vector<std::uint32_t>(views.begin(), views.end()), std::vector<std::uint32_t>{1}) << "vertex " << v;
  }
}

// Ground far behind a 4 m wall (tile a, x in [-14, -7]) seen over the wall's top edge from
// (10, 0, 5): the line of sight over the edge reaches the ground at x = -10, so ground vertices at
// x > -10 are hidden and the ones beyond are visible, with the wall's silhouette between them in
// the depth map. A vertex near that silhouette has wall samples and far-ground samples around it.
TEST(CoarseVisibility, VertexSetsFollowTheSilhouetteOfAWallInAnotherTile) {
  testing::TestScene s;
  const scene::Camera camera = look_at({10, 0, 5}, {-6, 0, 0}, Eigen::Vector3d::UnitZ());
  s.add_view("over_the_wall", camera);
  s.add_tile("a", horizontal_plane(-14, -7, -2, 2, 0, 28), box(-14, -2, -1, -7, 2, 1));
  s.add_tile("b", wall_x(6, -3, 3, 0, 4, 8), box(5, -3, -1, 7, 3, 5));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("a");
  const DepthMaps depth = render(ctx);
  graph::NodeHarness h(registry(), "CoarseVisibility");
  h.input("scene", ctx).input("tile", tile).input("depth", depth).run();
  const Candidates& c = h.output<Candidates>("candidates");
  const double scale = depth.views[0].scale.x();

  // Depth-map pixels between a vertex and the silhouette (the ground point at x = -10 on the
  // vertex's line y = const).
  auto pixels_from_silhouette = [&](const Eigen::Vector3d& p) {
    Eigen::Vector2d at_vertex, at_edge;
    EXPECT_TRUE(camera.project(p, at_vertex) && camera.project({-10, p.y(), 0}, at_edge));
    return (at_vertex - at_edge).norm() * scale;
  };
  int hidden = 0, hidden_near_edge = 0, visible = 0;
  for (std::size_t v = 0; v < tile.mesh->num_vertices(); ++v) {
    const Eigen::Vector3d p = tile.mesh->vertices[v].cast<double>();
    Eigen::Vector2d pixel;
    if (!camera.project(p, pixel) || !camera.in_image(pixel)) continue;
    const bool has_view = !c.of_vertex(v).empty();
    const double distance = pixels_from_silhouette(p);
    if (p.x() > -10 + 1e-6) {
      ++hidden;
      hidden_near_edge += distance < 1.0;
      EXPECT_FALSE(has_view) << "hidden vertex at " << p.transpose() << ", " << distance << " px from the edge";
    } else if (distance > 1.5) {
      ++visible;
      EXPECT_TRUE(has_view) << "visible vertex at " << p.transpose() << ", " << distance << " px from the edge";
    }
  }
  EXPECT_GT(hidden_near_edge, 10);  // the case the test is about occurs
  EXPECT_GT(hidden, 100);
  EXPECT_GT(visible, 100);
}

TEST(CoarseVisibility, TileLocalIsBlindToTheNeighboursWallButRaysOnlyIsNot) {
  WallScene w;
  const SceneContext ctx = w.scene.context();
  const TileInput tile = w.scene.tile("a");
  graph::NodeHarness local(registry(), "CoarseVisibility", "tile_local");
  local.input("scene", ctx).input("tile", tile).run();
  graph::NodeHarness rays(registry(), "CoarseVisibility", "rays_only");
  rays.input("scene", ctx).input("tile", tile).input("index", build_index(ctx)).run();
  const Candidates& l = local.output<Candidates>("candidates");
  const Candidates& r = rays.output<Candidates>("candidates");
  for (std::size_t f = 0; f < tile.mesh->num_faces(); ++f) {
    EXPECT_TRUE(has_view(l, f, 0)) << "face " << f;  // the visibility error of per-tile texturing
    EXPECT_TRUE(has_view(l, f, 1)) << "face " << f;
    EXPECT_FALSE(has_view(r, f, 0)) << "face " << f;
    EXPECT_TRUE(has_view(r, f, 1)) << "face " << f;
  }
}

TEST(CoarseVisibility, GrazingFacesAreRejectedBeyondTheAngleLimit) {
  testing::TestScene s;
  const double angle = 80.0 * std::acos(-1.0) / 180.0;
  s.add_view("grazing", look_at({10 * std::sin(angle), 0, 10 * std::cos(angle)}, {0, 0, 0}, Eigen::Vector3d::UnitZ()));
  s.add_tile("g", horizontal_plane(-0.1, 0.1, -0.1, 0.1, 0, 2), box(-0.1, -0.1, -0.1, 0.1, 0.1, 0.1));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("g");
  const DepthMaps depth = render(ctx);

  graph::NodeHarness strict(registry(), "CoarseVisibility");
  strict.input("scene", ctx).input("tile", tile).input("depth", depth).run();
  EXPECT_TRUE(strict.output<Candidates>("candidates").entries.empty());

  graph::NodeHarness lenient(registry(), "CoarseVisibility");
  lenient.param("angle_limit_deg", 85.0).input("scene", ctx).input("tile", tile).input("depth", depth).run();
  const Candidates& c = lenient.output<Candidates>("candidates");
  for (std::size_t f = 0; f < tile.mesh->num_faces(); ++f) {
    const Candidate* e = entry(c, f, 0);
    ASSERT_NE(e, nullptr) << "face " << f;
    EXPECT_NEAR(e->cos_angle, std::cos(angle), 0.01);
  }
}

// Tile a: ground at z = 0 seen from 8 m above. Tile b: its own copy of the middle of that ground,
// `lift` higher, and a plate at z = 4 that makes the global depth range 4 m, hence a zone of
// uncertainty of 4 mm.
struct ZoneScene {
  testing::TestScene scene;
  explicit ZoneScene(double lift) {
    scene.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
    scene.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 8), box(0, -2, -1, 4, 2, 1));
    scene.add_tile("b", merge({horizontal_plane(1, 3, -1, 1, lift, 4), horizontal_plane(0, 0.5, -1, -0.5, 4, 1)}),
                   box(4, -2, -1, 8, 2, 5));
  }
};

TEST(CoarseVisibility, FaceJustInsideTheZoneOfUncertaintyIsUndecided) {
  ZoneScene z(0.003);  // behind the map by 3 mm: more than same_surface (2 mm), less than the zone
  const SceneContext ctx = z.scene.context();
  const TileInput tile = z.scene.tile("a");
  const DepthMaps depth = render(ctx);
  ASSERT_NEAR(depth.depth_range(), 4.0, 1e-3);
  graph::NodeHarness h(registry(), "CoarseVisibility");
  h.input("scene", ctx).input("tile", tile).input("depth", depth).run();
  const Candidates& c = h.output<Candidates>("candidates");
  EXPECT_NEAR(h.stats().at("zone_of_uncertainty"), 0.004, 1e-5);
  const Candidate* under_copy = entry(c, face_nearest(*tile.mesh, {2.1, 0.1, 0}), 0);
  ASSERT_NE(under_copy, nullptr);
  EXPECT_EQ(under_copy->status, PairStatus::Undecided);
  const Candidate* open = entry(c, face_nearest(*tile.mesh, {3.7, 1.7, 0}), 0);
  ASSERT_NE(open, nullptr);
  EXPECT_EQ(open->status, PairStatus::Visible);
}

TEST(CoarseVisibility, FaceBehindTheMapByLessThanSameSurfaceIsVisible) {
  ZoneScene z(0.001);
  const SceneContext ctx = z.scene.context();
  const TileInput tile = z.scene.tile("a");
  graph::NodeHarness h(registry(), "CoarseVisibility");
  h.input("scene", ctx).input("tile", tile).input("depth", render(ctx)).run();
  const Candidate* under_copy = entry(h.output<Candidates>("candidates"), face_nearest(*tile.mesh, {2.1, 0.1, 0}), 0);
  ASSERT_NE(under_copy, nullptr);
  EXPECT_EQ(under_copy->status, PairStatus::Visible);
  EXPECT_EQ(h.stats().at("undecided_pairs"), 0.0);
}

TEST(CoarseVisibility, FaceBeyondTheZoneOfUncertaintyIsOccluded) {
  ZoneScene z(0.02);
  const SceneContext ctx = z.scene.context();
  const TileInput tile = z.scene.tile("a");
  graph::NodeHarness h(registry(), "CoarseVisibility");
  h.input("scene", ctx).input("tile", tile).input("depth", render(ctx)).run();
  const Candidates& c = h.output<Candidates>("candidates");
  EXPECT_EQ(entry(c, face_nearest(*tile.mesh, {2.1, 0.1, 0}), 0), nullptr);
  const Candidate* open = entry(c, face_nearest(*tile.mesh, {3.7, 1.7, 0}), 0);
  ASSERT_NE(open, nullptr);
  EXPECT_EQ(open->status, PairStatus::Visible);
}

TEST(CoarseVisibility, OutputDoesNotDependOnTheNumberOfThreads) {
  WallScene w;
  w.scene.add_view("side", look_at({2, -9, 4}, {2, 0, 0}, Eigen::Vector3d::UnitZ()));
  const SceneContext ctx = w.scene.context();
  const TileInput tile = w.scene.tile("a");
  const DepthMaps depth = render(ctx);
  auto run = [&] {
    graph::NodeHarness h(registry(), "CoarseVisibility");
    h.input("scene", ctx).input("tile", tile).input("depth", depth).run();
    return h.output<Candidates>("candidates");
  };
  const Candidates parallel = run();
  Candidates serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = run();
  }
  ASSERT_EQ(parallel.face_offsets, serial.face_offsets);
  ASSERT_EQ(parallel.vertex_views, serial.vertex_views);
  ASSERT_EQ(parallel.entries.size(), serial.entries.size());
  for (std::size_t i = 0; i < parallel.entries.size(); ++i) {
    EXPECT_EQ(parallel.entries[i].view, serial.entries[i].view);
    EXPECT_EQ(parallel.entries[i].status, serial.entries[i].status);
    EXPECT_EQ(parallel.entries[i].depth, serial.entries[i].depth);
  }
  // Entries of a face are sorted by view.
  for (std::size_t f = 0; f < parallel.num_faces(); ++f) {
    const auto e = parallel.of_face(f);
    EXPECT_TRUE(std::is_sorted(e.begin(), e.end(), [](const Candidate& a, const Candidate& b) { return a.view < b.view; }));
  }
}

}  // namespace
}  // namespace utx::nodes
