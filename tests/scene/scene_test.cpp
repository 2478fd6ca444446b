#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/colmap.h"
#include "scene/image_write.h"
#include "scene/local_origin.h"
#include "scene/raycaster.h"
#include "scene/scene.h"
#include "scene/scene_json.h"
#include "scene/tiles_json.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

void grey_png(const std::filesystem::path& path, int w, int h) {
  std::filesystem::create_directories(path.parent_path());
  write_image(path, w, h, 3, std::vector<float>(static_cast<std::size_t>(w) * h * 3, 0.2f), Encoding::Srgb8);
}

// A small valid scene: two 32x24 photos, one tile.
void write_valid_scene(const TempDir& dir) {
  dir.write("colmap/cameras.txt", "1 PINHOLE 32 24 30 30 16 12\n");
  dir.write("colmap/images.txt", "1 1 0 0 0 0 0 5 1 a.png\n\n2 1 0 0 0 1 0 5 1 b.png\n\n");
  grey_png(dir / "images" / "a.png", 32, 24);
  grey_png(dir / "images" / "b.png", 32, 24);
  dir.write("tiles/t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 0]},
                              "cameras": ["b.png"], "extra": 1}]})");
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": "tiles.json"})");
}

TEST(LoadScene, ReadsAValidSceneFromItsFolder) {
  TempDir dir;
  write_valid_scene(dir);
  const Scene scene = load_scene(dir.path());
  ASSERT_EQ(scene.views.size(), 2u);
  ASSERT_EQ(scene.tiles.size(), 1u);
  EXPECT_EQ(scene.tiles[0].id, "0_0");
  EXPECT_EQ(scene.tiles[0].mesh_path, dir / "tiles/t.ply");
  EXPECT_EQ(scene.tile_views(scene.tiles[0]), std::vector<std::size_t>{1});
  EXPECT_EQ(*scene.find_view("a.png"), 0u);
  EXPECT_DOUBLE_EQ(scene.bounds().max.x(), 1.0);
}

TEST(LoadScene, SceneAndTilesJsonRoundTrip) {
  TempDir dir;
  write_valid_scene(dir);
  const Scene scene = load_scene(dir / "scene.json");
  write_tiles_json(scene.tiles, dir / "copy" / "tiles.json");
  SceneDescription d{CameraFormat::Colmap, dir / "colmap", dir / "images", dir / "copy" / "tiles.json"};
  write_scene_json(d, dir / "copy" / "scene.json");
  const Scene again = load_scene(dir / "copy");
  ASSERT_EQ(again.tiles.size(), 1u);
  EXPECT_EQ(std::filesystem::weakly_canonical(again.tiles[0].mesh_path), std::filesystem::weakly_canonical(dir / "tiles/t.ply"));
  EXPECT_EQ(again.tiles[0].cameras, scene.tiles[0].cameras);
  EXPECT_EQ(again.tiles[0].box.max, scene.tiles[0].box.max);
  EXPECT_EQ(again.views.size(), 2u);
}

TEST(LocalOrigin, ZeroNearTheOriginElseTheCentreOnAHundredMetreGrid) {
  Box3 near;
  near.extend(Eigen::Vector3d(-2000, -50, 0));
  near.extend(Eigen::Vector3d(2048, 300, 40));
  EXPECT_EQ(choose_local_origin(near), Eigen::Vector3d::Zero());
  EXPECT_EQ(choose_local_origin(Box3{}), Eigen::Vector3d::Zero());
  Box3 utm;
  utm.extend(Eigen::Vector3d(499958.7, 3999958.7, 98.6));
  utm.extend(Eigen::Vector3d(500041.3, 4000041.3, 121.6));
  EXPECT_EQ(choose_local_origin(utm), Eigen::Vector3d(500000, 4000000, 100));
  Box3 beyond_reach;
  beyond_reach.extend(Eigen::Vector3d(2000, 0, 0));
  beyond_reach.extend(Eigen::Vector3d(2200, 10, 10));
  EXPECT_EQ(choose_local_origin(beyond_reach), Eigen::Vector3d(2100, 0, 0));
}

// The scene of write_valid_scene moved by a UTM-sized offset: cameras, boxes and mesh come back in
// the local frame, exactly where they are in the unmoved scene.
TEST(LoadScene, FarSceneIsMovedToItsLocalOrigin) {
  TempDir near_dir, far_dir;
  write_valid_scene(near_dir);
  write_valid_scene(far_dir);
  const Eigen::Vector3d offset(500000, 4000000, 100);
  // Camera 2 turned by 180 degrees about y (q = (0, 0, 1, 0), R = diag(-1, 1, -1)): t' = t - R offset.
  near_dir.write("colmap/images.txt", "1 1 0 0 0 0 0 5 1 a.png\n\n2 0 0 1 0 0 0 5 1 b.png\n\n");
  far_dir.write("colmap/images.txt", "1 1 0 0 0 -500000 -4000000 -95 1 a.png\n\n2 0 0 1 0 500000 -4000000 105 1 b.png\n\n");
  far_dir.write("tiles/t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                               "500000 4000000 100\n500001 4000000 100\n500000 4000001 100\n3 0 1 2\n");
  far_dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply",
                                  "box": {"min": [500000, 4000000, 100], "max": [500001, 4000001, 100]}, "cameras": ["b.png"]}]})");
  const Scene near = load_scene(near_dir.path()), far = load_scene(far_dir.path());
  EXPECT_EQ(near.origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(far.origin, offset);
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_TRUE(far.views[v].camera.rotation().isApprox(near.views[v].camera.rotation(), 1e-15));
    EXPECT_LT((far.views[v].camera.translation() - near.views[v].camera.translation()).norm(), 1e-9) << v;
  }
  EXPECT_EQ(far.tiles[0].box.min, near.tiles[0].box.min);
  EXPECT_EQ(far.tiles[0].box.max, near.tiles[0].box.max);
  const TriangleMesh far_mesh = far.load_tile_mesh(far.tiles[0]), near_mesh = near.load_tile_mesh(near.tiles[0]);
  EXPECT_EQ(far_mesh.vertices, near_mesh.vertices);
}

TEST(LoadScene, GeoreferenceIsReadAndWrittenBack) {
  TempDir dir;
  write_valid_scene(dir);
  EXPECT_FALSE(load_scene(dir.path()).georeference.has_value());
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": "tiles.json",
                              "georeference": {"lat": 50.8225, "lon": -0.1372, "height": 12.5}})");
  const Scene scene = load_scene(dir.path());
  ASSERT_TRUE(scene.georeference.has_value());
  EXPECT_EQ(scene.georeference->lat, 50.8225);
  EXPECT_EQ(scene.georeference->lon, -0.1372);
  EXPECT_EQ(scene.georeference->height, 12.5);
  SceneDescription d = read_scene_json(dir / "scene.json");
  write_scene_json(d, dir / "copy" / "scene.json");
  const SceneDescription again = read_scene_json(dir / "copy" / "scene.json");
  ASSERT_TRUE(again.georeference.has_value());
  EXPECT_EQ(again.georeference->lon, -0.1372);
}

TEST(LoadSceneErrors, BadGeoreferenceNamesTheKey) {
  TempDir dir;
  write_valid_scene(dir);
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images",
                              "georeference": {"lat": 95, "lon": "east", "height": 0}})");
  try {
    load_scene(dir.path());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"georeference.lat\" is 95, outside [-90, 90] degrees"));
    EXPECT_THAT(e.what(), HasSubstr("\"georeference.lon\" must be a number"));
  }
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "georeference": [1, 2]})");
  EXPECT_THROW(load_scene(dir.path()), SceneError);
}

TEST(LoadSceneErrors, EveryProblemIsReportedAtOnce) {
  TempDir dir;
  write_valid_scene(dir);
  // a.png missing, b.png the wrong size, c.png unreadable, camera 7 unknown, camera 2 zero focal.
  std::filesystem::remove(dir / "images" / "a.png");
  grey_png(dir / "images" / "b.png", 20, 24);
  dir.write("images/c.png", "not a png");
  dir.write("colmap/cameras.txt", "1 PINHOLE 32 24 30 30 16 12\n2 SIMPLE_PINHOLE 32 24 0 16 12\n");
  dir.write("colmap/images.txt",
            "1 1 0 0 0 0 0 5 1 a.png\n\n2 1 0 0 0 1 0 5 1 b.png\n\n3 1 0 0 0 1 0 5 1 c.png\n\n4 1 0 0 0 1 0 5 7 d.png\n\n");
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/none.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 0]},
                              "cameras": ["b.png", "zzz.png"]}]})");
  try {
    load_scene(dir.path());
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("a.png': does not exist"));
    EXPECT_THAT(m, HasSubstr("b.png' is 20x24 but its camera says 32x24"));
    EXPECT_THAT(m, HasSubstr("c.png"));
    EXPECT_THAT(m, HasSubstr("cameras.txt:2 (camera 2): focal length must be positive"));
    EXPECT_THAT(m, HasSubstr("image 'd.png'): unknown camera id 7"));
    EXPECT_THAT(m, HasSubstr("tile '0_0'): mesh file"));
    EXPECT_THAT(m, HasSubstr("tile '0_0'): names unknown camera 'zzz.png'"));
  }
}

TEST(LoadSceneErrors, BadJsonFilesNameTheKey) {
  TempDir dir;
  write_valid_scene(dir);
  dir.write("scene.json", R"({"cameras": {"format": "meshroom", "path": "colmap"}, "images": "images"})");
  try {
    load_scene(dir.path());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.json"));
    EXPECT_THAT(e.what(), HasSubstr("cameras.format"));
  }
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": "tiles.json"})");
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply", "box": {"min": [0, 0], "max": [1, 1, 0]}}]})");
  try {
    load_scene(dir.path());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiles[0] (tile '0_0'): \"box\""));
  }
  dir.write("scene.json", "{ not json");
  EXPECT_THROW(load_scene(dir.path()), SceneError);
  EXPECT_THROW(load_scene(dir / "nowhere"), SceneError);
}

// Tile ids become folder and file names under --out: anything that could leave the output folder,
// hide a file or collide on a case-insensitive file system is refused at load.
TEST(LoadSceneErrors, TileIdsOutsideTheSafeSetAreRefused) {
  TempDir dir;
  write_valid_scene(dir);
  const std::string box = R"("mesh": "tiles/t.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 0]})";
  std::string list;
  for (const std::string& id : std::vector<std::string>{"../../escaped", "a/b", ".hidden", "..", "a b", "back\\\\slash",
                                                       std::string(65, 'x'), "Ok_1", "ok_1", "fine-2.v3"})
    list += std::string(list.empty() ? "" : ",") + R"({"id": ")" + id + R"(", )" + box + "}";
  dir.write("tiles.json", R"({"tiles": [)" + list + "]}");
  try {
    load_scene(dir.path());
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("tile '../../escaped'): id starts with '.'"));
    EXPECT_THAT(m, HasSubstr("tile 'a/b'): id contains '/'"));
    EXPECT_THAT(m, HasSubstr("tile '.hidden'): id starts with '.'"));
    EXPECT_THAT(m, HasSubstr("tile '..'): id starts with '.'"));
    EXPECT_THAT(m, HasSubstr("tile 'a b'): id contains byte 0x20"));
    EXPECT_THAT(m, HasSubstr("tile 'back\\slash'): id contains '\\'"));
    EXPECT_THAT(m, HasSubstr("id is 65 characters long (at most 64)"));
    EXPECT_THAT(m, HasSubstr("tile 'ok_1'): id appears twice"));
    EXPECT_THAT(m, ::testing::Not(HasSubstr("fine-2.v3")));
    EXPECT_THAT(m, HasSubstr("has 8 problem(s)"));
  }
}

// Found by fuzz_scene_json / fuzz_tiles_json: nlohmann reports a number beyond a double with an
// out_of_range exception, not a parse_error, and it used to escape as an abort.
TEST(LoadSceneErrors, NumberTooLargeForADoubleIsInvalidJson) {
  TempDir dir;
  write_valid_scene(dir);
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 1e999]}}]})");
  try {
    load_scene(dir.path());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiles.json: invalid JSON"));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  }
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": 1e999})");
  try {
    load_scene(dir.path());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.json': invalid JSON"));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  }
}

// The real drone scene: 18 photos, PINHOLE, ENU metres, cameras 33-45 m above the ground.
TEST(BrightonBeach, CamerasFlyAboveTheMeshAndSeeItsCentre) {
  const std::filesystem::path root = std::filesystem::path(UTEXGEN_TEST_DATA_DIR) / "brighton_beach_1000";
  if (!std::filesystem::exists(root / "model_txt")) GTEST_SKIP() << "test data not present";
  TempDir dir;
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": ")" + (root / "model_txt").string() +
                              R"("}, "images": ")" + (root / "images").string() + R"("})");
  const Scene scene = load_scene(dir.path());  // also checks every photo's size against its camera
  ASSERT_EQ(scene.views.size(), 18u);
  EXPECT_EQ(scene.views.front().name, "DJI_0018.JPG");
  EXPECT_EQ(scene.views.front().camera.intrinsics().model, CameraModel::Pinhole);
  EXPECT_EQ(scene.views.front().camera.width(), 1000);

  MeshReport report;
  const TriangleMesh mesh = load_mesh(root / "mesh_odm_laz_25cm_enu.ply", &report);
  EXPECT_EQ(mesh.num_vertices(), 63180u);
  EXPECT_NEAR(static_cast<double>(mesh.num_faces()), 125757.0, 10.0);  // a few degenerate faces may go

  RayCaster caster;
  caster.add_mesh(mesh);
  caster.commit();
  int principal_rays_on_ground = 0;
  for (const View& v : scene.views) {
    SCOPED_TRACE(v.name);
    const Eigen::Vector3f c = v.camera.center().cast<float>();
    // Above the mesh: nothing overhead, and the ground (where there is mesh) 20-80 m below.
    EXPECT_FALSE(caster.occluded(c, Eigen::Vector3f(0, 0, 1)));
    const RayHit down = caster.intersect(c, Eigen::Vector3f(0, 0, -1));
    if (down.hit()) {
      EXPECT_GT(down.t, 20.0f);
      EXPECT_LT(down.t, 80.0f);
    }
    // The ray through the image centre meets the ground at a plausible range, and that point
    // projects back to the image centre.
    const Eigen::Vector2d centre(v.camera.width() / 2.0, v.camera.height() / 2.0);
    const Eigen::Vector3d dir = v.camera.unproject_direction(centre);
    const RayHit hit = caster.intersect(c, dir.cast<float>());
    if (!hit.hit()) continue;  // the forest strip has no mesh
    ++principal_rays_on_ground;
    EXPECT_GT(hit.t, 25.0f);
    EXPECT_LT(hit.t, 90.0f);
    Eigen::Vector2d px;
    ASSERT_TRUE(v.camera.project(v.camera.center() + hit.t * dir, px));
    EXPECT_NEAR((px - centre).norm(), 0.0, 0.05);
  }
  EXPECT_GE(principal_rays_on_ground, 12);  // most photos look at meshed ground
}

}  // namespace
}  // namespace utx::scene
