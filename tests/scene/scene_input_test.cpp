// Scene input that is not what it claims: photos, a scene.json, a tiles.json or a tile mesh that is
// a FIFO, a device, a folder or a looping link, and files far larger than they may be. Each is a
// problem of the scene, named with its file and collected with the others (load_scene throws one
// SceneError listing them), found before any of them is read. Sparse files stand for the large ones.
#include <filesystem>
#include <string>

#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/image_write.h"
#include "scene/scene.h"
#include "scene/scene_json.h"
#include "scene/tiles_json.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::TempDir;

void grey_png(const fs::path& path) {
  fs::create_directories(path.parent_path());
  write_image(path, 32, 24, 3, std::vector<float>(32 * 24 * 3, 0.2f), Encoding::Srgb8);
}

// Four 32x24 photos named in images.txt, one tile.
void write_scene(const TempDir& dir) {
  dir.write("colmap/cameras.txt", "1 PINHOLE 32 24 30 30 16 12\n");
  dir.write("colmap/images.txt",
            "1 1 0 0 0 0 0 5 1 a.png\n\n2 1 0 0 0 1 0 5 1 b.png\n\n3 1 0 0 0 2 0 5 1 c.png\n\n4 1 0 0 0 3 0 5 1 d.png\n\n");
  for (const char* name : {"a.png", "b.png", "c.png", "d.png"}) grey_png(dir / "images" / name);
  dir.write("tiles/t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 0]}}]})");
  dir.write("scene.json", R"({"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": "tiles.json"})");
}

// load_scene's SceneError, or "" when the scene loads.
std::string scene_error(const fs::path& path) {
  try {
    (void)load_scene(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

void replace_with(const fs::path& path, const std::function<void(const fs::path&)>& make) {
  fs::remove(path);
  make(path);
}

TEST(SceneInput, PhotosThatAreNotRegularFilesAreProblemsOfTheScene) {
  TempDir dir;
  write_scene(dir);
  ASSERT_EQ(scene_error(dir.path()), "");
  const fs::path images = dir / "images";
  // Before the check, OpenImageIO's format probe waited for ever on the FIFO and read the device
  // without end; the loop escaped as a filesystem error; the folder was "Empty file".
  replace_with(images / "a.png", [](const fs::path& p) { ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0); });
  replace_with(images / "b.png", [](const fs::path& p) { fs::create_symlink("/dev/zero", p); });
  replace_with(images / "c.png", [](const fs::path& p) { fs::create_directories(p); });
  replace_with(images / "d.png", [](const fs::path& p) { fs::create_symlink(p, p); });
  const std::string e = scene_error(dir.path());
  EXPECT_THAT(e, HasSubstr("has 4 problem(s)"));
  EXPECT_THAT(e, HasSubstr("image '" + (images / "a.png").string() + "': is a FIFO (named pipe), not a regular file (view 'a.png')"));
  EXPECT_THAT(e, HasSubstr("b.png': is a character device, not a regular file (view 'b.png')"));
  EXPECT_THAT(e, HasSubstr("c.png': is a folder, not a file (view 'c.png')"));
  EXPECT_THAT(e, HasSubstr("d.png': is a symbolic link that loops"));
  EXPECT_THAT(e, Not(HasSubstr("Empty file")));
}

TEST(SceneInput, SceneJsonThatIsADeviceOrTooLargeIsRefusedBeforeItIsRead) {
  TempDir dir;
  write_scene(dir);
  fs::remove(dir / "scene.json");
  fs::create_symlink("/dev/zero", dir / "scene.json");  // was read until memory ran out
  EXPECT_EQ(scene_error(dir.path()), "scene '" + (dir / "scene.json").string() + "': is a character device, not a regular file");
  fs::remove(dir / "scene.json");
  dir.write("scene.json", "{");
  fs::resize_file(dir / "scene.json", kSceneJsonMaxBytes + 1);
  EXPECT_THAT(scene_error(dir / "scene.json"),
              HasSubstr("scene.json': is 16777217 bytes, more than the limit of 16777216 bytes"));
  fs::remove(dir / "scene.json");
  fs::create_directories(dir / "scene.json");
  EXPECT_EQ(scene_error(dir.path()), "scene '" + (dir / "scene.json").string() + "': is a folder, not a file");
  EXPECT_EQ(scene_error(dir / "nowhere.json"), "scene '" + (dir / "nowhere.json").string() + "': does not exist");
}

TEST(SceneInput, TilesJsonAndTileMeshesThatAreNotWhatTheyClaimAreCollectedWithTheOtherProblems) {
  TempDir dir;
  write_scene(dir);
  fs::remove(dir / "images" / "a.png");
  fs::resize_file(dir / "tiles.json", kTilesJsonMaxBytes + 1);
  std::string e = scene_error(dir.path());
  EXPECT_THAT(e, HasSubstr("has 2 problem(s)"));
  EXPECT_THAT(e, HasSubstr("tiles.json: the tiles file is 1073741825 bytes, more than the limit of 1073741824 bytes"));
  EXPECT_THAT(e, HasSubstr("a.png': does not exist"));

  fs::remove(dir / "tiles.json");
  ASSERT_EQ(::mkfifo((dir / "tiles.json").c_str(), 0600), 0);
  EXPECT_THAT(scene_error(dir.path()), HasSubstr("tiles.json: the tiles file is a FIFO (named pipe), not a regular file"));

  fs::remove(dir / "tiles.json");
  dir.write("tiles.json", R"({"tiles": [{"id": "0_0", "mesh": "tiles/t.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 0]}}]})");
  fs::remove(dir / "tiles" / "t.ply");
  ASSERT_EQ(::mkfifo((dir / "tiles" / "t.ply").c_str(), 0600), 0);
  EXPECT_THAT(scene_error(dir.path()), HasSubstr("(tile '0_0'): mesh file '" + (dir / "tiles" / "t.ply").string() +
                                                 "' is a FIFO (named pipe), not a regular file"));
}

TEST(SceneInput, ColmapFilesThatAreNotRegularFilesAreNamed) {
  TempDir dir;
  write_scene(dir);
  fs::remove(dir / "colmap" / "images.txt");
  fs::create_symlink("/dev/zero", dir / "colmap" / "images.txt");
  EXPECT_THAT(scene_error(dir.path()), HasSubstr("images.txt: is a character device, not a regular file"));
  fs::remove(dir / "colmap" / "images.txt");
  fs::create_symlink(dir / "colmap" / "images.txt", dir / "colmap" / "images.txt");
  EXPECT_THAT(scene_error(dir.path()), HasSubstr("images.txt: is a symbolic link that loops"));
}

// COLMAP writes an image's NAME as it is, at the end of its line, spaces included.
TEST(SceneInput, ColmapImageNamesWithSpacesAreReadToTheEndOfTheLine) {
  TempDir dir;
  write_scene(dir);
  fs::rename(dir / "images" / "a.png", dir / "images" / "photo 1.png");
  fs::rename(dir / "images" / "b.png", dir / "images" / "photo  two .png");
  dir.write("colmap/images.txt", "1 1 0 0 0 0 0 5 1 photo 1.png\r\n\r\n2 1 0 0 0 1 0 5 1 photo  two .png  \n\n"
                                 "3 1 0 0 0 2 0 5 1 c.png\n\n4 1 0 0 0 3 0 5 1 d.png\n\n");
  const Scene scene = load_scene(dir.path());
  ASSERT_EQ(scene.views.size(), 4u);
  ASSERT_TRUE(scene.find_view("photo 1.png").has_value());
  EXPECT_EQ(scene.views[*scene.find_view("photo 1.png")].image_path, dir / "images" / "photo 1.png");
  EXPECT_TRUE(scene.find_view("photo  two .png").has_value());
  // A line that ends before its NAME is still an error of that line.
  dir.write("colmap/images.txt", "1 1 0 0 0 0 0 5 1   \n\n");
  EXPECT_THAT(scene_error(dir.path()), HasSubstr("images.txt:1: expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME'"));
}

}  // namespace
}  // namespace utx::scene
