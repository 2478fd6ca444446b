// `utexgen tile` and `utexgen info` as a user runs them: exit codes, messages, files written.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "scene/image_write.h"
#include "scene/scene.h"
#include "scene/tiles_json.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

struct Result {
  int exit_code = -1;
  std::string output;
};

Result run_utexgen(const TempDir& dir, const std::string& arguments) {
  const std::filesystem::path log = dir / "utexgen.log";
  const std::string command = std::string(UTEXGEN_BINARY_DIR) + "/bin/utexgen " + arguments + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  r.output = text.str();
  std::filesystem::remove(log);
  return r;
}

// A 4 x 2 m flat strip of 32 triangles and two photos looking down at its halves.
void write_inputs(const TempDir& dir) {
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 15\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 16\nproperty list uchar int vertex_indices\nend_header\n";
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 4; ++x) ply += std::to_string(x) + " " + std::to_string(y) + " 0\n";
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      const int a = y * 5 + x;
      ply += "3 " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) + "\n";
      ply += "3 " + std::to_string(a) + " " + std::to_string(a + 6) + " " + std::to_string(a + 5) + "\n";
    }
  dir.write("big.ply", ply);
  // Looking down (R = diag(1, -1, -1)) from 3 m at x = 1 and x = 3; focal 20 px, 40x40 px:
  // footprint +-3 m, so each photo sees the whole strip.
  dir.write("model/cameras.txt", "1 SIMPLE_PINHOLE 40 40 20 20 20\n");
  dir.write("model/images.txt", "1 0 1 0 0 -1 1 3 1 left.png\n\n2 0 1 0 0 -3 1 3 1 right.png\n\n");
  std::filesystem::create_directories(dir / "images");
  for (const char* name : {"left.png", "right.png"})
    write_image(dir / "images" / name, 40, 40, 3, std::vector<float>(40 * 40 * 3, 0.3f), Encoding::Srgb8);
}

TEST(TileCommand, WritesTilesIndexAndSceneThatLoad) {
  TempDir dir;
  write_inputs(dir);
  const Result r = run_utexgen(dir, "tile --mesh " + (dir / "big.ply").string() + " --grid 2x1 --overlap 0 --scene " +
                                        (dir / "model").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Scene scene = load_scene(dir / "out");
  ASSERT_EQ(scene.tiles.size(), 2u);
  EXPECT_EQ(scene.tiles[0].id, "0_0");
  EXPECT_EQ(scene.tiles[1].id, "1_0");
  EXPECT_EQ(load_mesh(scene.tiles[0].mesh_path).num_faces(), 8u);  // half of 16
  EXPECT_DOUBLE_EQ(scene.tiles[1].box.min.x(), 2.0);
  EXPECT_EQ(scene.tiles[0].cameras, (std::vector<std::string>{"left.png", "right.png"}));
  EXPECT_EQ(scene.views.size(), 2u);

  const Result info = run_utexgen(dir, "info --scene " + (dir / "out").string());
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_THAT(info.output, HasSubstr("views: 2"));
  EXPECT_THAT(info.output, HasSubstr("camera model SIMPLE_PINHOLE: 2"));
  EXPECT_THAT(info.output, HasSubstr("0_0: 2 cameras"));
  EXPECT_THAT(info.output, HasSubstr("8 faces"));
  EXPECT_THAT(info.output, HasSubstr("faces: 16"));
}

// The strip of write_inputs at UTM-sized coordinates (double PLY, cameras moved with it): the tiles
// keep the millimetres that floats at 4,000 km cannot hold.
TEST(TileCommand, FarMeshIsCutInALocalFrameAndWrittenInDouble) {
  TempDir dir;
  write_inputs(dir);
  const double ox = 500000.0046, oy = 4000000.0046;
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 15\nproperty double x\nproperty double y\nproperty double z\n"
                    "element face 16\nproperty list uchar int vertex_indices\nend_header\n";
  char line[96];
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 4; ++x) {
      std::snprintf(line, sizeof line, "%.4f %.4f 0\n", x + ox, y + oy);
      ply += line;
    }
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      const int a = y * 5 + x;
      ply += "3 " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) + "\n";
      ply += "3 " + std::to_string(a) + " " + std::to_string(a + 6) + " " + std::to_string(a + 5) + "\n";
    }
  dir.write("far.ply", ply);
  // R = diag(1, -1, -1): t' = t - R (ox, oy, 0) = t + (-ox, oy, 0).
  std::snprintf(line, sizeof line, "1 0 1 0 0 %.4f %.4f 3 1 left.png\n\n", -1 - ox, 1 + oy);
  std::string images = line;
  std::snprintf(line, sizeof line, "2 0 1 0 0 %.4f %.4f 3 1 right.png\n\n", -3 - ox, 1 + oy);
  dir.write("model/images.txt", images + line);

  const Result r = run_utexgen(dir, "tile --mesh " + (dir / "far.ply").string() + " --grid 2x1 --overlap 0 --scene " +
                                        (dir / "model").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Tile> user_frame = read_tiles_json(dir / "out" / "tiles.json");
  ASSERT_EQ(user_frame.size(), 2u);
  EXPECT_NEAR(user_frame[1].box.min.x(), 2 + ox, 1e-6);
  EXPECT_NEAR(user_frame[1].box.max.y(), 2 + oy, 1e-6);
  EXPECT_EQ(user_frame[0].cameras, (std::vector<std::string>{"left.png", "right.png"}));
  std::ifstream tile_file(user_frame[0].mesh_path);
  std::string header;
  std::getline(tile_file, header, '\0');
  EXPECT_THAT(header.substr(0, header.find("end_header")), HasSubstr("property double x"));

  const Scene scene = load_scene(dir / "out");
  EXPECT_EQ(scene.origin, Eigen::Vector3d(500000, 4000000, 0));
  const TriangleMesh local = scene.load_tile_mesh(scene.tiles[1]);
  for (const Eigen::Vector3f& v : local.vertices) {
    EXPECT_NEAR(v.x() - std::round(v.x() - 0.0046), 0.0046, 1e-5);
    EXPECT_NEAR(v.y() - std::round(v.y() - 0.0046), 0.0046, 1e-5);
  }
  const Result info = run_utexgen(dir, "info --scene " + (dir / "out").string());
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_THAT(info.output, HasSubstr("local origin: 500000.000, 4000000.000, 0.000"));
  EXPECT_THAT(info.output, HasSubstr("box [500002.005, 4000000.005, 0.000] - [500004.005, 4000002.005, 0.000]"));
  EXPECT_THAT(info.output, HasSubstr("problems: 0"));
}

TEST(TileCommand, BrokenMeshFailsWithoutWritingAnything) {
  TempDir dir;
  write_inputs(dir);
  dir.write("nan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  const Result r = run_utexgen(dir, "tile --mesh " + (dir / "nan.ply").string() + " --grid 2x2 --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("nan.ply"));
  EXPECT_THAT(r.output, HasSubstr("vertex 1"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));

  const Result grid = run_utexgen(dir, "tile --mesh " + (dir / "big.ply").string() + " --grid 2by2 --out " + (dir / "out").string());
  EXPECT_EQ(grid.exit_code, 2);
  EXPECT_THAT(grid.output, HasSubstr("--grid"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(TileCommand, BadCamerasFailWithoutWritingAnything) {
  TempDir dir;
  write_inputs(dir);
  dir.write("model/cameras.txt", "1 SIMPLE_PINHOLE 40 40 -20 20 20\n");
  const Result r = run_utexgen(dir, "tile --mesh " + (dir / "big.ply").string() + " --grid 2x1 --scene " +
                                        (dir / "model").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("cameras.txt:1"));
  EXPECT_THAT(r.output, HasSubstr("focal length"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(InfoCommand, ReportsEveryProblemAndFails) {
  TempDir dir;
  write_inputs(dir);
  std::filesystem::remove(dir / "images" / "right.png");
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "model"}, "images": "images"})");
  const Result r = run_utexgen(dir, "info --scene " + dir.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("right.png"));
  EXPECT_THAT(r.output, HasSubstr("does not exist"));
}

}  // namespace
}  // namespace utx::scene
