// Filling the faces no photo textures: the harmonic fill of vertex colours over each unseen
// region (checked against the mean-value property computed here from the mesh), the charts it is
// baked into, and Bake end to end: every face of a tile ends up coloured, except regions that
// touch no textured face.

#include <algorithm>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "bake_test_scene.h"
#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/bake/baked_tile.h"
#include "nodes/bake/fill_chart.h"
#include "nodes/bake/register.h"
#include "nodes/bake/unseen_fill.h"
#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx {
namespace {

using nodes::bake::fill_unseen_faces;
using nodes::bake::unseen_region_boundary;

// Faces whose centroid lies in [x0, x1] are unseen.
std::vector<std::uint8_t> unseen_band(const scene::TriangleMesh& mesh, double x0, double x1) {
  std::vector<std::uint8_t> unseen(mesh.num_faces(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const double x = mesh.face_centroid(f).x();
    unseen[f] = x > x0 && x < x1;
  }
  return unseen;
}

std::vector<std::set<std::uint32_t>> neighbours_in(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& faces) {
  std::vector<std::set<std::uint32_t>> out(mesh.num_vertices());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (!faces[f]) continue;
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      out[t[k]].insert(t[(k + 1) % 3]);
      out[t[k]].insert(t[(k + 2) % 3]);
    }
  }
  return out;
}

TEST(UnseenFill, BoundaryIsTheVerticesSharedWithTexturedFaces) {
  const scene::TriangleMesh mesh = bake_test::plane_grid(6, 2, 0, 6, 0, 2, 0);
  const auto unseen = unseen_band(mesh, 2, 4);  // columns 2 and 3
  const auto boundary = unseen_region_boundary(mesh, unseen);
  // The vertex columns x = 2 and x = 4, three rows each.
  ASSERT_EQ(boundary.size(), 6u);
  for (const std::uint32_t v : boundary) EXPECT_TRUE(mesh.vertices[v].x() == 2.0f || mesh.vertices[v].x() == 4.0f) << v;
}

TEST(UnseenFill, EveryUnseenVertexIsTheMeanOfItsNeighboursAndStaysWithinTheBoundaryColours) {
  const scene::TriangleMesh mesh = bake_test::plane_grid(12, 5, 0, 12, 0, 5, 0);
  const auto unseen = unseen_band(mesh, 3, 9);
  const auto boundary = unseen_region_boundary(mesh, unseen);
  std::vector<Eigen::Vector3f> colour;
  for (const std::uint32_t v : boundary) {  // dark on the left, bright on the right, a tint varying with y
    const float y = mesh.vertices[v].y() / 5.0f;
    colour.push_back(mesh.vertices[v].x() < 6 ? Eigen::Vector3f(0.1f, 0.2f, 0.1f + 0.2f * y)
                                              : Eigen::Vector3f(0.9f, 0.6f, 0.3f));
  }
  const auto fill = fill_unseen_faces(mesh, unseen, boundary, colour);
  EXPECT_EQ(fill.filled_faces.size(), static_cast<std::size_t>(std::count(unseen.begin(), unseen.end(), 1)));
  EXPECT_TRUE(fill.isolated_faces.empty());

  const std::set<std::uint32_t> on_boundary(boundary.begin(), boundary.end());
  const auto neighbours = neighbours_in(mesh, unseen);
  std::size_t checked = 0;
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) {
    if (neighbours[v].empty() || on_boundary.count(v)) continue;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const std::uint32_t w : neighbours[v]) mean += fill.vertex_colour[w] / static_cast<float>(neighbours[v].size());
    EXPECT_LT((fill.vertex_colour[v] - mean).cwiseAbs().maxCoeff(), 1e-5f) << "vertex " << v;
    EXPECT_GE(fill.vertex_colour[v].minCoeff(), 0.1f - 1e-5f);
    EXPECT_LE(fill.vertex_colour[v].maxCoeff(), 0.9f + 1e-5f);
    ++checked;
  }
  EXPECT_EQ(checked, 5u * 6u);  // vertex columns x = 4..8, every row (the mesh border rows too)
  // From dark to bright across the hole, along the middle row.
  float previous = -1;
  for (std::uint32_t i = 3; i <= 9; ++i) {
    const float red = fill.vertex_colour[2 * 13 + i].x();
    EXPECT_GT(red, previous) << "column " << i;
    previous = red;
  }
  for (const std::uint32_t v : boundary)
    EXPECT_EQ(fill.vertex_colour[v], colour[static_cast<std::size_t>(
                                         std::find(boundary.begin(), boundary.end(), v) - boundary.begin())]);
}

TEST(UnseenFill, RegionTouchingNoTexturedFaceIsLeftAndListed) {
  scene::TriangleMesh mesh = bake_test::plane_grid(4, 2, 0, 4, 0, 2, 0);
  const std::size_t first_faces = mesh.num_faces();
  bake_test::append_mesh(mesh, bake_test::plane_grid(2, 2, 10, 12, 0, 2, 0));  // a separate island
  std::vector<std::uint8_t> unseen(mesh.num_faces(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) unseen[f] = f >= first_faces || mesh.face_centroid(f).x() > 3;
  const auto boundary = unseen_region_boundary(mesh, unseen);
  const auto fill = fill_unseen_faces(mesh, unseen, boundary,
                                      std::vector<Eigen::Vector3f>(boundary.size(), Eigen::Vector3f(0.3f, 0.4f, 0.5f)));
  EXPECT_EQ(fill.isolated_faces.size(), mesh.num_faces() - first_faces);
  for (const std::uint32_t f : fill.isolated_faces) EXPECT_GE(f, first_faces);
  EXPECT_EQ(fill.filled_faces.size(), 4u);  // the last column of the first plane
  for (const std::uint32_t f : fill.filled_faces)
    for (const std::uint32_t v : mesh.faces[f])  // one colour on the boundary: the same everywhere inside
      EXPECT_LT((fill.vertex_colour[v] - Eigen::Vector3f(0.3f, 0.4f, 0.5f)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(UnseenFill, SizesThatDisagreeAreRejected) {
  const scene::TriangleMesh mesh = bake_test::plane_grid(2, 1, 0, 2, 0, 1, 0);
  EXPECT_THROW(unseen_region_boundary(mesh, std::vector<std::uint8_t>(3, 0)), std::invalid_argument);
  const std::vector<std::uint8_t> unseen = {1, 1, 0, 0};
  EXPECT_THROW(fill_unseen_faces(mesh, unseen, {1, 4}, {Eigen::Vector3f::Zero()}), std::invalid_argument);
  EXPECT_THROW(fill_unseen_faces(mesh, unseen, {99}, {Eigen::Vector3f::Zero()}), std::invalid_argument);
}

TEST(FillChart, TexelsHoldTheLinearInterpolationOfTheVertexColours) {
  scene::TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.faces = {{2, 0, 1}};
  const int padding = 2;
  nodes::bake::Chart chart = nodes::bake::make_fill_chart(mesh, 0, padding);
  chart.x = 3, chart.y = 1;
  ASSERT_EQ(chart.width, nodes::bake::kFillChartLegTexels + 2 * padding);
  nodes::PageImage page;
  page.width = chart.x + chart.width + 2, page.height = chart.y + chart.height + 2;
  page.srgb8.assign(static_cast<std::size_t>(page.width) * page.height * 3, 7);
  const std::vector<Eigen::Vector3f> colour = {{0.2f, 0.2f, 0.2f}, {0.8f, 0.2f, 0.2f}, {0.2f, 0.8f, 0.2f}};
  const std::size_t inside = nodes::bake::bake_fill_chart(chart, colour, page);
  EXPECT_GT(inside, 0u);
  // Each corner's texel position must show that vertex's colour, whichever corner of the face it is.
  for (std::size_t k = 0; k < chart.vertices.size(); ++k) {
    const Eigen::Vector2d uv = chart.texel_uv[k];
    const Eigen::Vector3f expected = colour[chart.vertices[k]];
    // The texel whose centre is nearest to the corner, inside the chart: within one texel's change.
    const int i = std::clamp(static_cast<int>(uv.x()), 0, chart.width - 1), j = std::clamp(static_cast<int>(uv.y()), 0, chart.height - 1);
    const std::uint8_t* texel = &page.srgb8[(static_cast<std::size_t>(chart.y + j) * page.width + chart.x + i) * 3];
    for (int c = 0; c < 3; ++c) {
      const float linear = scene::srgb_to_linear(texel[c] / 255.0f);
      EXPECT_NEAR(linear, expected[c], 0.6f / nodes::bake::kFillChartLegTexels + 0.01f) << "vertex " << chart.vertices[k];
    }
  }
  // Nothing outside the chart's rectangle is touched.
  for (int j = 0; j < page.height; ++j)
    for (int i = 0; i < page.width; ++i) {
      const bool in_chart = i >= chart.x && i < chart.x + chart.width && j >= chart.y && j < chart.y + chart.height;
      if (!in_chart) {
        EXPECT_EQ(page.srgb8[(static_cast<std::size_t>(j) * page.width + i) * 3], 7) << i << "," << j;
      }
    }
}

// Bake end to end on a plane seen by two photos of one flat colour: the hole the labeling leaves
// is filled with that colour, the island nothing textures stays grey.
constexpr int kFlatWidth = 128, kFlatHeight = 96;
constexpr double kFlatFocal = 110, kFlatPlaneZ = 4;
const Eigen::Vector3f kPhotoColour(0.45f, 0.25f, 0.12f);

struct FlatScene {
  std::filesystem::path root;
  std::shared_ptr<scene::Scene> scene = std::make_shared<scene::Scene>();
  std::shared_ptr<scene::ImageStore> images = std::make_shared<scene::ImageStore>();
  std::shared_ptr<scene::TriangleMesh> mesh = std::make_shared<scene::TriangleMesh>();
  nodes::Labeling labeling;
  std::size_t hole_faces = 0, island_faces = 0;
};

FlatScene flat_scene(const std::string& name) {
  FlatScene fx;
  fx.root = bake_test::fresh_dir(name);
  for (const auto& [file, centre] : {std::pair{"left.png", Eigen::Vector3d(0, 0, 0)}, {"right.png", {0.35, 0.05, 0}}}) {
    scene::View view;
    view.name = file;
    view.image_path = fx.root / file;
    view.camera = bake_test::camera_at(centre, kFlatWidth, kFlatHeight, kFlatFocal);
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(kFlatWidth) * kFlatHeight * 3);
    for (std::size_t p = 0; p < pixels.size(); ++p) pixels[p] = scene::srgb8_from_linear(kPhotoColour[p % 3]);
    scene::write_srgb8_image(view.image_path, kFlatWidth, kFlatHeight, 3, pixels);
    fx.scene->views.push_back(view);
  }
  *fx.mesh = bake_test::plane_grid(24, 18, -1.2, 1.2, -0.9, 0.9, kFlatPlaneZ);
  const std::size_t plane_faces = fx.mesh->num_faces();
  bake_test::append_mesh(*fx.mesh, bake_test::plane_grid(3, 3, 5, 5.3, 5, 5.3, kFlatPlaneZ));  // outside every photo
  for (std::size_t f = 0; f < fx.mesh->num_faces(); ++f) {
    const Eigen::Vector3d c = fx.mesh->face_centroid(f);
    int view = c.x() < 0 ? 0 : 1;
    const bool hole = c.x() > 0.5 && c.x() < 0.8 && c.y() > 0.3 && c.y() < 0.6;
    if (hole || f >= plane_faces) view = nodes::kNoView;
    fx.hole_faces += hole;
    fx.island_faces += f >= plane_faces;
    fx.labeling.face_view.push_back(view);
  }
  return fx;
}

Eigen::Vector3f unadjusted(const Eigen::Vector3f&) { return Eigen::Vector3f::Zero(); }

nodes::BakedTile bake(const FlatScene& fx, nlohmann::json params = nlohmann::json::object()) {
  graph::Registry registry;
  nodes::register_bake(registry);
  graph::NodeHarness h(registry, "Bake");
  for (auto& [k, v] : params.items()) h.param(k, v);
  nodes::TileInput tile;
  tile.id = "t0";
  tile.mesh = fx.mesh;
  tile.output_dir = fx.root / "tiles" / "t0";
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &unadjusted);
  h.input("scene", nodes::SceneContext{fx.scene, fx.images, fx.root / "global"})
      .input("tile", tile)
      .input("labeling", fx.labeling)
      .input("patches", patches);
  h.run();
  return h.output<nodes::BakedTile>("result");
}

std::vector<std::size_t> sidecar_filled_faces(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in).at("filled_faces").get<std::vector<std::size_t>>();
}

TEST(BakeFill, FacesWithoutAPhotoTakeTheColourAroundThemAndOnlyTheIslandStaysGrey) {
  const FlatScene fx = flat_scene("bake_fill");
  ASSERT_GT(fx.hole_faces, 0u);
  const nodes::BakedTile result = bake(fx);
  EXPECT_EQ(result.filled_faces, fx.hole_faces);
  EXPECT_EQ(result.untextured_faces, fx.island_faces);
  EXPECT_EQ(result.textured_faces + result.filled_faces + result.untextured_faces, fx.mesh->num_faces());

  const bake_test::ObjFile obj = bake_test::read_obj(result.obj_path);
  const bake_test::Sidecar sidecar = bake_test::read_sidecar(result.faces_json_path);
  const auto filled = sidecar_filled_faces(result.faces_json_path);
  ASSERT_EQ(filled.size(), fx.hole_faces);
  std::map<std::string, scene::ImageRegion> pages;
  for (auto& [material, file] : obj.material_maps) pages[material] = fx.images->read_rgb(result.obj_path.parent_path() / file);
  for (const std::size_t k : filled) {
    ASSERT_LT(k, obj.faces.size());
    const std::uint32_t f = sidecar.tile_face[k];
    EXPECT_EQ(fx.labeling.face_view[f], nodes::kNoView) << "OBJ face " << k;
    EXPECT_EQ(sidecar.face_view[k], -1);
    ASSERT_NE(obj.face_material[k], "untextured");
    ASSERT_GE(obj.face_uv[k][0], 0);
    // The texel under the face's centroid shows the photos' colour.
    Eigen::Vector2f uv = Eigen::Vector2f::Zero();
    for (int c = 0; c < 3; ++c) uv += obj.texcoords[obj.face_uv[k][c]] / 3.0f;
    const scene::ImageRegion& page = pages.at(obj.face_material[k]);
    const Eigen::Vector3f seen = page.bilinear(uv.x() * page.rect().width(), (1.0 - uv.y()) * page.rect().height());
    EXPECT_LT((seen - kPhotoColour).cwiseAbs().maxCoeff(), 0.01f) << "OBJ face " << k;
  }
  std::size_t grey = 0;
  for (std::size_t k = 0; k < obj.faces.size(); ++k) grey += obj.face_material[k] == "untextured";
  EXPECT_EQ(grey, fx.island_faces);
}

TEST(BakeFill, SwitchedOffTheUnseenFacesKeepTheGreyMaterial) {
  const FlatScene fx = flat_scene("bake_no_fill");
  const nodes::BakedTile result = bake(fx, {{"fill_unseen", false}});
  EXPECT_EQ(result.filled_faces, 0u);
  EXPECT_EQ(result.untextured_faces, fx.hole_faces + fx.island_faces);
  EXPECT_TRUE(sidecar_filled_faces(result.faces_json_path).empty());
  const bake_test::ObjFile obj = bake_test::read_obj(result.obj_path);
  std::size_t grey = 0;
  for (std::size_t k = 0; k < obj.faces.size(); ++k) grey += obj.face_material[k] == "untextured";
  EXPECT_EQ(grey, fx.hole_faces + fx.island_faces);
}

}  // namespace
}  // namespace utx
