// The same survey given as a COLMAP model, as COLMAP's NVM and Bundler exports of it, and as an
// OpenDroneMap project: `utexgen tile` + `utexgen run` through the binary must pick the same photo
// for (nearly) every face whatever the source. Uses data/brighton_beach_1000 and the exports in
// tests/scene/data/sfm_exports.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/pipelines/utexgen_command.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSource = fs::path(UTEXGEN_SOURCE_DIR);
const fs::path kBrighton = kSource / "data" / "brighton_beach_1000";
const fs::path kExports = kSource / "tests" / "scene" / "data" / "sfm_exports";
const fs::path kMesh = kBrighton / "mesh_sparse_fixedf_delaunay25d_enu.ply";

using utx::test::read_json;
using utx::test::read_text;
using utx::test::utexgen;

// Per face of the tile mesh, the file name of the photo that textures it ("" for none). ODM's
// NVM names photos with their folder; the file name is what identifies the photo.
std::map<std::size_t, std::string> face_photos(const fs::path& faces_json) {
  const json j = read_json(faces_json);
  std::map<std::size_t, std::string> out;
  for (std::size_t i = 0; i < j["tile_face"].size(); ++i) {
    const int view = j["face_view"][i].get<int>();
    out[j["tile_face"][i].get<std::size_t>()] = view < 0 ? "" : fs::path(j["views"][view].get<std::string>()).filename().string();
  }
  return out;
}

// ODM's layout: the undistorted NVM names its photos relative to its folder, the mesh is in
// odm_meshing/, the UTM offset in odm_georeferencing/coords.txt.
void make_odm_project(const fs::path& project) {
  std::ifstream in(kExports / "brighton.nvm");
  std::string nvm, line;
  while (std::getline(in, line)) nvm += (line.rfind("DJI_", 0) == 0 ? "images/" : "") + line + "\n";
  fs::create_directories(project / "opensfm/undistorted/images");
  std::ofstream(project / "opensfm/undistorted/reconstruction.nvm") << nvm;
  for (const auto& entry : fs::directory_iterator(kBrighton / "images"))
    fs::create_symlink(entry.path(), project / "opensfm/undistorted/images" / entry.path().filename());
  fs::create_directories(project / "odm_meshing");
  fs::copy_file(kMesh, project / "odm_meshing/odm_mesh.ply");
  fs::create_directories(project / "odm_georeferencing");
  std::ofstream(project / "odm_georeferencing/coords.txt") << "WGS84 UTM 30N\n699000 5633000\n";
}

double agreement(const std::map<std::size_t, std::string>& a, const std::map<std::size_t, std::string>& b) {
  std::size_t same = 0;
  for (const auto& [face, photo] : a) {
    const auto other = b.find(face);
    same += other != b.end() && other->second == photo;
  }
  return a.empty() ? 0.0 : static_cast<double>(same) / static_cast<double>(a.size());
}

class CameraFormats : public ::testing::Test {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("utexgen_formats_" + std::to_string(::getpid())); }
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    make_odm_project(root() / "odm_project");
    // NVM and Bundler hold one focal length per camera, COLMAP writes the mean of fx and fy; the
    // reference is the COLMAP model with that focal length, what the exports can express.
    fs::create_directories(root() / "colmap_one_focal");
    fs::copy_file(kBrighton / "model_txt" / "images.txt", root() / "colmap_one_focal" / "images.txt");
    std::ofstream(root() / "colmap_one_focal" / "cameras.txt") << "1 PINHOLE 1000 562 590.90422909897018 590.90422909897018 500 281\n";
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }

  // tile (one tile over the whole mesh) and run with pipelines/ci.json; the faces' photos.
  static std::map<std::size_t, std::string> texture(const std::string& name, const std::string& scene_args) {
    const fs::path scene = root() / name, out = root() / (name + "_run");
    EXPECT_EQ(utexgen("tile --grid 1x1 " + scene_args + " --out " + scene.string(), root() / (name + "_tile.log")), 0)
        << read_text(root() / (name + "_tile.log"));
    EXPECT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + scene.string() + " --out " +
                          out.string() + " --progress none --no-report",
                      root() / (name + "_run.log")),
              0)
        << read_text(root() / (name + "_run.log"));
    return face_photos(out / "tiles" / "0_0" / "0_0.faces.json");
  }
};

TEST_F(CameraFormats, NvmBundlerAndOdmSourcesTextureLikeTheColmapModel) {
  const std::string images = " --images " + (kBrighton / "images").string();
  const auto colmap =
      texture("colmap", "--mesh " + kMesh.string() + " --scene " + (root() / "colmap_one_focal").string() + images);
  ASSERT_GT(colmap.size(), 1000u);
  // For the record: against the model as COLMAP made it (fx and fy 0.05 px apart), not asserted.
  const auto original = texture("colmap_fx_fy", "--mesh " + kMesh.string() + " --scene " + (kBrighton / "model_txt").string() + images);
  std::cout << "one focal length: same photo as with fx != fy on " << agreement(original, colmap) * 100 << " % of faces\n";
  const std::map<std::string, std::string> sources = {
      {"nvm", "--mesh " + kMesh.string() + " --scene " + (kExports / "brighton.nvm").string() + images},
      {"bundler", "--mesh " + kMesh.string() + " --scene " + (kExports / "brighton.bundle.out").string() + images},
      {"odm", "--scene " + (root() / "odm_project").string()},  // its own mesh and photos
  };
  for (const auto& [name, args] : sources) {
    SCOPED_TRACE(name);
    const auto faces = texture(name, args);
    EXPECT_EQ(faces.size(), colmap.size());
    const double same = agreement(colmap, faces);
    std::cout << name << ": same photo as the COLMAP model on " << same * 100 << " % of " << colmap.size() << " faces\n";
    EXPECT_GE(same, 0.99);
  }
  // The ODM project's georeference (UTM 30N offset, PROJ: 50.814492353 N, 0.175033034 W) reaches
  // scene.json and the tileset's root transform.
  const json georeference = read_json(root() / "odm" / "scene.json")["georeference"];
  EXPECT_NEAR(georeference["lat"].get<double>(), 50.814492353, 1e-8);
  EXPECT_NEAR(georeference["lon"].get<double>(), -0.175033034, 1e-8);
  EXPECT_TRUE(read_json(root() / "odm_run" / "3dtiles" / "tileset.json")["root"].contains("transform"));
}

TEST_F(CameraFormats, InfoAndRunTakeTheSourcesDirectly) {
  EXPECT_EQ(utexgen("info --no-meshes --scene " + (root() / "odm_project").string(), root() / "info_odm.log"), 0)
      << read_text(root() / "info_odm.log");
  EXPECT_NE(read_text(root() / "info_odm.log").find("odm_mesh: all cameras"), std::string::npos) << read_text(root() / "info_odm.log");
  // Without --images an NVM's photos are looked for beside it; the fixture has none.
  EXPECT_EQ(utexgen("info --scene " + (kExports / "brighton.nvm").string(), root() / "info_nvm.log"), 2);
  EXPECT_NE(read_text(root() / "info_nvm.log").find("brighton.nvm:4: photo of camera 'DJI_0025.JPG'"), std::string::npos)
      << read_text(root() / "info_nvm.log");
  // A camera file alone has no tiles to run (its photos beside its list file).
  const fs::path alone = root() / "bundler_alone";
  fs::create_directories(alone);
  fs::copy_file(kExports / "brighton.bundle.out", alone / "bundle.out");
  fs::copy_file(kExports / "brighton.list.txt", alone / "list.txt");
  for (const auto& entry : fs::directory_iterator(kBrighton / "images")) fs::create_symlink(entry.path(), alone / entry.path().filename());
  EXPECT_EQ(utexgen("run --scene " + (alone / "bundle.out").string() + " --out " + (root() / "no_tiles").string(), root() / "run_bundler.log"),
            2);
  EXPECT_NE(read_text(root() / "run_bundler.log").find("has no tiles"), std::string::npos) << read_text(root() / "run_bundler.log");
}

TEST_F(CameraFormats, BrokenFilesAreRefusedWithFileAndLineAndNothingIsWritten) {
  std::ifstream in(kExports / "brighton.nvm");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("590.90422909897018"), 18, "590.9O422909897018");  // a letter O
  std::ofstream(root() / "broken.nvm") << text;
  const fs::path out = root() / "broken_out";
  EXPECT_EQ(utexgen("tile --grid 1x1 --mesh " + kMesh.string() + " --scene " + (root() / "broken.nvm").string() +
                        " --images " + (kBrighton / "images").string() + " --out " + out.string(),
                    root() / "broken.log"),
            2);
  EXPECT_NE(read_text(root() / "broken.log").find("broken.nvm:4: camera 1 of 18: expected"), std::string::npos)
      << read_text(root() / "broken.log");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
