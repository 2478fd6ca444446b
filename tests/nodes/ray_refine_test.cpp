#include <cmath>

#include <gtest/gtest.h>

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

SceneIndexPacket build_index(const SceneContext& ctx) {
  graph::NodeHarness h(registry(), "SceneIndex");
  h.input("scene", ctx).run();
  return h.output<SceneIndexPacket>("index");
}

// Every face of the tile Undecided for every view, as if the depth maps could not tell.
Candidates all_undecided(const scene::TriangleMesh& mesh, std::uint32_t num_views) {
  Candidates c;
  c.face_offsets.push_back(0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    for (std::uint32_t v = 0; v < num_views; ++v) c.entries.push_back({v, PairStatus::Undecided, 0.8f, 8.0f, 10.0f});
    c.face_offsets.push_back(static_cast<std::uint32_t>(c.entries.size()));
  }
  c.vertex_offsets.assign(mesh.num_vertices() + 1, 0);
  return c;
}

Candidates refine(const SceneContext& ctx, const TileInput& tile, Candidates in, const SceneIndexPacket& index) {
  graph::NodeHarness h(registry(), "RayRefine");
  h.input("scene", ctx).input("tile", tile).input("candidates", std::move(in)).input("index", index).run();
  return h.output<Candidates>("candidates");
}

TEST(RayRefine, UndecidedPairBehindNeighbourTilesWallIsDropped) {
  testing::TestScene s;
  s.add_view("oblique", look_at({10, 0, 5}, {2, 0, 0}, Eigen::Vector3d::UnitZ()));
  s.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
  s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 6), box(0, -2, -1, 4, 2, 2));
  s.add_tile("b", merge({horizontal_plane(4, 8, -2, 2, 0, 6), wall_x(6, -3, 3, 0, 4, 6)}), box(4, -3, -1, 8, 3, 5));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("a");
  const Candidates out = refine(ctx, tile, all_undecided(*tile.mesh, 2), build_index(ctx));
  for (std::size_t f = 0; f < out.num_faces(); ++f) {
    const auto e = out.of_face(f);
    ASSERT_EQ(e.size(), 1u) << "face " << f;
    EXPECT_EQ(e[0].view, 1u);
    EXPECT_EQ(e[0].status, PairStatus::Visible);
    EXPECT_EQ(e[0].depth, 8.0f);  // decided entries keep their fields
  }
}

TEST(RayRefine, OwnTileOverhangOccludesThroughEmbree) {
  testing::TestScene s;
  s.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
  // A roof plate at z = 1 over x in [0, 1], inside tile a's own box (so the index is not asked).
  s.add_tile("a", merge({horizontal_plane(0, 4, -2, 2, 0, 8), horizontal_plane(-0.01, 1, -2.01, 2.01, 1, 2)}),
             box(-0.5, -2.5, -1, 4, 2.5, 3));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("a");
  const Candidates out = refine(ctx, tile, all_undecided(*tile.mesh, 1), build_index(ctx));
  const Eigen::Vector3d eye(2, 0, 8);
  std::size_t hidden = 0;
  for (std::size_t f = 0; f < 128; ++f) {  // the ground's faces come first
    const Eigen::Vector3d c = tile.mesh->face_centroid(f);
    const Eigen::Vector3d at_roof = c + (eye - c) / 8.0;  // where the ray to the camera crosses z = 1
    const bool under_roof = at_roof.x() >= -0.01 && at_roof.x() <= 1 && std::abs(at_roof.y()) <= 2.01;
    hidden += under_roof;
    EXPECT_EQ(out.of_face(f).size(), under_roof ? 0u : 1u) << "face " << f << " at " << c.transpose();
  }
  EXPECT_GT(hidden, 20u);
  for (std::size_t f = 128; f < out.num_faces(); ++f) EXPECT_EQ(out.of_face(f).size(), 1u) << "roof face " << f;
}

TEST(RayRefine, NeighboursCopyOfTheSameSurfaceInsideTheZoneIsNoOccluder) {
  testing::TestScene s;
  s.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
  s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 8), box(0, -2, -0.001, 4, 2, 0.001));
  // Tile b's slightly different copy of tile a's ground, 3 mm higher (inside the 4 mm zone of
  // uncertainty, beyond same_surface), just outside a's box.
  s.add_tile("b", merge({horizontal_plane(1, 3, -1, 1, 0.003, 4), horizontal_plane(0, 0.5, -1, -0.5, 4, 1)}),
             box(4, -2, -1, 8, 2, 5));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("a");
  graph::NodeHarness depth(registry(), "DepthRender");
  depth.input("scene", ctx).run();
  graph::NodeHarness coarse(registry(), "CoarseVisibility");
  coarse.input("scene", ctx).input("tile", tile).input("depth", depth.output<DepthMaps>("depth")).run();
  const Candidates& in = coarse.output<Candidates>("candidates");
  ASSERT_GT(coarse.stats().at("undecided_pairs"), 0.0);
  const Candidates out = refine(ctx, tile, in, build_index(ctx));
  EXPECT_EQ(out.entries.size(), in.entries.size());
  for (const Candidate& c : out.entries) EXPECT_EQ(c.status, PairStatus::Visible);
  EXPECT_EQ(out.vertex_views, in.vertex_views);
}

TEST(RayRefine, RejectsCandidatesOfAnotherMesh) {
  testing::TestScene s;
  s.add_view("top", look_at({2, 0, 8}, {2, 0, 0}));
  s.add_tile("a", horizontal_plane(0, 4, -2, 2, 0, 2), box(0, -2, -1, 4, 2, 1));
  const SceneContext ctx = s.context();
  const TileInput tile = s.tile("a");
  Candidates wrong = all_undecided(horizontal_plane(0, 1, 0, 1, 0, 3), 1);
  EXPECT_THROW(refine(ctx, tile, wrong, build_index(ctx)), std::invalid_argument);
}

}  // namespace
}  // namespace utx::nodes
