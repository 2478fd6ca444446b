#include <gtest/gtest.h>

#include "scene/raycaster.h"

namespace utx::scene {
namespace {

// Two unit squares: one in the plane z = 0, one in z = 2 shifted to x in [2, 3].
TriangleMesh square(float z, float x0) {
  TriangleMesh m;
  m.vertices = {{x0, 0, z}, {x0 + 1, 0, z}, {x0 + 1, 1, z}, {x0, 1, z}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(RayCaster, HitsTheRightMeshFaceAndDistance) {
  RayCaster caster;
  EXPECT_EQ(caster.add_mesh(square(0, 0)), 0u);
  EXPECT_EQ(caster.add_mesh(square(2, 2)), 1u);
  caster.commit();
  // Straight down onto (0.75, 0.25): below the diagonal 0-2, so face 0; t = 5.
  const RayHit a = caster.intersect({0.75f, 0.25f, 5}, {0, 0, -1});
  ASSERT_TRUE(a.hit());
  EXPECT_EQ(a.mesh, 0u);
  EXPECT_EQ(a.face, 0u);
  EXPECT_FLOAT_EQ(a.t, 5.0f);
  // Barycentrics: p = (1-u-v) v0 + u v1 + v v2 with v0 (0,0), v1 (1,0), v2 (1,1): v = 0.25, u = 0.5.
  EXPECT_NEAR(a.u, 0.5f, 1e-6f);
  EXPECT_NEAR(a.v, 0.25f, 1e-6f);
  const RayHit b = caster.intersect({2.25f, 0.75f, 5}, {0, 0, -1});
  ASSERT_TRUE(b.hit());
  EXPECT_EQ(b.mesh, 1u);
  EXPECT_EQ(b.face, 1u);
  EXPECT_FLOAT_EQ(b.t, 3.0f);
  EXPECT_FALSE(caster.intersect({5, 5, 5}, {0, 0, -1}).hit());
  EXPECT_FALSE(caster.intersect({0.5f, 0.5f, 5}, {0, 0, -1}, 0, 4.9f).hit());  // t_far before the plane
}

TEST(RayCaster, OccludedAndBatchAgreeWithSingleRays) {
  RayCaster caster;
  caster.add_mesh(square(0, 0));
  caster.commit();
  EXPECT_TRUE(caster.occluded({0.5f, 0.5f, 1}, {0, 0, -1}));
  EXPECT_FALSE(caster.occluded({0.5f, 0.5f, 1}, {0, 0, -1}, 0, 0.5f));
  EXPECT_FALSE(caster.occluded({0.5f, 0.5f, 1}, {0, 0, 1}));
  std::vector<Eigen::Vector3f> origins, directions;
  for (int i = 0; i < 600; ++i) {
    origins.emplace_back(-0.5f + 0.0025f * i, 0.3f, 1.0f);
    directions.emplace_back(0, 0, -1);
  }
  std::vector<RayHit> hits;
  caster.intersect_many(origins, directions, 0, 100, hits);
  ASSERT_EQ(hits.size(), origins.size());
  int hit_count = 0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const RayHit single = caster.intersect(origins[i], directions[i], 0, 100);
    EXPECT_EQ(hits[i].face, single.face) << i;
    hit_count += hits[i].hit();
  }
  // x from -0.5 in steps of 0.0025: x in [0, 1] for i in [200, 600) -> 400 rays, give or take the edge.
  EXPECT_NEAR(hit_count, 400, 1);
}

}  // namespace
}  // namespace utx::scene
