// Held-out evaluation on the real drone scene data/brighton_beach_1000.

#include <unistd.h>

#include <fstream>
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

// Textures each face from the most frontal unoccluded photo that is not held out; with
// `wrong_photo`, samples the next photo's image through the chosen camera instead.
void bake_from_photos(const scene::Scene& scene, const scene::TriangleMesh& mesh, int holdout, bool wrong_photo,
                      const fs::path& out) {
  std::vector<std::string> names;
  for (const auto& v : scene.views) names.push_back(v.name);
  const std::vector<std::string> held = eval::held_out_views(names, holdout);
  scene::RayCaster caster;
  caster.add_mesh(mesh);
  caster.commit();
  const scene::ImageStore images;
  std::vector<scene::ImageRegion> photos;
  for (const auto& v : scene.views) photos.push_back(images.read_rgb(v.image_path));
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
  eval::ReferenceBakeOptions options;
  options.texels_per_face = 6;
  eval::bake_reference(
      mesh,
      [&](std::size_t f, const Eigen::Vector3d& p) -> Eigen::Vector3f {
        const int v = face_view[f];
        if (v < 0) return Eigen::Vector3f::Zero();
        Eigen::Vector2d px;
        scene.views[v].camera.project(p, px);
        const std::size_t source = wrong_photo ? (v + 1) % photos.size() : static_cast<std::size_t>(v);
        return photos[source].bilinear(px.x(), px.y());
      },
      "mesh", out, options);
}

TEST(HoldoutBrighton, ScoresAPhotoTexturedMeshAgainstHeldOutPhotos) {
  const fs::path dir = fs::temp_directory_path() / ("utx_holdout_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path mesh_path = kData / "mesh_sparse_fixedf_delaunay25d_enu.ply";
  std::ofstream(dir / "scene.json") << "{\"cameras\": {\"format\": \"colmap\", \"path\": \"" << (kData / "model_txt").string()
                                    << "\"}, \"images\": \"" << (kData / "images").string() << "\", \"tiles\": \"tiles.json\"}\n";
  std::ofstream(dir / "tiles.json") << "{\"tiles\": [{\"id\": \"0_0\", \"mesh\": \"" << mesh_path.string()
                                    << "\", \"box\": {\"min\": [-1000, -1000, -1000], \"max\": [1000, 1000, 1000]}}]}\n";
  const scene::Scene scene = scene::load_scene(dir / "scene.json");
  ASSERT_EQ(scene.views.size(), 18u);
  const scene::TriangleMesh mesh = scene::load_mesh(mesh_path);

  nlohmann::json scores[2];
  for (int wrong = 0; wrong < 2; ++wrong) {
    const fs::path result = dir / (wrong ? "wrong" : "good");
    bake_from_photos(scene, mesh, 3, wrong == 1, result / "tiles/mesh");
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

}  // namespace
