#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "scene/colmap.h"
#include "scene/texrecon_cam.h"
#include "scene/image_write.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

const char* kCameras =
    "# comment\n"
    "1 SIMPLE_PINHOLE 640 480 500 320 240\n"
    "2 PINHOLE 640 480 510 505 321 239\n"
    "3 SIMPLE_RADIAL 640 480 500 320 240 -0.05\n"
    "4 RADIAL 640 480 500 320 240 -0.05 0.01\n"
    "5 OPENCV 640 480 510 505 321 239 -0.05 0.01 0.001 -0.002\n";

// Image 2 comes first in the file with an empty POINTS2D line; image 1 has a non-empty one.
const char* kImages =
    "# IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
    "2 0.5 0.5 0.5 0.5 1 2 3 5 b.png\n"
    "\n"
    "1 1 0 0 0 -1 0 4.5 3 a.png\n"
    "100.5 200.5 -1 10 20 7\n"
    "3 0.9238795325112867 0 0.3826834323650898 0 0 0 0 1 c.png\n"
    "\n";

void expect_same_views(const std::vector<View>& a, const std::vector<View>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].name);
    EXPECT_EQ(a[i].name, b[i].name);
    const Intrinsics &x = a[i].camera.intrinsics(), &y = b[i].camera.intrinsics();
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    for (auto [p, q] : {std::pair{x.fx, y.fx}, {x.fy, y.fy}, {x.cx, y.cx}, {x.cy, y.cy}, {x.k1, y.k1}, {x.k2, y.k2}, {x.p1, y.p1}, {x.p2, y.p2}})
      EXPECT_NEAR(p, q, tolerance);
    EXPECT_NEAR((a[i].camera.rotation() - b[i].camera.rotation()).cwiseAbs().maxCoeff(), 0.0, tolerance);
    EXPECT_NEAR((a[i].camera.translation() - b[i].camera.translation()).cwiseAbs().maxCoeff(), 0.0, tolerance);
  }
}

TEST(Colmap, ReadsTextModelWithEveryCameraModel) {
  TempDir dir;
  dir.write("model/cameras.txt", kCameras);
  dir.write("model/images.txt", kImages);
  const std::vector<View> views = read_colmap_model(dir / "model", dir / "images");
  ASSERT_EQ(views.size(), 3u);
  EXPECT_EQ(views[0].name, "a.png");  // sorted by name
  EXPECT_EQ(views[0].image_path, dir / "images" / "a.png");
  const Intrinsics& a = views[0].camera.intrinsics();
  EXPECT_EQ(a.model, CameraModel::SimpleRadial);
  EXPECT_DOUBLE_EQ(a.fx, 500);
  EXPECT_DOUBLE_EQ(a.fy, 500);
  EXPECT_DOUBLE_EQ(a.k1, -0.05);
  // Identity rotation, t = (-1, 0, 4.5) -> centre (1, 0, -4.5).
  EXPECT_NEAR((views[0].camera.center() - Eigen::Vector3d(1, 0, -4.5)).norm(), 0, 1e-12);
  const Intrinsics& b = views[1].camera.intrinsics();
  EXPECT_EQ(b.model, CameraModel::OpenCV);
  EXPECT_DOUBLE_EQ(b.p2, -0.002);
  // q = (0.5, 0.5, 0.5, 0.5): rotation by 120 degrees about (1,1,1), mapping x->y, y->z, z->x.
  Eigen::Matrix3d expected;
  expected << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_NEAR((views[1].camera.rotation() - expected).cwiseAbs().maxCoeff(), 0, 1e-12);
  // q = (cos 22.5°, 0, sin 22.5°, 0): 45 degrees about y.
  const double s = std::sqrt(0.5);
  expected << s, 0, s, 0, 1, 0, -s, 0, s;
  EXPECT_NEAR((views[2].camera.rotation() - expected).cwiseAbs().maxCoeff(), 0, 1e-12);
}

TEST(Colmap, TextToBinaryToTextKeepsEveryValue) {
  TempDir dir;
  dir.write("model/cameras.txt", kCameras);
  dir.write("model/images.txt", kImages);
  const std::vector<View> original = read_colmap_model(dir / "model", dir / "images");
  write_colmap_binary(original, dir / "bin");
  EXPECT_FALSE(std::filesystem::exists(dir / "bin" / "cameras.txt"));
  const std::vector<View> from_binary = read_colmap_model(dir / "bin", dir / "images");
  // Doubles are stored exactly; the rotation goes through a quaternion and back (1 ulp).
  expect_same_views(original, from_binary, 1e-15);
  write_colmap_text(from_binary, dir / "txt");
  const std::vector<View> from_text = read_colmap_model(dir / "txt", dir / "images");
  expect_same_views(original, from_text, 1e-15);
  // The written images.txt has an empty POINTS2D line after each image line.
  std::ifstream in(dir / "txt" / "images.txt");
  std::string line, next;
  int image_lines = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++image_lines;
    ASSERT_TRUE(std::getline(in, next));
    EXPECT_EQ(next, "");
  }
  EXPECT_EQ(image_lines, 3);
}

TEST(ColmapErrors, UnknownCameraIdAndBadFocalLengthAreAllReported) {
  TempDir dir;
  dir.write("model/cameras.txt", "1 PINHOLE 640 480 0 500 320 240\n2 SIMPLE_PINHOLE 640 480 -3 320 240\n3 FISHEYE 640 480 1\n");
  dir.write("model/images.txt", "1 1 0 0 0 0 0 0 9 a.png\n\n2 1 0 0 0 0 0 0 1 b.png\nfoo\n3 1 0 0 zero 0 0 0 1 c.png\n\n");
  try {
    read_colmap_model(dir / "model", dir / "images");
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("cameras.txt:1"));
    EXPECT_THAT(m, HasSubstr("focal length must be positive"));
    EXPECT_THAT(m, HasSubstr("cameras.txt:2"));
    EXPECT_THAT(m, HasSubstr("unsupported model 'FISHEYE'"));
    EXPECT_THAT(m, HasSubstr("image 'a.png'"));
    EXPECT_THAT(m, HasSubstr("unknown camera id 9"));
    EXPECT_THAT(m, HasSubstr("images.txt:5"));  // malformed quaternion value
  }
}

TEST(ColmapErrors, TruncatedBinaryFileIsReported) {
  TempDir dir;
  dir.write("model/cameras.txt", kCameras);
  dir.write("model/images.txt", kImages);
  write_colmap_binary(read_colmap_model(dir / "model", dir / "images"), dir / "bin");
  const auto size = std::filesystem::file_size(dir / "bin" / "images.bin");
  // Cut into the last image's 2D-point count: the image count itself still fits the file.
  std::filesystem::resize_file(dir / "bin" / "images.bin", size - 5);
  try {
    read_colmap_model(dir / "bin", dir / "images");
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("images.bin"));
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
    EXPECT_THAT(e.what(), HasSubstr("image 3 of 3"));
  }
  std::filesystem::resize_file(dir / "bin" / "cameras.bin", 12);
  EXPECT_THROW(read_colmap_model(dir / "bin", dir / "images"), SceneError);
}

TEST(ColmapErrors, BinaryCountsBeyondTheFileSizeAreReportedBeforeReading) {
  TempDir dir;
  const std::uint64_t cameras = std::uint64_t{1} << 40, images = 4000000000;
  std::filesystem::create_directories(dir / "bin");
  std::ofstream(dir / "bin" / "cameras.bin", std::ios::binary).write(reinterpret_cast<const char*>(&cameras), 8);
  std::ofstream(dir / "bin" / "images.bin", std::ios::binary).write(reinterpret_cast<const char*>(&images), 8);
  try {
    read_colmap_model(dir / "bin", dir / "images");
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cameras.bin: the file declares 1099511627776 cameras of at least 48 bytes each, "
                                    "but only 0 bytes follow the count"));
    EXPECT_THAT(e.what(), HasSubstr("images.bin: the file declares 4000000000 images of at least 73 bytes each"));
  }
}

TEST(ColmapErrors, ImageSizeBeyondAnIntIsReported) {
  TempDir dir;
  dir.write("model/cameras.txt", "1 PINHOLE 4294967936 480 500 500 320 240\n");
  dir.write("model/images.txt", "");
  try {
    read_colmap_model(dir / "model", dir / "images");
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cameras.txt:1: camera 1 has image size 4294967936x480"));
  }
}

void write_grey_image(const std::filesystem::path& path, int w, int h) {
  write_image(path, w, h, 3, std::vector<float>(static_cast<std::size_t>(w) * h * 3, 0.5f), Encoding::Srgb8);
}

TEST(TexreconCam, ExportThenImportKeepsCameras) {
  TempDir dir;
  std::filesystem::create_directories(dir / "src");
  write_grey_image(dir / "src" / "wide.png", 64, 48);
  write_grey_image(dir / "src" / "tall.png", 30, 40);
  Intrinsics wide;
  wide.model = CameraModel::Radial;
  wide.width = 64, wide.height = 48, wide.fx = wide.fy = 70, wide.cx = 33, wide.cy = 23.5, wide.k1 = -0.1, wide.k2 = 0.02;
  Intrinsics tall;
  tall.model = CameraModel::Pinhole;
  tall.width = 30, tall.height = 40, tall.fx = 50, tall.fy = 55, tall.cx = 15, tall.cy = 20;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, -0.3).normalized()).toRotationMatrix();
  const std::vector<View> views = {{"tall.png", dir / "src" / "tall.png", Camera(tall, R, Eigen::Vector3d(1, 2, 3))},
                                   {"wide.png", dir / "src" / "wide.png", Camera(wide, R.transpose(), Eigen::Vector3d(-1, 0, 5))}};
  write_cam_folder(views, dir / "cams");
  // By hand: wide.png: f = 70 / 64 = 1.09375, paspect 1, ppx = 33 / 64 = 0.515625, ppy = 23.5 / 48.
  std::ifstream cam(dir / "cams" / "wide.cam");
  std::string line1, line2;
  std::getline(cam, line1);
  std::getline(cam, line2);
  std::istringstream numbers(line2);
  double f, d0, d1, paspect, ppx, ppy;
  ASSERT_TRUE(numbers >> f >> d0 >> d1 >> paspect >> ppx >> ppy);
  EXPECT_DOUBLE_EQ(f, 1.09375);
  EXPECT_DOUBLE_EQ(d0, -0.1);
  EXPECT_DOUBLE_EQ(d1, 0.02);
  EXPECT_DOUBLE_EQ(paspect, 1.0);
  EXPECT_DOUBLE_EQ(ppx, 0.515625);
  EXPECT_DOUBLE_EQ(ppy, 23.5 / 48.0);
  const std::vector<View> back = read_cam_folder(dir / "cams");
  expect_same_views(views, back, 1e-12);
  EXPECT_TRUE(std::filesystem::exists(dir / "cams" / "tall.png"));
}

TEST(TexreconCamErrors, NonOrthonormalRotationAndBadFocal) {
  TempDir dir;
  write_grey_image(dir / "a.png", 8, 8);
  write_grey_image(dir / "b.png", 8, 8);
  dir.write("a.cam", "0 0 0 1 0 0 0 2 0 0 0 1\n1 0 0 1 0.5 0.5\n");
  dir.write("b.cam", "0 0 0 1 0 0 0 1 0 0 0 1\n0 0 0 1 0.5 0.5\n");
  dir.write("c.cam", "0 0 0 1 0 0 0 1 0 0 0 1\n1 0 0 1 0.5 0.5\n");  // no c image: ignored
  try {
    read_cam_folder(dir.path());
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a.cam:1: rotation is not orthonormal"));
    EXPECT_THAT(e.what(), HasSubstr("b.cam:2: focal length must be positive"));
  }
}

}  // namespace
}  // namespace utx::scene
