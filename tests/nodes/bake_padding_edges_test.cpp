// Which face edges a chart's padding continues with the photo: edges shared with another face and
// the open edges where the tile was cut from its neighbour, not the rim of a separate surface.

#include <gtest/gtest.h>

#include "nodes/bake/padding_edges.h"

namespace utx::nodes::bake {
namespace {

// Ground: a 10 x 10 grid of unit squares over [0, 10]^2 at z = 0, two triangles each. Roof: a
// 2 x 2 square at z = 5 over [4, 6]^2, not connected to the ground (as the box of a building
// meshed apart from the terrain). Returns the index of the roof's first face.
std::uint32_t ground_and_roof(scene::TriangleMesh& mesh) {
  for (int y = 0; y <= 10; ++y)
    for (int x = 0; x <= 10; ++x) mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  const auto at = [](int x, int y) { return static_cast<std::uint32_t>(y * 11 + x); };
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      mesh.faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      mesh.faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  const auto roof = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.emplace_back(4.0f, 4.0f, 5.0f);
  mesh.vertices.emplace_back(6.0f, 4.0f, 5.0f);
  mesh.vertices.emplace_back(6.0f, 6.0f, 5.0f);
  mesh.vertices.emplace_back(4.0f, 6.0f, 5.0f);
  const auto first_roof_face = static_cast<std::uint32_t>(mesh.faces.size());
  mesh.faces.push_back({roof, roof + 1, roof + 2});
  mesh.faces.push_back({roof, roof + 2, roof + 3});
  return first_roof_face;
}

scene::Box3 box_of(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  scene::Box3 box;
  box.extend(lo);
  box.extend(hi);
  return box;
}

TEST(PaddingEdges, TheTileCutAndSharedEdgesTakeThePhotoARoofRimDoesNot) {
  scene::TriangleMesh mesh;
  const std::uint32_t roof = ground_and_roof(mesh);
  const std::vector<std::uint8_t> edges = photo_padding_edges(mesh, box_of({0, 0, 0}, {10, 10, 5}));
  ASSERT_EQ(edges.size(), mesh.faces.size());
  // Every ground edge either is shared or lies on the cell's outline.
  for (std::uint32_t f = 0; f < roof; ++f) EXPECT_EQ(edges[f], 7) << "ground face " << f;
  // Roof face {0, 1, 2}: edges 0 (y = 4) and 1 (x = 6) are its rim, edge 2 the shared diagonal.
  EXPECT_EQ(edges[roof], 0b100);
  // Roof face {0, 2, 3}: edge 0 is the diagonal, edges 1 (y = 6) and 2 (x = 4) the rim.
  EXPECT_EQ(edges[roof + 1], 0b001);
}

// A tiles.json box may be the tile's cell, with the overlap's faces reaching past it: an open edge
// beyond a side is the cut as well.
TEST(PaddingEdges, OpenEdgesBeyondTheBoxAreTheCutToo) {
  scene::TriangleMesh mesh;
  const std::uint32_t roof = ground_and_roof(mesh);
  const std::vector<std::uint8_t> edges = photo_padding_edges(mesh, box_of({0.5, 0.5, 0}, {9.5, 9.5, 5}));
  for (std::uint32_t f = 0; f < roof; ++f) EXPECT_EQ(edges[f], 7) << "ground face " << f;
  EXPECT_EQ(edges[roof], 0b100);
}

// The roof moved next to the outline (within two edge lengths of it) counts as cut there: the rule
// cannot tell a rim close to the cut from the cut, and the photo is what Bake took before.
TEST(PaddingEdges, ARimWithinTwoEdgeLengthsOfTheOutlineCountsAsTheCut) {
  scene::TriangleMesh mesh;
  const std::uint32_t roof = ground_and_roof(mesh);
  for (std::uint32_t v = static_cast<std::uint32_t>(mesh.vertices.size()) - 4; v < mesh.vertices.size(); ++v)
    mesh.vertices[v].x() += 3.5f;  // the roof spans x 7.5 .. 9.5; the box side is at x = 10
  const std::vector<std::uint8_t> edges = photo_padding_edges(mesh, box_of({0, 0, 0}, {10, 10, 5}));
  EXPECT_EQ(edges[roof], 0b110);      // x = 9.5 (edge 1) is within 2 of x = 10; y = 4 (edge 0) is not
  EXPECT_EQ(edges[roof + 1], 0b001);  // y = 6 and x = 7.5: neither
}

}  // namespace
}  // namespace utx::nodes::bake
