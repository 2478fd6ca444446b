#include <set>

#include <gtest/gtest.h>

#include "scene/scene_cut.h"
#include "scene/tiles_json.h"
#include "scene/tiling.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

// A flat 10 x 4 strip of unit squares (two triangles each) in the plane z = 0.
TriangleMesh strip() {
  TriangleMesh m;
  for (int y = 0; y <= 4; ++y)
    for (int x = 0; x <= 10; ++x) m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  auto id = [](int x, int y) { return static_cast<std::uint32_t>(y * 11 + x); };
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 10; ++x) {
      m.faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      m.faces.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return m;
}

TEST(Tiling, WithoutOverlapEveryFaceLandsInExactlyOneTile) {
  const TriangleMesh mesh = strip();
  const auto cells = grid_cells(mesh.bounds(), {2, 2, 0.0});
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[1].id, "1_0");
  std::size_t total = 0;
  for (const GridCell& c : cells) {
    const TriangleMesh part = extract_cell(mesh, c);
    // Cells are 5 x 2 squares: 20 triangles each.
    EXPECT_EQ(part.num_faces(), 20u) << c.id;
    EXPECT_EQ(part.num_vertices(), 18u) << c.id;  // 6 x 3 grid points
    total += part.num_faces();
  }
  EXPECT_EQ(total, mesh.num_faces());
}

TEST(Tiling, OverlapSharesABandOfFaces) {
  const TriangleMesh mesh = strip();
  // Cell size in x is 5. The column of squares x in [5, 6] has triangle centroids at x = 5.33
  // and 5.67. Overlap 0.1 grows the cell to 5.5: only the 4 triangles at 5.33 join; overlap 0.2
  // grows it to 6: all 8 join.
  const auto tight = grid_cells(mesh.bounds(), {2, 1, 0.1});
  EXPECT_EQ(extract_cell(mesh, tight[0]).num_faces(), 44u);
  const auto wide = grid_cells(mesh.bounds(), {2, 1, 0.2});
  const TriangleMesh left = extract_cell(mesh, wide[0]), right = extract_cell(mesh, wide[1]);
  EXPECT_EQ(left.num_faces(), 48u);   // 5 columns + the next one (8 triangles)
  EXPECT_EQ(right.num_faces(), 48u);
  EXPECT_DOUBLE_EQ(left.bounds().max.x(), 6.0);
  EXPECT_DOUBLE_EQ(right.bounds().min.x(), 4.0);
}

View camera_above(const std::string& name, double x, double y, double height, double focal) {
  Intrinsics in;
  in.model = CameraModel::SimplePinhole;
  in.width = 100, in.height = 100, in.fx = in.fy = focal, in.cx = 50, in.cy = 50;
  // Looking straight down: camera z = -world z, camera x = world x, camera y = -world y.
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Eigen::Vector3d centre(x, y, height);
  return {name, name, Camera(in, R, -R * centre)};
}

TEST(Tiling, CamerasAreAssignedByFrustumAndResolution) {
  Box3 box;
  box.min = Eigen::Vector3d(0, 0, 0);
  box.max = Eigen::Vector3d(10, 10, 1);
  const std::vector<View> views = {
      camera_above("over", 5, 5, 20, 100),      // all samples visible; GSD 19/100 = 0.19 m/px at the box top
      camera_above("far", 5, 5, 100, 100),      // sees it, GSD 0.99: more than 3x worse
      camera_above("beside", 100, 5, 20, 100),  // footprint +-10 m around x = 100: misses
  };
  const CameraAssignment a = assign_cameras(box, views, {3.0, 3});
  EXPECT_EQ(a.views, (std::vector<std::size_t>{0}));
  EXPECT_NEAR(a.best_gsd, 0.19, 1e-12);
  const CameraAssignment loose = assign_cameras(box, views, {1000.0, 3});
  EXPECT_EQ(loose.views, (std::vector<std::size_t>{0, 1}));
}

TEST(Tiling, ACameraCloserThanTheBoxSamplesIsFoundByItsOpticalAxis) {
  Box3 box;
  box.min = Eigen::Vector3d(0, 0, 0);
  box.max = Eigen::Vector3d(10, 10, 1);
  // 1 m above the top at (2.5, 2.5): footprint +-0.5 m holds none of the samples (0, 5, 10).
  const CameraAssignment a = assign_cameras(box, {camera_above("low", 2.5, 2.5, 2, 100)}, {3.0, 3});
  EXPECT_EQ(a.views, (std::vector<std::size_t>{0}));
  EXPECT_NEAR(a.best_gsd, 1.5 / 100, 1e-12);  // depth of the box centre
  // Looking away (up) it sees nothing.
  View up = camera_above("up", 2.5, 2.5, 2, 100);
  up.camera = Camera(up.camera.intrinsics(), Eigen::Matrix3d::Identity(), -Eigen::Vector3d(2.5, 2.5, 2));
  EXPECT_TRUE(assign_cameras(box, {up}, {3.0, 3}).views.empty());
}

TEST(CutScene, ACutWritesEveryTileAndAnIndexOfThem) {
  testing::TempDir dir;
  save_ply(strip(), dir / "strip.ply");
  CutOptions options;
  options.mesh = dir / "strip.ply";
  options.grid = {2, 1, 0.0};
  options.out = dir / "cut";
  const CutResult result = cut_scene(options);
  ASSERT_EQ(result.tiles.size(), 2u);
  EXPECT_EQ(result.tiles[0].faces + result.tiles[1].faces, strip().num_faces());
  EXPECT_FALSE(result.tiles[0].cameras.has_value());
  EXPECT_FALSE(result.wrote_scene_json);
  const std::vector<Tile> written = read_tiles_json(dir / "cut" / "tiles.json");
  ASSERT_EQ(written.size(), 2u);
  for (const Tile& tile : written) EXPECT_TRUE(std::filesystem::exists(tile.mesh_path)) << tile.id;
}

TEST(CutScene, BadInputIsASceneErrorAndNothingIsWritten) {
  testing::TempDir dir;
  CutOptions options;
  options.mesh = dir / "missing.ply";
  options.grid = {2, 2, 0.01};
  options.out = dir / "cut";
  EXPECT_THROW(cut_scene(options), SceneError);
  options.mesh.clear();  // no mesh, and no camera source that brings one
  EXPECT_THROW(cut_scene(options), SceneError);
  options.grid.nx = 0;
  EXPECT_THROW(cut_scene(options), SceneError);
  EXPECT_FALSE(std::filesystem::exists(dir / "cut"));
}

}  // namespace
}  // namespace utx::scene
