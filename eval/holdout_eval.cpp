// Scoring by held-out photos: render the result from each held-out camera and compare with the
// photo where the result covers it, after a per-photo gain fit. Works on real scenes.

#include "eval/evaluate.h"
#include "eval/holdout.h"
#include "eval/report_page.h"
#include "eval/result_render.h"
#include "eval/run_record.h"
#include "eval/tile_seams.h"
#include "eval/unseen_faces.h"
#include "scene/image_store.h"
#include "scene/scene.h"

namespace utx::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The tile boxes that place the border lines, in `scene`'s local frame.
std::vector<scene::Box3> cell_boxes(const scene::Scene& scene, const fs::path& seam_tiles) {
  if (seam_tiles.empty()) {
    std::vector<scene::Box3> boxes;
    for (const scene::Tile& t : scene.tiles) boxes.push_back(t.box);
    return boxes;
  }
  scene::Scene other;
  try {
    other = scene::load_scene(seam_tiles);
  } catch (const scene::SceneError& e) {
    throw ResultError(std::string("--seam-tiles: ") + e.what());
  }
  const Eigen::Vector3d shift = other.origin - scene.origin;
  std::vector<scene::Box3> boxes;
  for (const scene::Tile& t : other.tiles) boxes.push_back({t.box.min + shift, t.box.max + shift});
  return boxes;
}

}  // namespace

json evaluate_holdout(const EvalOptions& options) {
  if (options.holdout < 2) throw ResultError("--holdout must be at least 2 (every K-th photo held out)");
  if (options.holdout_fold >= options.holdout)
    throw ResultError("--holdout-fold " + std::to_string(options.holdout_fold) + " must be below --holdout " +
                      std::to_string(options.holdout));
  const scene::Scene scene = scene::load_scene(options.scene);
  std::vector<std::string> names;
  for (const scene::View& v : scene.views) names.push_back(v.name);
  const std::vector<std::string> held = held_out_views(names, options.holdout, options.holdout_fold);
  if (held.empty()) throw ResultError(options.scene.string() + ": no photo is held out with --holdout " + std::to_string(options.holdout));
  if (const std::optional<RunRecord> record = read_run_record(options.result))
    check_held_out_views(options.result, *record, held);

  const scene::ImageStore images;
  std::vector<TexturedMesh> meshes;
  UnseenTally unseen;
  for (const fs::path& obj : find_obj_files(options.result)) {
    meshes.push_back(load_textured_obj(obj, images, scene.origin));
    mark_filled_faces(meshes.back());
    unseen.add_faces(meshes.back());
  }
  if (meshes.empty()) throw ResultError(options.result.string() + ": no *.obj found");
  const std::size_t mesh_count = meshes.size();
  const ResultScene result(std::move(meshes));
  const int supersample = options.supersample > 0 ? options.supersample : 2;
  const BoxCells cells(cell_boxes(scene, options.seam_tiles));
  const CellOf cell_of = [&cells](double x, double y) { return cells.cell(x, y); };
  const SeamOptions seam_options{options.border_px, options.jump_offset_px, options.jump_span_px};
  SeamSums seams;

  ErrorStats total;
  double psnr_sum = 0;
  json per_photo = json::array();
  for (const std::string& name : held) {
    const scene::View& view = scene.views[*scene.find_view(name)];
    CameraImages ci;
    ci.name = name;
    const ResultRender r = result.render(view.camera, supersample);
    ImagePair& pair = ci.pair;
    pair.width = r.width, pair.height = r.height;
    pair.result = r.rgb;
    pair.reference = images.read_rgb(view.image_path).data();
    const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
    if (pair.reference.size() != n * 3) throw ResultError(view.image_path.string() + ": size differs from its camera");
    pair.valid.resize(n);
    pair.reference_mask.assign(n, 1);  // the photo covers every pixel
    for (std::size_t p = 0; p < n; ++p) pair.valid[p] = r.coverage[p] >= 0.999f;
    GainFit fit;  // per photo: exposure differs between photos
    fit.add(pair);
    ci.gain = fit.gain();
    const ErrorStats s = error_stats(pair, ci.gain, options.gross_threshold);
    total.add(s);
    unseen.add_pixels(pair, r, ci.gain, options.gross_threshold);
    // The result's own surface decides what runs on across a border: the photo has no depth.
    seams.add(pair, surface_pixels(view.camera, result.caster(), cell_of), ci.gain, seam_options);
    psnr_sum += s.psnr();
    per_photo.push_back({{"name", name}, {"psnr", s.psnr()}, {"mae", s.mae()}, {"gross_error_rate", s.gross_rate()},
                         {"coverage", s.coverage()}, {"gain", ci.gain}});
    if (options.write_images) write_camera_images(options.report, ci);
  }
  json out = {{"mode", "holdout"}, {"scene", options.scene.string()}, {"result", options.result.string()},
              {"meshes", mesh_count}, {"holdout", options.holdout},
              {"holdout_fold", options.holdout_fold}, {"held_out", held},
              {"psnr", total.psnr()}, {"mean_photo_psnr", psnr_sum / held.size()}, {"mae", total.mae()},
              {"gross_error_rate", total.gross_rate()}, {"coverage", total.coverage()}, {"seams", seams.to_json(seam_options)}, {"unseen", unseen.to_json()}, {"cameras", per_photo}};
  write_report(options.report, out, "held-out photo");
  return out;
}

}  // namespace utx::eval
