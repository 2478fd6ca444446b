// Held-out evaluation on the real drone scene data/brighton_beach_1000.

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "eval/holdout.h"
#include "eval/reference_baker.h"
#include "scene/image_store.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using namespace utx;

namespace {

const fs::path kData = fs::path(UTEXGEN_TEST_DATA_DIR) / "brighton_beach_1000";

// For each face the most frontal unoccluded photo that is not held out (-1: none).
std::vector<int> best_photos(const scene::Scene& scene, const scene::TriangleMesh& mesh, int holdout) {
  std::vector<std::string> names;
  for (const auto& v : scene.views) names.push_back(v.name);
  const std::vector<std::string> held = eval::held_out_views(names, holdout);
  scene::RayCaster caster;
  caster.add_mesh(mesh);
  caster.commit();
  std::vector<int> face_view(mesh.num_faces(), -1);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d c = mesh.face_centroid(f), n = mesh.face_normal(f);
    double best = 0.1;
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
      if (std::find(held.begin(), held.end(), scene.views[v].name) != held.end()) continue;
      const scene::Camera& cam = scene.views[v].camera;
      Eigen::Vector2d px;
      if (!cam.project(c, px) || !cam.in_image(px, 2)) continue;
      const Eigen::Vector3d to = c - cam.center();
      const double cosine = std::fabs(n.dot(to.normalized()));  // the mesh's winding is not known here
      if (cosine <= best) continue;
      if (caster.occluded(cam.center().cast<float>(), to.normalized().cast<float>(), 0.0f, static_cast<float>(to.norm() * 0.995)))
        continue;
      best = cosine;
      face_view[f] = static_cast<int>(v);
    }
  }
  return face_view;
}

// Textures the faces `keep` selects from their photo in `face_view`, times `tint`; with
// `wrong_photo`, samples the next photo's image through the chosen camera instead.
void bake_from_photos(const scene::Scene& scene, const scene::TriangleMesh& mesh, const std::vector<int>& face_view,
                      const std::function<bool(std::size_t)>& keep, bool wrong_photo, float tint, const fs::path& out) {
  const scene::ImageStore images;
  std::vector<scene::ImageRegion> photos;
  for (const auto& v : scene.views) photos.push_back(images.read_rgb(v.image_path));
  scene::TriangleMesh part;
  part.vertices = mesh.vertices;  // unused vertices are harmless in the OBJ
  std::vector<int> part_view;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if (keep(f)) part.faces.push_back(mesh.faces[f]), part_view.push_back(face_view[f]);
  eval::ReferenceBakeOptions options;
  options.texels_per_face = 6;
  eval::bake_reference(
      part,
      [&](std::size_t f, const Eigen::Vector3d& p) -> Eigen::Vector3f {
        const int v = part_view[f];
        if (v < 0) return Eigen::Vector3f::Zero();
        Eigen::Vector2d px;
        scene.views[v].camera.project(p, px);
        const std::size_t source = wrong_photo ? (v + 1) % photos.size() : static_cast<std::size_t>(v);
        return tint * photos[source].bilinear(px.x(), px.y());
      },
      out.filename().string(), out, options);
}

// A scene of the brighton photos whose tiles.json lists `boxes` (as JSON objects), every tile
// naming the same mesh.
fs::path write_scene(const fs::path& dir, const fs::path& mesh_path, const std::vector<std::string>& boxes) {
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << "{\"cameras\": {\"format\": \"colmap\", \"path\": \"" << (kData / "model_txt").string()
                                    << "\"}, \"images\": \"" << (kData / "images").string() << "\", \"tiles\": \"tiles.json\"}\n";
  std::ofstream tiles(dir / "tiles.json");
  tiles << "{\"tiles\": [";
  for (std::size_t i = 0; i < boxes.size(); ++i)
    tiles << (i ? ", " : "") << "{\"id\": \"t" << i << "\", \"mesh\": \"" << mesh_path.string() << "\", \"box\": " << boxes[i] << "}";
  tiles << "]}\n";
  return dir;
}

TEST(HoldoutBrighton, ScoresAPhotoTexturedMeshAgainstHeldOutPhotos) {
  const fs::path dir = fs::temp_directory_path() / ("utx_holdout_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path mesh_path = kData / "mesh_sparse_fixedf_delaunay25d_enu.ply";
  write_scene(dir, mesh_path, {R"({"min": [-1000, -1000, -1000], "max": [1000, 1000, 1000]})"});
  const scene::Scene scene = scene::load_scene(dir / "scene.json");
  ASSERT_EQ(scene.views.size(), 18u);
  const scene::TriangleMesh mesh = scene::load_mesh(mesh_path);

  const std::vector<int> face_view = best_photos(scene, mesh, 3);
  nlohmann::json scores[2];
  for (int wrong = 0; wrong < 2; ++wrong) {
    const fs::path result = dir / (wrong ? "wrong" : "good");
    bake_from_photos(scene, mesh, face_view, [](std::size_t) { return true; }, wrong == 1, 1.0f, result / "tiles/mesh");
    eval::EvalOptions options;
    options.scene = dir;
    options.result = result;
    options.report = result / "eval";
    options.holdout = 3;
    options.supersample = 1;
    scores[wrong] = eval::evaluate_holdout(options);
    std::cout << (wrong ? "wrong photo: " : "best photo: ") << "PSNR " << scores[wrong]["psnr"] << " dB, MAE "
              << scores[wrong]["mae"] << ", gross " << scores[wrong]["gross_error_rate"] << ", coverage "
              << scores[wrong]["coverage"] << '\n';
  }
  EXPECT_EQ(scores[0]["held_out"].size(), 6u);
  EXPECT_GT(scores[0]["coverage"].get<double>(), 0.25);  // the mesh leaves out the forest and the sky
  EXPECT_GT(scores[0]["psnr"].get<double>(), 18.0);
  EXPECT_GT(scores[0]["psnr"].get<double>(), scores[1]["psnr"].get<double>() + 2.0);
  EXPECT_LT(scores[0]["gross_error_rate"].get<double>(), scores[1]["gross_error_rate"].get<double>());
  EXPECT_TRUE(fs::exists(dir / "good/eval/index.html"));
  fs::remove_all(dir);
}

TEST(HoldoutBrighton, ATileTintedApartShowsAStepAtItsBorderAndNotInsideTheTiles) {
  const fs::path dir = fs::temp_directory_path() / ("utx_holdout_seam_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path mesh_path = kData / "mesh_sparse_fixedf_delaunay25d_enu.ply";
  const scene::TriangleMesh mesh = scene::load_mesh(mesh_path);
  const scene::Box3 bounds = mesh.bounds();
  const double x_mid = bounds.center().x();
  // Two tiles cut at x_mid, their boxes overlapping by 1 m on either side of the cut as
  // `utexgen tile` writes them; the border line is the cut.
  const std::string left = R"({"min": [-1000, -1000, -1000], "max": [)" + std::to_string(x_mid + 1) + ", 1000, 1000]}";
  const std::string right = R"({"min": [)" + std::to_string(x_mid - 1) + R"(, -1000, -1000], "max": [1000, 1000, 1000]})";
  const fs::path two_tiles = write_scene(dir / "two_tiles", mesh_path, {left, right});
  const fs::path one_tile = write_scene(dir / "one_tile", mesh_path, {R"({"min": [-1000, -1000, -1000], "max": [1000, 1000, 1000]})"});
  const scene::Scene scene = scene::load_scene(two_tiles);
  const std::vector<int> face_view = best_photos(scene, mesh, 3);
  auto in_left = [&](std::size_t f) { return mesh.face_centroid(f).x() < x_mid; };

  auto score = [&](const std::string& name, float right_tint, const fs::path& scene_dir, const fs::path& seam_tiles) {
    const fs::path result = dir / name;
    if (!fs::exists(result)) {
      bake_from_photos(scene, mesh, face_view, in_left, false, 1.0f, result / "tiles/left");
      bake_from_photos(scene, mesh, face_view, [&](std::size_t f) { return !in_left(f); }, false, right_tint, result / "tiles/right");
    }
    eval::EvalOptions options;
    options.scene = scene_dir;
    options.result = result;
    options.report = result / ("eval_" + scene_dir.filename().string());
    options.holdout = 3;
    options.supersample = 1;
    options.seam_tiles = seam_tiles;
    return eval::evaluate_holdout(options)["seams"];
  };
  const nlohmann::json even = score("even", 1.0f, two_tiles, {});
  const nlohmann::json tinted = score("tinted", 1.3f, two_tiles, {});
  std::cout << "even: " << even.dump() << "\ntinted: " << tinted.dump() << '\n';
  ASSERT_EQ(even["borders"].size(), 1u);
  EXPECT_GT(even["jump_pairs"].get<double>(), 1000);
  // The cut crosses real edges of the photos, which the render of a coarse mesh reproduces only in
  // part: the even result has an excess of its own there. The tint adds a step to it.
  const double added = tinted["jump_excess"].get<double>() - even["jump_excess"].get<double>();
  EXPECT_GT(added, 0.02);
  // Inside each tile the tint scales the texture but adds no step.
  EXPECT_LT(std::fabs(tinted["control_excess"].get<double>() - even["control_excess"].get<double>()), added / 4);

  // The same result scored in a one-tile scene on the two-tile scene's lines.
  const nlohmann::json lines_of_other = score("even", 1.0f, one_tile, two_tiles);
  EXPECT_EQ(lines_of_other["jump_pairs"], even["jump_pairs"]);
  EXPECT_DOUBLE_EQ(lines_of_other["jump_excess"].get<double>(), even["jump_excess"].get<double>());
  EXPECT_EQ(score("even", 1.0f, one_tile, {})["jump_pairs"].get<double>(), 0);
  fs::remove_all(dir);
}

}  // namespace
