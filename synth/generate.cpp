#include "synth/generate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "scene/image_write.h"
#include "scene/raycaster.h"
#include "scene/scene.h"
#include "synth/camera_plan.h"
#include "synth/cars.h"
#include "synth/photo_effects.h"
#include "synth/render.h"
#include "synth/rng.h"
#include "synth/scene_files.h"
#include "synth/tiling.h"
#include "synth/truth_mesh.h"
#include "synth/world.h"

namespace utx::synth {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

// The pose error of a real reconstruction: the camera written to the model differs slightly from
// the one that took the photo.
scene::Camera perturbed(const scene::Camera& camera, const SynthOptions& options, std::uint64_t seed, std::uint64_t index) {
  if (options.pose_noise_m <= 0 && options.pose_noise_deg <= 0) return camera;
  Rng rng(seed, Stream::PoseNoise, index);
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
  const double angle = options.pose_noise_deg * 3.14159265358979323846 / 180.0 * rng.normal();
  const Eigen::Vector3d shift(rng.normal() * options.pose_noise_m, rng.normal() * options.pose_noise_m,
                              rng.normal() * options.pose_noise_m);
  const Eigen::Matrix3d r = camera.rotation() * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  const Eigen::Vector3d centre = camera.center() + shift;
  return scene::Camera(camera.intrinsics(), r, -r * centre);
}

void write_json(const fs::path& path, const json& value) {
  core::write_file_atomically(path, [&](std::ostream& out) { out << value.dump(1) << '\n'; });
}

std::string stem(const std::string& name) { return fs::path(name).stem().string(); }

void report(const SynthOptions& options, const std::string& step, double fraction) {
  if (options.progress) options.progress(step, fraction);
}

}  // namespace

SynthSummary generate_scene(const Preset& preset, std::uint64_t seed, const SynthOptions& options, const fs::path& out) {
  if (options.photo_format != "jpg" && options.photo_format != "png")
    throw std::runtime_error("synth: photo format '" + options.photo_format + "' is not jpg or png");
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw std::runtime_error("synth: output folder " + out.string() + " exists and is not empty");
  const fs::path target = fs::absolute(out).lexically_normal();
  const fs::path work = target.parent_path() / (target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(work);
  for (const char* sub : {"images", "colmap", "tiles", "truth/eval_cameras"}) fs::create_directories(work / sub);

  try {
    SynthSummary summary;
    const World world(preset, seed);
    report(options, "mesh", 0);
    const scene::TriangleMesh truth = build_truth_mesh(world);
    summary.faces = truth.num_faces();
    scene::save_ply(truth, work / "truth/mesh.ply");

    const double step = preset.tile_size / preset.grid_cells_per_tile;
    // At least one face row of overlap, which the ~1% of a coarse preset would not reach.
    const double overlap = std::max(options.tile_overlap, 1.01 * step / preset.tile_size);
    std::vector<TileMesh> tiles = cut_tiles(truth, world.grid(), overlap, 0.05 * step, seed);
    for (const TileMesh& t : tiles) scene::save_ply(t.mesh, work / "tiles" / ("tile_" + t.id + ".ply"));
    summary.tiles = tiles.size();

    scene::RayCaster caster;
    caster.add_mesh(truth);
    caster.commit();

    const std::vector<PlannedCamera> photos = plan_photos(world);
    std::vector<scene::View> views;
    json photos_truth = json::array(), moving = json::array();
    for (std::size_t p = 0; p < photos.size(); ++p) {
      report(options, "photos", static_cast<double>(p) / photos.size());
      PlannedCamera plan = photos[p];
      plan.name = stem(plan.name) + "." + options.photo_format;
      const std::vector<Car> cars = place_cars(world, caster, truth, plan.camera, preset.cars_per_photo, p);
      ViewRender render = render_view(world, caster, truth, plan.camera, preset.supersample, cars);
      const PhotoExposure exposure = draw_exposure(seed, p);
      apply_photo_effects(render.rgb, render.width, exposure, options.photo_noise, seed, p);
      scene::write_image(work / "images" / plan.name, render.width, render.height, 3, render.rgb, scene::Encoding::Srgb8);

      views.push_back({plan.name, fs::path("images") / plan.name, perturbed(plan.camera, options, seed, p)});
      json entry = {{"name", plan.name}, {"kind", plan.kind}, {"gain", exposure.gain},
                    {"white_balance", exposure.white_balance}, {"true_center", vec(plan.camera.center())}};
      photos_truth.push_back(entry);
      json car_list = json::array();
      for (std::size_t c = 0; c < cars.size(); ++c) {
        car_list.push_back({{"center", vec(cars[c].centre)}, {"heading", cars[c].heading}, {"length", cars[c].length},
                            {"width", cars[c].width}, {"height", cars[c].height}, {"albedo", vec(cars[c].albedo)},
                            {"covered_faces", render.faces_covered_by_car[c]}});
      }
      summary.cars += cars.size();
      moving.push_back({{"photo", plan.name}, {"cars", car_list}});
    }
    write_colmap(views, work / "colmap");

    const std::vector<PlannedCamera> evals = plan_eval_cameras(world);
    std::vector<scene::View> eval_views;
    json evals_truth = json::array();
    for (std::size_t e = 0; e < evals.size(); ++e) {
      report(options, "eval cameras", static_cast<double>(e) / evals.size());
      const PlannedCamera& plan = evals[e];
      const ViewRender render = render_view(world, caster, truth, plan.camera, preset.supersample);
      const fs::path dir = work / "truth/eval_cameras";
      // 16-bit sRGB PNG: precise enough for scoring, and (unlike EXR) byte-identical between runs.
      scene::write_image(dir / plan.name, render.width, render.height, 3, render.rgb, scene::Encoding::Srgb16);
      std::vector<float> mask(render.coverage.size());
      for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = render.coverage[i] >= 1.0f ? 1.0f : 0.0f;
      scene::write_image(dir / (stem(plan.name) + "_mask.png"), render.width, render.height, 1, mask, scene::Encoding::Srgb8);
      eval_views.push_back({plan.name, fs::path(plan.name), plan.camera});
      evals_truth.push_back({{"name", plan.name}, {"kind", plan.kind}, {"render", plan.name},
                             {"mask", stem(plan.name) + "_mask.png"}});
    }
    write_colmap(eval_views, work / "truth/eval_cameras");
    summary.photos = photos.size();
    summary.eval_cameras = evals.size();

    write_scene_files(work, views, tiles);

    const TileGrid& g = world.grid();
    json buildings = json::array();
    for (const Building& b : world.buildings())
      buildings.push_back({{"min", {b.x0, b.y0, b.base_z}}, {"max", {b.x1, b.y1, b.roof_z}}, {"roof_albedo", vec(b.roof_albedo)}});
    const json truth_record = {
        {"preset", preset.name}, {"seed", seed},
        {"tile_grid", {{"origin", {g.origin_x, g.origin_y}}, {"tile_size", g.tile_size}, {"nx", g.nx}, {"ny", g.ny}}},
        {"tile_overlap", overlap},
        {"sun", {{"direction", vec(world.sun().direction)}, {"sun_radiance", vec(world.sun().sun_radiance)},
                 {"sky_radiance", vec(world.sun().sky_radiance)}}},
        {"photo_noise", options.photo_noise}, {"pose_noise_m", options.pose_noise_m}, {"pose_noise_deg", options.pose_noise_deg},
        {"photo_format", options.photo_format}, {"photos", photos_truth}, {"eval_cameras", evals_truth}, {"buildings", buildings},
        {"faces", summary.faces}};
    write_json(work / "truth/truth.json", truth_record);
    write_json(work / "truth/moving_objects.json", {{"mesh", "mesh.ply"}, {"photos", moving}});

    if (fs::exists(target)) fs::remove(target);  // empty, checked above
    fs::rename(work, target);
    report(options, "done", 1);
    return summary;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(work, ignored);
    throw;
  }
}

}  // namespace utx::synth
