#include <unistd.h>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "eval/holdout.h"
#include "eval/reference_baker.h"
#include "scene/colmap.h"
#include "scene/image_store.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "synth/generate.h"
#include "synth/tiling.h"
#include "synth/world.h"

namespace fs = std::filesystem;
using namespace utx;

namespace {

constexpr std::uint64_t kSeed = 3;

// True colour for any mesh near the truth: the truth surface found along the face normal.
class TruthColour {
 public:
  TruthColour(const synth::World& world, const fs::path& truth_mesh) : world_(world), mesh_(scene::load_mesh(truth_mesh)) {
    caster_.add_mesh(mesh_);
    caster_.commit();
  }
  Eigen::Vector3f operator()(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
    const Eigen::Vector3d start = point + 0.3 * normal;
    const scene::RayHit hit = caster_.intersect(start.cast<float>(), (-normal).cast<float>(), 0.0f, 0.6f);
    if (!hit.hit()) return world_.true_colour(point, normal);
    return world_.true_colour(start - normal * hit.t, mesh_.face_normal(hit.face));
  }

 private:
  const synth::World& world_;
  scene::TriangleMesh mesh_;
  scene::RayCaster caster_;
};

class EvalTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("utx_eval_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    synth::generate_scene(*synth::preset_by_name("tiny"), kSeed, {}, dir_ / "scene");
    world_ = new synth::World(*synth::preset_by_name("tiny"), kSeed);
    truth_colour_ = new TruthColour(*world_, dir_ / "scene/truth/mesh.ply");
    perfect_ = new nlohmann::json(evaluate(bake_tiles("perfect", [](const std::string&) { return Tint{1, 1, 1}; })));
  }
  static void TearDownTestSuite() {
    delete perfect_;
    delete truth_colour_;
    delete world_;
    if (!std::getenv("UTX_KEEP_TEST_OUTPUT")) fs::remove_all(dir_);
  }

  using Tint = std::array<float, 3>;
  // The truth mesh cut into tiles without jitter: a perfect texturer's geometry.
  static std::vector<synth::TileMesh> truth_tiles() {
    return synth::cut_tiles(scene::load_mesh(dir_ / "scene/truth/mesh.ply"), world_->grid(), 0.035, 0.0, kSeed);
  }
  // Bakes every tile with its true colour times a per-tile tint.
  template <class TintOf>
  static fs::path bake_tiles(const std::string& name, TintOf tint_of) {
    return bake_tiles_tinted_at(name, [&](const std::string& id, const Eigen::Vector3d&) { return tint_of(id); });
  }
  // ... times a tint that depends on the tile and the surface point.
  template <class TintAt>
  static fs::path bake_tiles_tinted_at(const std::string& name, TintAt tint_at) {
    const fs::path out = dir_ / name;
    for (const synth::TileMesh& tile : truth_tiles()) {
      const std::string& id = tile.id;
      const scene::TriangleMesh& mesh = tile.mesh;
      eval::ReferenceBakeOptions options;
      options.texels_per_face = 32;
      eval::bake_reference(
          mesh,
          [&](std::size_t f, const Eigen::Vector3d& p) {
            const Eigen::Vector3f c = (*truth_colour_)(p, mesh.face_normal(f));
            const Tint tint = tint_at(id, p);
            return Eigen::Vector3f(c.x() * tint[0], c.y() * tint[1], c.z() * tint[2]);
          },
          id, out / "tiles" / id, options);
    }
    return out;
  }
  static nlohmann::json evaluate(const fs::path& result) {
    eval::EvalOptions options;
    options.scene = dir_ / "scene";
    options.result = result;
    options.report = result / "eval";
    return eval::evaluate_truth(options);
  }

  static fs::path dir_;
  static synth::World* world_;
  static TruthColour* truth_colour_;
  static nlohmann::json* perfect_;
};
fs::path EvalTiny::dir_;
synth::World* EvalTiny::world_ = nullptr;
TruthColour* EvalTiny::truth_colour_ = nullptr;
nlohmann::json* EvalTiny::perfect_ = nullptr;

TEST_F(EvalTiny, PerfectResultScoresHighWithoutSeams) {
  const nlohmann::json& r = *perfect_;
  EXPECT_GT(r["psnr"].get<double>(), 35.0) << r.dump(1);
  EXPECT_LT(r["gross_error_rate"].get<double>(), 0.005);
  EXPECT_GT(r["coverage"].get<double>(), 0.95);
  EXPECT_NEAR(r["seams"]["seam_error_ratio"].get<double>(), 1.0, 0.3);
  EXPECT_LT(std::fabs(r["seams"]["jump_excess"].get<double>()), 0.01);
  EXPECT_LT(r["seams"]["control_excess"].get<double>(), 0.01);
  EXPECT_GT(r["seams"]["control_pairs"].get<double>(), r["seams"]["jump_pairs"].get<double>() / 2);
  EXPECT_FALSE(r["faces"]["faces_json"].get<bool>());
  for (const char* f : {"eval.json", "index.html", "eval_0000_result.png", "eval_0000_error.png", "eval_0000_reference.png"})
    EXPECT_TRUE(fs::exists(dir_ / "perfect/eval" / f)) << f;
}

TEST_F(EvalTiny, ExposureOfTheWholeResultDoesNotMatter) {
  const nlohmann::json r = evaluate(bake_tiles("dark", [](const std::string&) { return Tint{0.7f, 0.75f, 0.8f}; }));
  EXPECT_GT(r["psnr"].get<double>(), 34.0);
  EXPECT_NEAR(r["gain"][0].get<double>(), 1 / 0.7, 0.05);
}

TEST_F(EvalTiny, TilesTintedDifferentlyShowASeamJump) {
  const nlohmann::json r = evaluate(bake_tiles("tinted", [](const std::string& id) {
    return id == "0_0" || id == "1_1" ? Tint{1.15f, 1.1f, 0.9f} : Tint{0.87f, 0.9f, 1.1f};
  }));
  const double jump = r["seams"]["jump_excess"].get<double>();
  EXPECT_GT(jump, 0.01) << r["seams"].dump();
  EXPECT_GT(jump, 5 * std::fabs((*perfect_)["seams"]["jump_excess"].get<double>()));
  // A tint per tile is a step at the borders only: lines inside the tiles stay at the perfect level.
  EXPECT_LT(r["seams"]["control_excess"].get<double>(), jump / 4) << r["seams"].dump();
  EXPECT_LT(r["psnr"].get<double>(), (*perfect_)["psnr"].get<double>() - 5);
}

TEST_F(EvalTiny, BuildingsColouredWronglyEverywhereAreNoTileSeam) {
  // The same error on every building in every tile: where a building in one tile stands in front
  // of another tile's ground, the evaluation image changes cell along the building's outline, but
  // that colour step is the scene's (an occlusion edge), not a step across the tile border.
  const nlohmann::json r = evaluate(bake_tiles_tinted_at("buildings", [](const std::string&, const Eigen::Vector3d& p) {
    const bool building = p.z() > world_->terrain_height(p.x(), p.y()) + 0.3;
    return building ? Tint{1.3f, 1.25f, 1.2f} : Tint{1, 1, 1};
  }));
  const double jump = r["seams"]["jump_excess"].get<double>();
  EXPECT_LT(r["psnr"].get<double>(), (*perfect_)["psnr"].get<double>() - 3) << "the buildings' error is visible";
  // 0.0015 here (a perfect result 0.0008); counting the outlines as border pairs read 0.0149.
  EXPECT_LT(jump, 0.004) << r["seams"].dump();
}

TEST_F(EvalTiny, ATileTexturedFromTheWrongPhotoShowsGrossErrors) {
  // Tile 1_1 takes its colours from photo 0 at the place photo 5's camera sees the point.
  const scene::ImageStore images;
  const auto views = scene::read_colmap_model(dir_ / "scene/colmap", dir_ / "scene/images");
  const scene::ImageRegion photo = images.read_rgb(views[0].image_path);
  const fs::path out = dir_ / "wrong";
  for (const synth::TileMesh& tile : truth_tiles()) {
    const std::string& id = tile.id;
    const scene::TriangleMesh& mesh = tile.mesh;
    eval::ReferenceBakeOptions options;
    options.texels_per_face = 32;
    eval::bake_reference(
        mesh,
        [&](std::size_t f, const Eigen::Vector3d& p) -> Eigen::Vector3f {
          if (id != "1_1") return (*truth_colour_)(p, mesh.face_normal(f));
          Eigen::Vector2d px;
          if (!views[5].camera.project(p, px)) return Eigen::Vector3f::Zero();
          return photo.bilinear(px.x(), px.y());
        },
        id, out / "tiles" / id, options);
  }
  const nlohmann::json r = evaluate(out);
  EXPECT_GT(r["gross_error_rate"].get<double>(), 0.05) << r.dump(1);
  EXPECT_GT(r["gross_error_rate"].get<double>(), 20 * (*perfect_)["gross_error_rate"].get<double>());
}

TEST_F(EvalTiny, FacesTexturedFromPhotosThatCannotSeeThemAreCounted) {
  // Per face: the photo seeing it most frontally, with or without checking that nothing blocks it.
  const auto views = scene::read_colmap_model(dir_ / "scene/colmap", dir_ / "scene/images");
  const scene::TriangleMesh truth = scene::load_mesh(dir_ / "scene/truth/mesh.ply");
  scene::RayCaster caster;
  caster.add_mesh(truth);
  caster.commit();
  std::vector<std::string> names;
  for (const auto& v : views) names.push_back(v.name);
  auto choose = [&](const scene::TriangleMesh& mesh, bool check_occlusion) {
    std::vector<int> face_view(mesh.num_faces(), -1);
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const Eigen::Vector3d c = mesh.face_centroid(f), n = mesh.face_normal(f);
      double best = 0.2;
      for (std::size_t v = 0; v < views.size(); ++v) {
        Eigen::Vector2d px;
        if (!views[v].camera.project(c, px) || !views[v].camera.in_image(px)) continue;
        const Eigen::Vector3d to = c - views[v].camera.center();
        const double cosine = -n.dot(to.normalized());
        if (cosine <= best) continue;
        if (check_occlusion && caster.occluded(views[v].camera.center().cast<float>(), to.normalized().cast<float>(), 0.0f,
                                               static_cast<float>(to.norm() - 0.3)))
          continue;
        best = cosine;
        face_view[f] = static_cast<int>(v);
      }
    }
    return face_view;
  };
  nlohmann::json rates[2];
  for (int careful = 0; careful < 2; ++careful) {
    const fs::path out = dir_ / (careful ? "careful" : "naive");
    for (const auto& entry : fs::directory_iterator(dir_ / "scene/tiles")) {
      const std::string id = entry.path().stem().string().substr(5);
      const scene::TriangleMesh mesh = scene::load_mesh(entry.path());
      eval::ReferenceBakeOptions options;
      options.texels_per_face = 2;
      options.view_names = names;
      options.face_view = choose(mesh, careful == 1);
      eval::bake_reference(mesh, [](std::size_t, const Eigen::Vector3d&) { return Eigen::Vector3f(0.5f, 0.5f, 0.5f); }, id,
                           out / "tiles" / id, options);
    }
    eval::EvalOptions options;
    options.scene = dir_ / "scene";
    options.result = out;
    options.report = out / "eval";
    options.write_images = false;
    rates[careful] = eval::evaluate_truth(options)["faces"];
  }
  ASSERT_TRUE(rates[0]["faces_json"].get<bool>());
  EXPECT_GT(rates[0]["faces_with_view"].get<std::size_t>(), 5000u);
  EXPECT_GT(rates[0]["visibility_error_rate"].get<double>(), 0.002) << rates[0].dump();
  EXPECT_LT(rates[1]["visibility_error_rate"].get<double>(), rates[0]["visibility_error_rate"].get<double>() / 3) << rates[1].dump();
  // Cars stand in single photos on open ground, which the most frontal photo often is.
  EXPECT_GT(rates[0]["occluder_faces"].get<std::size_t>(), 0u);
}

TEST_F(EvalTiny, FilledFacesAreScoredApartFromPhotoTexturedOnesAndSeenOnesAreCounted) {
  // True colours everywhere, except a band of faces listed as filled and coloured black: their
  // error must show in the filled numbers only, and, being open ground, some photo sees them.
  const fs::path out = dir_ / "filled";
  std::size_t listed = 0;
  for (const synth::TileMesh& tile : truth_tiles()) {
    const scene::TriangleMesh& mesh = tile.mesh;
    std::vector<std::uint8_t> filled(mesh.num_faces(), 0);
    eval::ReferenceBakeOptions options;
    options.texels_per_face = 16;
    options.view_names = {};
    options.face_view.assign(mesh.num_faces(), -1);
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const Eigen::Vector3d c = mesh.face_centroid(f);
      if (mesh.face_normal(f).z() > 0.9 && c.z() < 2.0 && std::fmod(std::fabs(c.x()), 10.0) < 1.0) {
        filled[f] = 1;
        options.filled_faces.push_back(f);
      }
    }
    listed += options.filled_faces.size();
    eval::bake_reference(
        mesh,
        [&](std::size_t f, const Eigen::Vector3d& p) {
          return filled[f] ? Eigen::Vector3f::Zero().eval() : (*truth_colour_)(p, mesh.face_normal(f));
        },
        tile.id, out / "tiles" / tile.id, options);
  }
  ASSERT_GT(listed, 100u);
  const nlohmann::json u = evaluate(out)["unseen"];
  EXPECT_EQ(u["filled_faces"].get<std::size_t>(), listed) << u.dump();
  EXPECT_EQ(u["untextured_faces"].get<std::size_t>(), 0u);
  EXPECT_GT(u["filled_pixel_share"].get<double>(), 0.01);
  EXPECT_GT(u["filled_mae"].get<double>(), 0.1);
  // One gain is fitted over all pixels, the black ones too, so the photo pixels lose a little.
  EXPECT_GT(u["photo_psnr"].get<double>(), 30.0);
  EXPECT_GT(u["filled_error_ratio"].get<double>(), 5.0);
  // Every face of this result has face_view -1; the filled band is ground that photos see.
  EXPECT_GT(u["unseen_seen_by_a_photo"].get<std::size_t>(), listed);
  EXPECT_EQ((*perfect_)["unseen"]["filled_faces"].get<std::size_t>(), 0u);
}

TEST(Holdout, EveryKthViewByNameIsHeldOut) {
  const std::vector<std::string> names = {"c.png", "a.png", "e.png", "b.png", "d.png", "f.png", "g.png"};
  EXPECT_EQ(eval::held_out_views(names, 3), (std::vector<std::string>{"c.png", "f.png"}));
  EXPECT_TRUE(eval::is_held_out("f.png", names, 3));
  EXPECT_FALSE(eval::is_held_out("a.png", names, 3));
  EXPECT_TRUE(eval::held_out_views(names, 1).empty());
}

TEST(Holdout, FoldsHoldEveryViewOutExactlyOnce) {
  const std::vector<std::string> names = {"c.png", "a.png", "e.png", "b.png", "d.png", "f.png", "g.png"};
  EXPECT_EQ(eval::held_out_views(names, 3, 0), (std::vector<std::string>{"a.png", "d.png", "g.png"}));
  EXPECT_EQ(eval::held_out_views(names, 3, 1), (std::vector<std::string>{"b.png", "e.png"}));
  EXPECT_EQ(eval::held_out_views(names, 3, 2), eval::held_out_views(names, 3));
  EXPECT_TRUE(eval::is_held_out("g.png", names, 3, 0));
  EXPECT_FALSE(eval::is_held_out("g.png", names, 3, 1));
}

}  // namespace
