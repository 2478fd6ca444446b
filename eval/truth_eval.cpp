// Scoring against a synth scene's truth: evaluation-camera renders, seams, per-face checks.

#include <cmath>
#include <fstream>
#include <map>

#include "eval/evaluate.h"
#include "eval/face_checks.h"
#include "eval/json_file.h"
#include "eval/report_page.h"
#include "eval/result_render.h"
#include "eval/tile_seams.h"
#include "eval/unseen_faces.h"
#include "scene/colmap.h"
#include "scene/image_store.h"
#include "scene/raycaster.h"
#include "scene/scene.h"
#include "synth/preset.h"

namespace utx::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json stats_json(const ErrorStats& s) {
  return {{"psnr", s.psnr()}, {"mae", s.mae()}, {"gross_error_rate", s.gross_rate()}, {"coverage", s.coverage()},
          {"pixels", s.pixels}};
}

}  // namespace

json evaluate_truth(const EvalOptions& options) {
  const fs::path truth_dir = options.scene / "truth";
  const json truth = read_json_file(truth_dir / "truth.json", "is this a `utexgen synth` scene?");
  CellGrid grid;
  int supersample = options.supersample;
  try {
    const json& g = truth.at("tile_grid");
    grid = {g.at("origin").at(0).get<double>(), g.at("origin").at(1).get<double>(), g.at("tile_size").get<double>(),
            g.at("nx").get<int>(), g.at("ny").get<int>()};
    if (supersample <= 0) {
      const auto preset = synth::preset_by_name(truth.at("preset").get<std::string>());
      supersample = preset ? preset->supersample : 2;
    }
  } catch (const json::exception& e) {
    throw ResultError((truth_dir / "truth.json").string() + ": " + e.what());
  }

  const scene::ImageStore images;
  const scene::TriangleMesh truth_mesh = scene::load_mesh(truth_dir / "mesh.ply");
  scene::RayCaster truth_caster;
  truth_caster.add_mesh(truth_mesh);
  truth_caster.commit();

  std::vector<TexturedMesh> meshes;
  UnseenTally unseen;
  for (const fs::path& obj : find_obj_files(options.result)) {
    meshes.push_back(load_textured_obj(obj, images));
    mark_filled_faces(meshes.back());
    unseen.add_faces(meshes.back());
  }
  if (meshes.empty()) throw ResultError(options.result.string() + ": no *.obj found");
  const std::size_t mesh_count = meshes.size();
  const ResultScene result(std::move(meshes));

  const fs::path eval_dir = truth_dir / "eval_cameras";
  const std::vector<scene::View> cameras = scene::read_colmap_model(eval_dir, eval_dir);
  std::vector<CameraImages> renders;
  std::vector<SurfacePixels> surfaces;
  std::vector<ResultRender> coverages;  // the renders without their colours
  GainFit fit;
  for (const scene::View& view : cameras) {
    CameraImages ci;
    ci.name = view.name;
    ResultRender r = result.render(view.camera, supersample);
    ImagePair& pair = ci.pair;
    pair.width = r.width, pair.height = r.height;
    pair.result = std::move(r.rgb);
    pair.reference = images.read_rgb(view.image_path).data();
    const scene::ImageRegion mask = images.read_channel(eval_dir / (fs::path(view.name).stem().string() + "_mask.png"),
                                                        {0, 0, r.width, r.height});
    const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
    if (pair.reference.size() != n * 3 || mask.data().size() != n)
      throw ResultError(view.image_path.string() + ": size differs from its evaluation camera");
    pair.valid.assign(n, 0);
    pair.reference_mask.assign(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
      pair.reference_mask[p] = mask.data()[p] > 0.5f;
      pair.valid[p] = pair.reference_mask[p] && r.coverage[p] >= 0.999f;
    }
    fit.add(pair);
    surfaces.push_back(surface_pixels(view.camera, truth_caster, [&grid](double x, double y) { return grid.cell(x, y); }));
    renders.push_back(std::move(ci));
    coverages.push_back(std::move(r));
  }
  const std::array<double, 3> gain = fit.gain();

  ErrorStats total;
  const SeamOptions seam_options{options.border_px, options.jump_offset_px, options.jump_span_px};
  SeamSums seams;
  json per_camera = json::array();
  for (std::size_t i = 0; i < renders.size(); ++i) {
    renders[i].gain = gain;
    const ErrorStats s = error_stats(renders[i].pair, gain, options.gross_threshold);
    total.add(s);
    unseen.add_pixels(renders[i].pair, coverages[i], gain, options.gross_threshold);
    seams.add(renders[i].pair, surfaces[i], gain, seam_options);
    json entry = stats_json(s);
    entry["name"] = renders[i].name;
    per_camera.push_back(entry);
    if (options.write_images) write_camera_images(options.report, renders[i]);
  }
  json out = stats_json(total);
  out["mode"] = "truth";
  out["scene"] = options.scene.string();
  out["result"] = options.result.string();
  out["meshes"] = mesh_count;
  out["gain"] = gain;
  out["seams"] = seams.to_json(seam_options);
  const std::map<std::string, PhotoTruth> photos = read_photo_truth(truth_dir);
  out["faces"] = check_faces(result.meshes(), truth_caster, photos);
  out["unseen"] = unseen.to_json();
  out["unseen"].update(check_unseen_faces(result.meshes(), truth_caster, photos, scene::load_scene(options.scene).views));
  out["cameras"] = per_camera;
  write_report(options.report, out, "truth (albedo x shading)");
  return out;
}

}  // namespace utx::eval
