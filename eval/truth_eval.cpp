// Scoring against a synth scene's truth: evaluation-camera renders, seams, per-face checks.

#include <cmath>
#include <fstream>
#include <map>

#include "eval/evaluate.h"
#include "eval/face_checks.h"
#include "eval/json_file.h"
#include "eval/report_page.h"
#include "eval/result_render.h"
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

struct GridInfo {
  double origin_x = 0, origin_y = 0, size = 1;
  int nx = 1, ny = 1;
  int cell(double x, double y) const {
    const int i = std::clamp(static_cast<int>(std::floor((x - origin_x) / size)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((y - origin_y) / size)), 0, ny - 1);
    return j * nx + i;
  }
};

// What the truth surface is at each pixel centre of an evaluation camera: its tile cell (-1:
// nothing), and whether the pixel's surface point joins its right (+x) and lower (+y) neighbour's on
// one continuous surface. Pixels on either side of an occlusion edge (a facade in front of the
// ground behind it) are not joined: a colour step there is the scene, not a tile seam, even where
// the two points happen to lie in different cells.
struct TruthPixels {
  int width = 0;
  std::vector<int> cells;
  std::vector<std::uint8_t> joined_x, joined_y;

  // (dx, dy) is (1, 0) or (0, 1).
  bool joined(int x, int y, int dx) const {
    const std::size_t p = static_cast<std::size_t>(y) * width + x;
    return dx != 0 ? joined_x[p] : joined_y[p];
  }
  // Every step of `steps` pixels from (x, y) along (dx, dy) stays on one surface.
  bool connected(int x, int y, int steps, int dx, int dy) const {
    for (int k = 0; k < steps; ++k)
      if (!joined(x + k * dx, y + k * dy, dx)) return false;
    return true;
  }
};

// Neighbouring points this many pixel footprints apart still lie on one surface: that covers
// ground seen up to about 80 degrees off its normal, while an occlusion edge in these scenes puts
// metres (tens of footprints) between them.
constexpr double kJoinFootprints = 8.0;

TruthPixels truth_pixels(const scene::Camera& camera, const scene::RayCaster& truth, const GridInfo& grid) {
  const int w = camera.width(), h = camera.height();
  std::vector<Eigen::Vector3f> origins(static_cast<std::size_t>(w) * h, camera.center().cast<float>()), dirs(origins.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) dirs[static_cast<std::size_t>(y) * w + x] = camera.unproject_direction({x + 0.5, y + 0.5}).cast<float>();
  std::vector<scene::RayHit> hits;
  truth.intersect_many(origins, dirs, 0.0f, std::numeric_limits<float>::infinity(), hits);
  TruthPixels out;
  out.width = w;
  out.cells.assign(hits.size(), -1);
  out.joined_x.assign(hits.size(), 0);
  out.joined_y.assign(hits.size(), 0);
  std::vector<Eigen::Vector3f> points(hits.size(), Eigen::Vector3f::Zero());
  for (std::size_t p = 0; p < hits.size(); ++p) {
    if (!hits[p].hit()) continue;
    points[p] = origins[p] + dirs[p] * hits[p].t;
    out.cells[p] = grid.cell(points[p].x(), points[p].y());
  }
  const double per_pixel = 1.0 / std::max(camera.intrinsics().fx, camera.intrinsics().fy);
  auto joined = [&](std::size_t p, std::size_t q) -> std::uint8_t {
    if (!hits[p].hit() || !hits[q].hit()) return 0;
    const double footprint = std::max(hits[p].t, hits[q].t) * per_pixel;
    return (points[p] - points[q]).norm() <= kJoinFootprints * footprint;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (x + 1 < w) out.joined_x[p] = joined(p, p + 1);
      if (y + 1 < h) out.joined_y[p] = joined(p, p + w);
    }
  return out;
}

struct SeamSums {
  double band_error = 0, other_error = 0;
  std::size_t band_pixels = 0, other_pixels = 0;
  // Per tile border (lower cell id, higher cell id): summed signed colour differences across it.
  struct Border {
    std::array<double, 3> result{0, 0, 0}, truth{0, 0, 0};
    std::size_t pairs = 0;
    // The same measurement on lines parallel to the border inside each of its two cells: what the
    // excess reads where there is no tile border (texture, noise and patch seams).
    std::array<double, 3> control{0, 0, 0};
    std::size_t control_pairs = 0;
  };
  std::map<std::pair<int, int>, Border> borders;
};

void add_seams(const ImagePair& pair, const TruthPixels& surface, const std::array<double, 3>& gain, int band, int offset,
               int span, SeamSums& sums) {
  const int w = pair.width, h = pair.height;
  const std::vector<int>& cells = surface.cells;
  const std::vector<float> errors = pixel_errors(pair, gain);
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = at(x, y);
      if (!pair.valid[p] || cells[p] < 0) continue;
      bool near_border = false;
      for (int dy = -band; dy <= band && !near_border; ++dy)
        for (int dx = -band; dx <= band && !near_border; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && cells[at(xx, yy)] >= 0 && cells[at(xx, yy)] != cells[p]) near_border = true;
        }
      (near_border ? sums.band_error : sums.other_error) += errors[p];
      ++(near_border ? sums.band_pixels : sums.other_pixels);
    }
  }
  // Colour jump: where neighbours lie in different cells, compare the pixels `offset`,
  // `offset + 1`, ... `offset + span - 1` away on each side, so the jump is seen wherever the
  // tiles' overlap puts it. A tile step is the same at every offset, while the texture detail and
  // the result's pixel noise it is measured against average out over `span` times more samples.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int x1 = x + dx, y1 = y + dy;
        if (x1 >= w || y1 >= h) continue;
        const int ca = cells[at(x, y)], cb = cells[at(x1, y1)];
        if (ca < 0 || cb < 0 || ca == cb) continue;
        // Signed and oriented by cell id: texture detail averages out, a colour step does not.
        const double sign = ca < cb ? 1.0 : -1.0;
        SeamSums::Border& border = sums.borders[{std::min(ca, cb), std::max(ca, cb)}];
        for (int o = offset; o < offset + span; ++o) {
          const int xa = x - o * dx, ya = y - o * dy, xb = x1 + o * dx, yb = y1 + o * dy;
          if (xa < 0 || ya < 0 || xb >= w || yb >= h) break;
          // The surface must run on from a across the border to b.
          if (!surface.connected(xa, ya, 2 * o + 1, dx, dy)) break;
          const std::size_t a = at(xa, ya), b = at(xb, yb);
          if (cells[a] != ca || cells[b] != cb || !pair.valid[a] || !pair.valid[b]) continue;
          for (int c = 0; c < 3; ++c) {
            border.result[c] += sign * gain[c] * (pair.result[a * 3 + c] - pair.result[b * 3 + c]);
            border.truth[c] += sign * (pair.reference[a * 3 + c] - pair.reference[b * 3 + c]);
          }
          ++border.pairs;
        }
        // Control: the pair moved `shift` px into cell a, then into cell b.
        const int shift = 2 * (offset + span);
        for (const auto& [s, cell] : {std::pair{-shift, ca}, std::pair{shift, cb}}) {
          for (int o = offset; o < offset + span; ++o) {
            const int xa = x + (s - o) * dx, ya = y + (s - o) * dy, xb = x1 + (s + o) * dx, yb = y1 + (s + o) * dy;
            if (xa < 0 || ya < 0 || xb >= w || yb >= h || xb < 0 || yb < 0 || xa >= w || ya >= h) break;
            if (!surface.connected(xa, ya, 2 * o + 1, dx, dy)) break;
            const std::size_t a = at(xa, ya), b = at(xb, yb);
            if (cells[a] != cell || cells[b] != cell || !pair.valid[a] || !pair.valid[b]) continue;
            for (int c = 0; c < 3; ++c)
              border.control[c] += sign * (gain[c] * (pair.result[a * 3 + c] - pair.result[b * 3 + c]) -
                                           (pair.reference[a * 3 + c] - pair.reference[b * 3 + c]));
            ++border.control_pairs;
          }
        }
      }
    }
  }
}

json stats_json(const ErrorStats& s) {
  return {{"psnr", s.psnr()}, {"mae", s.mae()}, {"gross_error_rate", s.gross_rate()}, {"coverage", s.coverage()},
          {"pixels", s.pixels}};
}

}  // namespace

json evaluate_truth(const EvalOptions& options) {
  const fs::path truth_dir = options.scene / "truth";
  const json truth = read_json_file(truth_dir / "truth.json", "is this a `utexgen synth` scene?");
  GridInfo grid;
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
  std::vector<TruthPixels> surfaces;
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
    surfaces.push_back(truth_pixels(view.camera, truth_caster, grid));
    renders.push_back(std::move(ci));
    coverages.push_back(std::move(r));
  }
  const std::array<double, 3> gain = fit.gain();

  ErrorStats total;
  SeamSums seams;
  json per_camera = json::array();
  for (std::size_t i = 0; i < renders.size(); ++i) {
    renders[i].gain = gain;
    const ErrorStats s = error_stats(renders[i].pair, gain, options.gross_threshold);
    total.add(s);
    unseen.add_pixels(renders[i].pair, coverages[i], gain, options.gross_threshold);
    add_seams(renders[i].pair, surfaces[i], gain, options.border_px, options.jump_offset_px, options.jump_span_px, seams);
    json entry = stats_json(s);
    entry["name"] = renders[i].name;
    per_camera.push_back(entry);
    if (options.write_images) write_camera_images(options.report, renders[i]);
  }
  const double band = seams.band_pixels ? seams.band_error / seams.band_pixels : 0;
  const double other = seams.other_pixels ? seams.other_error / seams.other_pixels : 0;
  // Mean colour step across each border (mean of the channels' absolute mean differences),
  // weighted by the border's pixel pairs; the excess is the step the truth does not have.
  double jump = 0, truth_jump = 0, excess = 0, control = 0;
  std::size_t jump_pairs = 0, control_pairs = 0;
  json per_border = json::array();
  for (const auto& [cells_of_border, b] : seams.borders) {
    if (b.pairs == 0) continue;  // cells that touch only where no offset pixel is usable
    double r = 0, t = 0, e = 0;
    for (int c = 0; c < 3; ++c) {
      r += std::fabs(b.result[c] / b.pairs) / 3;
      t += std::fabs(b.truth[c] / b.pairs) / 3;
      e += std::fabs((b.result[c] - b.truth[c]) / b.pairs) / 3;
    }
    jump += r * b.pairs, truth_jump += t * b.pairs, excess += e * b.pairs, jump_pairs += b.pairs;
    double k = 0;
    for (int c = 0; c < 3 && b.control_pairs; ++c) k += std::fabs(b.control[c] / b.control_pairs) / 3;
    control += k * b.control_pairs, control_pairs += b.control_pairs;
    per_border.push_back({{"cells", {cells_of_border.first, cells_of_border.second}}, {"jump", r}, {"truth_jump", t},
                          {"jump_excess", e}, {"pairs", b.pairs}, {"control_excess", k},
                          {"control_pairs", b.control_pairs}});
  }
  if (jump_pairs) jump /= jump_pairs, truth_jump /= jump_pairs, excess /= jump_pairs;
  if (control_pairs) control /= control_pairs;

  json out = stats_json(total);
  out["mode"] = "truth";
  out["scene"] = options.scene.string();
  out["result"] = options.result.string();
  out["meshes"] = mesh_count;
  out["gain"] = gain;
  out["seams"] = {{"border_band_px", options.border_px}, {"border_error", band}, {"other_error", other},
                  {"seam_error_ratio", other > 0 ? band / other : 0.0}, {"border_pixels", seams.band_pixels},
                  {"jump", jump}, {"truth_jump", truth_jump}, {"jump_excess", excess}, {"jump_pairs", jump_pairs},
                  {"control_excess", control}, {"control_pairs", control_pairs}, {"borders", per_border}};
  const std::map<std::string, PhotoTruth> photos = read_photo_truth(truth_dir);
  out["faces"] = check_faces(result.meshes(), truth_caster, photos);
  out["unseen"] = unseen.to_json();
  out["unseen"].update(check_unseen_faces(result.meshes(), truth_caster, photos, scene::load_scene(options.scene).views));
  out["cameras"] = per_camera;
  write_report(options.report, out, "truth (albedo x shading)");
  return out;
}

}  // namespace utx::eval
