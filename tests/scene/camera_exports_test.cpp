// Cameras from NVM, Bundler and OpenDroneMap projects against the COLMAP model they were exported
// from (tests/scene/data/sfm_exports/README.md), and what the readers say about broken files.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/bundler.h"
#include "scene/camera_exports.h"
#include "scene/colmap.h"
#include "scene/nvm.h"
#include "scene/odm_coords.h"
#include "scene/odm_project.h"
#include "scene/scene_json.h"
#include "scene/scene_source.h"
#include "scene/utm.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::TempDir;

const fs::path kBrighton = fs::path(UTEXGEN_TEST_DATA_DIR) / "brighton_beach_1000";
const fs::path kExports = fs::path(UTEXGEN_SCENE_FIXTURES) / "sfm_exports";

std::string joined(const std::vector<std::string>& problems) {
  std::string all;
  for (const std::string& p : problems) all += p + "\n";
  return all;
}

// World points seen by a camera: a grid of pixels at depths of 20 to 60 m, as the reference
// camera sees them.
std::vector<Eigen::Vector3d> points_seen_by(const Camera& camera) {
  std::vector<Eigen::Vector3d> points;
  for (double u = 10; u < camera.width(); u += 140)
    for (double v = 10; v < camera.height(); v += 110)
      for (double depth : {20.0, 60.0}) {
        const Eigen::Vector3d ray = camera.unproject_direction({u, v});
        points.push_back(camera.center() + ray * (depth / camera.rotation().row(2).dot(ray)));
      }
  return points;
}

// Largest pixel distance between the projections of the same points by two cameras.
double worst_reprojection(const Camera& reference, const Camera& other) {
  double worst = 0;
  for (const Eigen::Vector3d& x : points_seen_by(reference)) {
    Eigen::Vector2d a, b;
    EXPECT_TRUE(reference.project(x, a));
    EXPECT_TRUE(other.project(x, b));
    worst = std::max(worst, (a - b).norm());
  }
  return worst;
}

void expect_same_poses(const std::vector<View>& colmap, const std::vector<View>& other, double max_pixels) {
  ASSERT_EQ(other.size(), colmap.size());
  for (std::size_t i = 0; i < colmap.size(); ++i) {
    SCOPED_TRACE(colmap[i].name);
    EXPECT_EQ(other[i].name, colmap[i].name);
    EXPECT_EQ(other[i].image_path, kBrighton / "images" / colmap[i].name);
    EXPECT_LT((other[i].camera.center() - colmap[i].camera.center()).norm(), 1e-9);
    EXPECT_LT((other[i].camera.rotation() - colmap[i].camera.rotation()).cwiseAbs().maxCoeff(), 1e-12);
    const Intrinsics &c = colmap[i].camera.intrinsics(), &o = other[i].camera.intrinsics();
    EXPECT_EQ(o.width, c.width);
    EXPECT_EQ(o.height, c.height);
    // Both formats keep one focal length, the mean of fx and fy, and put the principal point at
    // the image centre (which this model's is).
    EXPECT_NEAR(o.fx, (c.fx + c.fy) / 2, 1e-9);
    EXPECT_EQ(o.fy, o.fx);
    EXPECT_EQ(o.cx, c.cx);
    EXPECT_EQ(o.cy, c.cy);
    EXPECT_LT(worst_reprojection(colmap[i].camera, other[i].camera), max_pixels);
  }
}

TEST(CameraExports, NvmFromColmapHasTheColmapCameras) {
  const std::vector<View> colmap = read_colmap_model(kBrighton / "model_txt", kBrighton / "images");
  std::vector<std::string> problems;
  const std::vector<View> nvm = read_nvm_model(kExports / "brighton.nvm", kBrighton / "images", problems);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  // fx and fy differ by 0.05 px: at the image corner that moves a point by 0.03 px.
  expect_same_poses(colmap, nvm, 0.05);
  EXPECT_EQ(nvm.front().camera.intrinsics().model, CameraModel::SimplePinhole);
}

TEST(CameraExports, BundlerFromColmapHasTheColmapCameras) {
  const std::vector<View> colmap = read_colmap_model(kBrighton / "model_txt", kBrighton / "images");
  const fs::path bundle = kExports / "brighton.bundle.out";
  EXPECT_EQ(find_bundler_list(bundle), kExports / "brighton.list.txt");
  std::vector<std::string> problems;
  const std::vector<View> bundler = read_bundler_model(bundle, find_bundler_list(bundle), kBrighton / "images", problems);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  expect_same_poses(colmap, bundler, 0.05);
}

// Bundler's radial polynomial is COLMAP's RADIAL on normalised coordinates: the same points land
// on the same pixels once Bundler's -z, +y-up camera is turned into ours.
TEST(CameraExports, BundlerRadialDistortionProjectsLikeColmapsRadialModel) {
  TempDir dir;
  dir.write("model/cameras.txt", "1 RADIAL 1000 562 590.9 500 281 -0.05 0.01\n");
  fs::copy_file(kBrighton / "model_txt" / "images.txt", dir / "model/images.txt");
  const std::vector<View> colmap = read_colmap_model(dir / "model", kBrighton / "images");
  std::vector<std::string> problems;
  const fs::path bundle = kExports / "radial.bundle.out";
  const std::vector<View> bundler = read_bundler_model(bundle, find_bundler_list(bundle), kBrighton / "images", problems);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  ASSERT_EQ(bundler.size(), colmap.size());
  for (std::size_t i = 0; i < colmap.size(); ++i) {
    SCOPED_TRACE(colmap[i].name);
    EXPECT_EQ(bundler[i].camera.intrinsics().model, CameraModel::Radial);
    EXPECT_EQ(bundler[i].camera.intrinsics().k1, -0.05);
    EXPECT_EQ(bundler[i].camera.intrinsics().k2, 0.01);
    EXPECT_LT(worst_reprojection(colmap[i].camera, bundler[i].camera), 1e-6);
  }
}

TEST(CameraExports, NvmRadialDistortionIsRefusedNamingFileAndLine) {
  std::vector<std::string> problems;
  const std::vector<View> views = read_nvm_model(kExports / "simple_radial.nvm", kBrighton / "images", problems);
  EXPECT_TRUE(views.empty());
  ASSERT_EQ(problems.size(), 18u) << joined(problems);
  EXPECT_THAT(problems[0], HasSubstr("simple_radial.nvm:4: camera 'DJI_0025.JPG': radial distortion 0.050000000000000003 is not supported"));
  EXPECT_THAT(problems[0], HasSubstr("undistort the photos"));
}

TEST(CameraExports, MissingPhotoNamesTheCameraLine) {
  TempDir dir;
  for (const auto& entry : fs::directory_iterator(kBrighton / "images"))
    if (entry.path().filename() != "DJI_0023.JPG") fs::create_symlink(entry.path(), dir / entry.path().filename().string());
  std::vector<std::string> problems;
  const fs::path bundle = kExports / "brighton.bundle.out";
  const std::vector<View> views = read_bundler_model(bundle, find_bundler_list(bundle), dir.path(), problems);
  EXPECT_EQ(views.size(), 17u);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  // DJI_0023.JPG is the third camera: lines 3-7, 8-12, then 13.
  EXPECT_THAT(problems[0], HasSubstr("brighton.bundle.out:13: photo of camera 'DJI_0023.JPG'"));
}

TEST(CameraExports, BundlerWithoutAListSaysWhereItLooked) {
  TempDir dir;
  fs::copy_file(kExports / "brighton.bundle.out", dir / "alone.out");
  std::vector<std::string> problems;
  EXPECT_TRUE(read_bundler_model(dir / "alone.out", find_bundler_list(dir / "alone.out"), kBrighton / "images", problems).empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("alone.out: no image list beside it (alone.list.txt or list.txt)"));
}

// --- broken NVM files ---

const char* kNvmCamera = "a.jpg 500 1 0 0 0 1 2 3 0 0\n";

std::vector<std::string> nvm_problems(const std::string& text) {
  std::vector<std::string> problems;
  (void)parse_nvm(text, "m.nvm", problems);
  return problems;
}

TEST(NvmErrors, EachNamesFileAndLine) {
  EXPECT_THAT(joined(nvm_problems("")), HasSubstr("m.nvm: empty file"));
  EXPECT_THAT(joined(nvm_problems("NVM_V2\n\n1\n" + std::string(kNvmCamera))), HasSubstr("m.nvm:1: expected the header 'NVM_V3', got 'NVM_V2'"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3 FixedK 500 320 500 240\n\n1\n" + std::string(kNvmCamera))),
              HasSubstr("m.nvm:1: header options 'FixedK 500 320 500 240' are not supported"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n\ntwo\n")), HasSubstr("m.nvm:3: expected the number of cameras, got 'two'"));
  // Truncated: three declared, two present.
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n\n3\n" + std::string(kNvmCamera) + "b.jpg 500 1 0 0 0 1 2 3 0 0\n")),
              HasSubstr("m.nvm:3: declares 3 cameras, but the file ends after 2 of them"));
  // One declared, two present: the second is taken for the point count.
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n\n1\n" + std::string(kNvmCamera) + "b.jpg 500 1 0 0 0 1 2 3 0 0\n")),
              HasSubstr("m.nvm:5: expected the number of points after the 1 cameras the file declares"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n1\na.jpg 5OO 1 0 0 0 1 2 3 0 0\n")),
              HasSubstr("m.nvm:3: camera 1 of 1: expected '<file name> <focal> <qw qx qy qz> <cx cy cz> <radial distortion> 0', got 'a.jpg 5OO"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n1\na.jpg 500 1 0 0 0 1 2 3 0\n")), HasSubstr("m.nvm:3: camera 1 of 1: expected"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n1\na.jpg 500 1 0 0 0 1 nan 3 0 0\n")), HasSubstr("m.nvm:3: camera 1 of 1: expected"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n1\na.jpg 0 1 0 0 0 1 2 3 0 0\n")), HasSubstr("m.nvm:3: camera 'a.jpg': focal length must be positive, got 0"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n1\na.jpg 500 0 0 0 0 1 2 3 0 0\n")), HasSubstr("m.nvm:3: camera 'a.jpg': the quaternion is zero"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n2\n" + std::string(kNvmCamera) + kNvmCamera)), HasSubstr("m.nvm:4: camera 'a.jpg': the file name appears twice"));
  EXPECT_THAT(joined(nvm_problems("NVM_V3\n\n4000000000\n" + std::string(kNvmCamera))),
              HasSubstr("m.nvm:3: declares 4000000000 cameras, more than the file could hold"));
}

TEST(NvmErrors, AGoodFileReadsWithCrLfTabsAndAnUnnormalisedQuaternion) {
  std::vector<std::string> problems;
  const auto cameras = parse_nvm("NVM_V3 \r\n\r\n1\r\na.jpg\t500 2 0 0 0 1 2 3 0 0\r\n\r\n0\r\n", "m.nvm", problems);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].name, "a.jpg");
  EXPECT_EQ(cameras[0].line, 4u);
  EXPECT_TRUE(cameras[0].rotation.isIdentity(1e-15));
  EXPECT_EQ(cameras[0].center, Eigen::Vector3d(1, 2, 3));
}

// --- broken Bundler files ---

const char* kBundleCamera = "500 0 0\n1 0 0\n0 1 0\n0 0 1\n1 2 3\n";

std::vector<std::string> bundler_problems(const std::string& bundle, const std::string& list, std::size_t* cameras = nullptr) {
  std::vector<std::string> problems;
  const auto read = parse_bundler(bundle, "b.out", list, "list.txt", problems);
  if (cameras) *cameras = read.size();
  return problems;
}

TEST(BundlerErrors, EachNamesFileAndLine) {
  const std::string header = "# Bundle file v0.3\n";
  EXPECT_THAT(joined(bundler_problems("# Bundle file v0.4\n1 0\n" + std::string(kBundleCamera), "a.jpg\n")),
              HasSubstr("b.out:1: expected the header '# Bundle file v0.3', got '# Bundle file v0.4'"));
  EXPECT_THAT(joined(bundler_problems(header + "1\n" + kBundleCamera, "a.jpg\n")),
              HasSubstr("b.out:2: expected '<num_cameras> <num_points>', got '1'"));
  EXPECT_THAT(joined(bundler_problems(header + "2 0\n" + kBundleCamera + "500 0 0\n1 0 0\n", "a.jpg\nb.jpg\n")),
              HasSubstr("b.out:2: declares 2 cameras, but the file ends inside camera 2"));
  EXPECT_THAT(joined(bundler_problems(header + "1 0\n500 0 0\n1 0 0\n0 x 0\n0 0 1\n1 2 3\n", "a.jpg\n")),
              HasSubstr("b.out:5: camera 1 (a.jpg): expected a row of R (three numbers), got '0 x 0'"));
  EXPECT_THAT(joined(bundler_problems(header + "2 0\n" + kBundleCamera + kBundleCamera, "a.jpg\n")),
              HasSubstr("list.txt: lists 1 images, but b.out:2 declares 2 cameras"));
  EXPECT_THAT(joined(bundler_problems(header + "1 0\n500 0 0\n1 0 0\n0 1 0\n0 0 2\n1 2 3\n", "a.jpg\n")),
              HasSubstr("b.out:3: camera 1 ('a.jpg'): rotation is not orthonormal"));
  EXPECT_THAT(joined(bundler_problems(header + "1 0\n-500 0 0\n1 0 0\n0 1 0\n0 0 1\n1 2 3\n", "a.jpg\n")),
              HasSubstr("b.out:3: camera 1 ('a.jpg'): focal length must be positive"));
  EXPECT_THAT(joined(bundler_problems(header + "1 0\n" + kBundleCamera, "a.jpg 0\n")),
              HasSubstr("list.txt:1: expected '<image path>' or '<image path> 0 <focal>', got 'a.jpg 0'"));
  EXPECT_THAT(joined(bundler_problems(header + "2 0\n" + kBundleCamera + kBundleCamera, "a.jpg\na.jpg 0 512.5\n")),
              HasSubstr("list.txt:2: image 'a.jpg' appears twice"));
  EXPECT_THAT(joined(bundler_problems(header + "4000000000 0\n", "")), HasSubstr("b.out:2: declares 4000000000 cameras, more than"));
}

TEST(BundlerErrors, CamerasWithZeroFocalAreNotRegisteredAndSkipped) {
  std::size_t cameras = 0;
  const auto problems = bundler_problems("# Bundle file v0.3\n2 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n" + std::string(kBundleCamera),
                                         "skipped.jpg 0 400\nkept.jpg\n", &cameras);
  EXPECT_TRUE(problems.empty()) << joined(problems);
  EXPECT_EQ(cameras, 1u);
}

// Bundler's camera looks down -z with +y up: a point straight ahead of it (negative camera z) is
// in front of ours (positive z), and a point above the image centre (Bundler +y) is above ours
// (our -y, rows upwards).
TEST(BundlerErrors, AxesAreTurnedIntoUtexgensFrame) {
  std::vector<std::string> problems;
  const auto cameras = parse_bundler("# Bundle file v0.3\n1 0\n" + std::string(kBundleCamera), "b.out", "a.jpg\n", "list.txt", problems);
  ASSERT_EQ(cameras.size(), 1u);
  const Eigen::Vector3d ahead_and_up = cameras[0].rotation * Eigen::Vector3d(-1, 0, -10) + cameras[0].translation;
  // Bundler: P = X + t = (0, 2, -7): ahead (z < 0) and up (y > 0).
  EXPECT_EQ(ahead_and_up, Eigen::Vector3d(0, -2, 7));
}

// --- OpenDroneMap ---

// Reference values from PROJ's cs2cs (WGS84 UTM -> longlat).
TEST(Utm, InverseMatchesProj) {
  struct Case {
    UtmPosition utm;
    double lat, lon;
  };
  for (const Case& c : {Case{{30, true, 699000, 5633000}, 50.814492353, -0.175033034},
                        Case{{32, true, 322263, 5157982}, 46.551900992, 6.681421274},
                        Case{{31, true, 500000, 0}, 0.0, 3.0},
                        Case{{56, false, 250000, 6100000}, -35.211910798, 150.253578750}}) {
    const GeodeticPosition g = utm_to_geodetic(c.utm);
    EXPECT_NEAR(g.lat, c.lat, 1e-8);  // 1 mm
    EXPECT_NEAR(g.lon, c.lon, 1e-8);
  }
}

TEST(OdmCoords, MalformedFilesNameTheLine) {
  std::vector<std::string> problems;
  const auto utm = parse_odm_coords("WGS84 UTM 30N\n699000 5633000\n", "coords.txt", problems);
  ASSERT_TRUE(utm.has_value());
  EXPECT_EQ(utm->zone, 30);
  EXPECT_TRUE(utm->north);
  EXPECT_EQ(utm->easting, 699000);
  EXPECT_FALSE(parse_odm_coords("EPSG:32630\n699000 5633000\n", "coords.txt", problems));
  EXPECT_FALSE(parse_odm_coords("WGS84 UTM 61N\n699000 5633000\n", "coords.txt", problems));
  EXPECT_FALSE(parse_odm_coords("WGS84 UTM 30N\n699000\n", "coords.txt", problems));
  EXPECT_FALSE(parse_odm_coords("WGS84 UTM 30S\n", "coords.txt", problems));
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_THAT(problems[0], HasSubstr("coords.txt:1: expected 'WGS84 UTM <zone 1-60><N|S>', got 'EPSG:32630'"));
  EXPECT_THAT(problems[1], HasSubstr("coords.txt:1: expected 'WGS84 UTM"));
  EXPECT_THAT(problems[2], HasSubstr("coords.txt:2: expected the offset '<easting 0-1000000> <northing 0-10000000>'"));
  EXPECT_THAT(problems[3], HasSubstr("coords.txt: the file ends before the offset"));
}

// An ODM project laid out as ODM leaves it: the undistorted NVM names its photos relative to its
// folder, the mesh sits in odm_meshing/, the offset in odm_georeferencing/coords.txt.
void make_odm_project(const TempDir& dir) {
  std::string nvm;
  {
    std::ifstream in(kExports / "brighton.nvm");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) nvm += (++number >= 4 && line.rfind("DJI_", 0) == 0 ? "images/" : "") + line + "\n";
  }
  dir.write("odm/opensfm/undistorted/reconstruction.nvm", nvm);
  fs::create_directories(dir / "odm/opensfm/undistorted/images");
  for (const auto& entry : fs::directory_iterator(kBrighton / "images"))
    fs::create_symlink(entry.path(), dir / ("odm/opensfm/undistorted/images/" + entry.path().filename().string()));
  fs::create_directories(dir / "odm/odm_meshing");
  fs::copy_file(kBrighton / "mesh_sparse_fixedf_delaunay25d_enu.ply", dir / "odm/odm_meshing/odm_mesh.ply");
  dir.write("odm/odm_georeferencing/coords.txt", "WGS84 UTM 30N\n699000 5633000\n");
}

TEST(OdmProject, LoadsCamerasMeshAsOneTileAndGeoreference) {
  TempDir dir;
  make_odm_project(dir);
  ASSERT_TRUE(is_odm_project(dir / "odm"));
  const Scene scene = load_scene(dir / "odm");
  ASSERT_EQ(scene.views.size(), 18u);
  EXPECT_EQ(scene.views.front().name, "images/DJI_0018.JPG");
  EXPECT_EQ(scene.views.front().image_path, dir / "odm/opensfm/undistorted/images/DJI_0018.JPG");
  ASSERT_EQ(scene.tiles.size(), 1u);
  EXPECT_EQ(scene.tiles[0].id, "odm_mesh");
  EXPECT_TRUE(scene.tiles[0].cameras.empty());
  const TriangleMesh mesh = scene.load_tile_mesh(scene.tiles[0]);
  EXPECT_TRUE((mesh.bounds().min.cast<double>() - scene.tiles[0].box.min).isZero(1e-4));
  ASSERT_TRUE(scene.georeference.has_value());
  EXPECT_NEAR(scene.georeference->lat, 50.814492353, 1e-8);
  EXPECT_NEAR(scene.georeference->lon, -0.175033034, 1e-8);
  EXPECT_EQ(scene.georeference->height, 0.0);
}

TEST(OdmProject, ABrokenCoordsFileIsAnError) {
  TempDir dir;
  make_odm_project(dir);
  dir.write("odm/odm_georeferencing/coords.txt", "WGS84 UTM 30N\n");
  try {
    (void)load_scene(dir / "odm");
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("coords.txt: the file ends before the offset"));
  }
}

// --- scene.json and --scene ---

TEST(SceneSource, SceneJsonNamesEachFormatAndKeepsTheBundlerList) {
  TempDir dir;
  for (CameraFormat f : {CameraFormat::Nvm, CameraFormat::Bundler, CameraFormat::Odm}) {
    SceneDescription d;
    d.camera_format = f;
    d.cameras = dir / "cams";
    d.images = dir / "photos";
    if (f == CameraFormat::Bundler) d.bundler_list = dir / "lists" / "mine.txt";
    write_scene_json(d, dir / "scene.json");
    const SceneDescription back = read_scene_json(dir / "scene.json");
    EXPECT_EQ(back.camera_format, f);
    EXPECT_EQ(back.cameras.lexically_normal(), d.cameras.lexically_normal());
    EXPECT_EQ(back.bundler_list.lexically_normal(), d.bundler_list.lexically_normal());
  }
  try {
    (void)parse_scene_json(R"({"cameras": {"format": "nvm", "path": "a.nvm", "list": "l.txt"}})", dir / "s.json");
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"cameras.list\" is only for \"format\": \"bundler\""));
  }
  try {
    (void)parse_scene_json(R"({"cameras": {"format": "vsfm", "path": "a.nvm"}})", dir / "s.json");
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is 'vsfm', expected \"colmap\", \"cam\", \"nvm\", \"bundler\" or \"odm\""));
  }
}

TEST(SceneSource, NvmAndBundlerFilesAreScenesOfTheirOwn) {
  const SceneDescription nvm = describe_scene_source(kExports / "brighton.nvm", {kBrighton / "images", {}});
  EXPECT_EQ(nvm.camera_format, CameraFormat::Nvm);
  const Scene scene = load_scene(kExports / "brighton.bundle.out", {kBrighton / "images", {}});
  EXPECT_EQ(scene.views.size(), 18u);
  EXPECT_TRUE(scene.tiles.empty());
  TempDir dir;
  dir.write("lists/names.txt", "x.jpg\n");
  try {
    (void)load_scene(kExports / "brighton.bundle.out", {kBrighton / "images", dir / "lists/names.txt"});
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("names.txt: lists 1 images, but"));
  }
}

}  // namespace
}  // namespace utx::scene
