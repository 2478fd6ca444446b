#include <unistd.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "scene/colmap.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "synth/camera_plan.h"
#include "synth/generate.h"
#include "synth/world.h"

namespace fs = std::filesystem;
using namespace utx;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_all(p)); }

class SynthTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("utx_synth_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    synth::generate_scene(*synth::preset_by_name("tiny"), 7, {}, dir_ / "a");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path SynthTiny::dir_;

TEST_F(SynthTiny, WritesTheDocumentedLayout) {
  const fs::path a = dir_ / "a";
  for (const char* f : {"scene.json", "tiles.json", "colmap/cameras.txt", "colmap/images.txt", "truth/mesh.ply",
                        "truth/truth.json", "truth/moving_objects.json", "truth/eval_cameras/images.txt"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  const auto views = scene::read_colmap_model(a / "colmap", a / "images");
  EXPECT_EQ(views.size(), 20u);  // 4x3 nadir + 2 oblique sites x 4 directions
  for (const auto& v : views) EXPECT_TRUE(fs::exists(v.image_path)) << v.image_path;
  const nlohmann::json tiles = read_json(a / "tiles.json");
  ASSERT_EQ(tiles["tiles"].size(), 4u);
  const scene::TriangleMesh truth = scene::load_mesh(a / "truth/mesh.ply");
  EXPECT_GT(truth.num_faces(), 6000u);
  EXPECT_LT(truth.num_faces(), 11000u);
  const auto evals = scene::read_colmap_model(a / "truth/eval_cameras", a / "truth/eval_cameras");
  // 2x2 tiles: 4 border midpoints + 1 corner nadir, 4 obliques.
  EXPECT_EQ(evals.size(), 9u);
  for (const auto& v : evals) {
    EXPECT_TRUE(fs::exists(a / "truth/eval_cameras" / v.name)) << v.name;
    EXPECT_TRUE(fs::exists(a / "truth/eval_cameras" / (fs::path(v.name).stem().string() + "_mask.png"))) << v.name;
  }
}

TEST_F(SynthTiny, TileMeshesOverlapButDisagreeThere) {
  const scene::TriangleMesh t00 = scene::load_mesh(dir_ / "a/tiles/tile_0_0.ply");
  const scene::TriangleMesh t10 = scene::load_mesh(dir_ / "a/tiles/tile_1_0.ply");
  const scene::TriangleMesh truth = scene::load_mesh(dir_ / "a/truth/mesh.ply");
  // The 2x2 grid is centred on the origin: x = 0 is the border between tiles 0_0 and 1_0.
  EXPECT_GT(t00.bounds().max.x(), 0.2f);
  EXPECT_LT(t10.bounds().min.x(), -0.2f);
  std::size_t faces = 0;
  for (const auto* t : {&t00, &t10}) faces += t->num_faces();
  EXPECT_GT(faces, truth.num_faces() / 2);  // two of four tiles, plus the overlap
  // Same vertex in both tiles (nearest pair within the jitter) is never at the same position.
  std::size_t identical = 0, near = 0;
  for (const auto& p : t00.vertices) {
    if (p.x() < -0.5f) continue;
    for (const auto& q : t10.vertices) {
      const float d = (p - q).norm();
      if (d < 0.2f) ++near;
      if (d == 0.0f) ++identical;
    }
  }
  EXPECT_GT(near, 10u);
  EXPECT_EQ(identical, 0u);
}

TEST_F(SynthTiny, ObliquePhotosSeeAcrossTileBordersBehindBuildings) {
  // The paper's Figure 3 case: ground of one tile hidden, in some photo, by a building of another.
  const synth::World world(*synth::preset_by_name("tiny"), 7);
  const scene::TriangleMesh truth = scene::load_mesh(dir_ / "a/truth/mesh.ply");
  scene::RayCaster caster;
  caster.add_mesh(truth);
  caster.commit();
  const auto views = scene::read_colmap_model(dir_ / "a/colmap", dir_ / "a/images");
  std::size_t cross_tile_occlusions = 0;
  for (const auto& view : views) {
    for (std::size_t f = 0; f < truth.num_faces(); f += 3) {
      const Eigen::Vector3d c = truth.face_centroid(f);
      if (truth.face_normal(f).z() < 0.9 || world.building_at(c.x(), c.y(), 0.5) >= 0) continue;  // ground only
      Eigen::Vector2d px;
      if (!view.camera.project(c, px) || !view.camera.in_image(px)) continue;
      const Eigen::Vector3d d = (c - view.camera.center()).normalized();
      const scene::RayHit hit = caster.intersect(view.camera.center().cast<float>(), d.cast<float>());
      if (!hit.hit() || hit.face == f) continue;
      const Eigen::Vector3d blocker = truth.face_centroid(hit.face);
      int fi, fj, bi, bj;
      world.grid().cell_of(c.x(), c.y(), fi, fj);
      world.grid().cell_of(blocker.x(), blocker.y(), bi, bj);
      if ((fi != bi || fj != bj) && world.building_at(blocker.x(), blocker.y(), 0.1) >= 0) ++cross_tile_occlusions;
    }
  }
  EXPECT_GT(cross_tile_occlusions, 10u);
}

TEST_F(SynthTiny, RecordsWhichFacesEachCarCovers) {
  const nlohmann::json moving = read_json(dir_ / "a/truth/moving_objects.json");
  const scene::TriangleMesh truth = scene::load_mesh(dir_ / "a/truth/mesh.ply");
  ASSERT_EQ(moving["photos"].size(), 20u);
  std::size_t cars = 0, covered = 0;
  for (const auto& photo : moving["photos"]) {
    for (const auto& car : photo["cars"]) {
      ++cars;
      for (const auto& f : car["covered_faces"]) {
        EXPECT_LT(f.get<std::size_t>(), truth.num_faces());
        ++covered;
      }
    }
  }
  EXPECT_GE(cars, 12u);
  EXPECT_GT(covered, cars);  // a 4.4 m car covers several 1.3 m faces
}

TEST_F(SynthTiny, SameSeedGivesIdenticalFilesWhateverTheThreadCount) {
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    synth::generate_scene(*synth::preset_by_name("tiny"), 7, {}, dir_ / "b");
  }
  std::size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), dir_ / "a");
    ASSERT_TRUE(fs::exists(dir_ / "b" / rel)) << rel;
    EXPECT_TRUE(read_all(entry.path()) == read_all(dir_ / "b" / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 30u);
}

TEST_F(SynthTiny, RefusesANonEmptyFolderAndLeavesNothingBehind) {
  const fs::path target = dir_ / "busy";
  fs::create_directories(target);
  std::ofstream(target / "keep.txt") << "x";
  try {
    synth::generate_scene(*synth::preset_by_name("tiny"), 7, {}, target);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
  EXPECT_TRUE(fs::exists(target / "keep.txt"));
  EXPECT_FALSE(fs::exists(target / "scene.json"));
}

TEST(SynthPlan, NadirPhotosOverlapLikeADroneSurvey) {
  for (const char* name : {"small", "medium"}) {
    const synth::World world(*synth::preset_by_name(name), 1);
    const auto photos = synth::plan_photos(world);
    // Neighbouring nadir photos: the second's centre ground point lies inside the first at 20% to 30%
    // of the width from the edge, which is 70-80% overlap.
    const auto& a = photos[0].camera;
    const auto& b = photos[1].camera;
    const Eigen::Vector3d ground(b.center().x(), b.center().y(), world.terrain_height(b.center().x(), b.center().y()));
    Eigen::Vector2d px;
    ASSERT_TRUE(a.project(ground, px));
    const double overlap = 1.0 - (px.x() - 0.5 * a.width()) / a.width();
    EXPECT_GT(overlap, 0.7) << name;
    EXPECT_LT(overlap, 0.85) << name;
  }
}

}  // namespace
