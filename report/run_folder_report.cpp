#include "report/run_folder_report.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "eval/textured_mesh.h"
#include "report/html_report.h"
#include "report/palette.h"
#include "report/top_down_raster.h"
#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::report {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return nlohmann::json();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_discarded() ? nlohmann::json() : j;
}

void save_png(const RgbImage& image, const std::filesystem::path& file) {
  scene::write_image(file, image.width, image.height, 3, image.rgb, scene::Encoding::Srgb8);
}

// A picture of one region of the scene, drawn tile by tile.
struct Canvas {
  TopDownView view;
  RgbImage image;
  std::vector<float> zbuffer;
  explicit Canvas(const scene::Box3& region, int size) : view(TopDownView::fit(region, size)) {
    image.resize(view.width, view.height, {1, 1, 1});
  }
};

struct Border {
  std::string title;
  std::string file;
  scene::Box3 region;
  std::vector<std::string> tiles;  // the two tiles that meet there
};

// Pairs of tiles whose boxes touch or overlap along one side; the region is a strip across the
// shared edge, a fifth of a tile wide.
std::vector<Border> tile_borders(const std::vector<scene::Tile>& tiles) {
  std::vector<Border> borders;
  for (std::size_t a = 0; a < tiles.size(); ++a)
    for (std::size_t b = a + 1; b < tiles.size(); ++b) {
      const auto &A = tiles[a].box, &B = tiles[b].box;
      for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        const double lo = std::max(A.min(other), B.min(other)), hi = std::min(A.max(other), B.max(other));
        const double along = std::min(A.size()(other), B.size()(other));
        if (hi - lo < 0.5 * along) continue;  // they only meet at a corner, or not at all
        const double gap = std::max(A.min(axis), B.min(axis)) - std::min(A.max(axis), B.max(axis));
        const double width = 0.1 * std::min(A.size()(axis), B.size()(axis));
        if (gap > width) continue;
        const double edge = 0.5 * (std::max(A.min(axis), B.min(axis)) + std::min(A.max(axis), B.max(axis)));
        Border border;
        border.title = "border " + tiles[a].id + " | " + tiles[b].id;
        border.file = "border_" + tiles[a].id + "_" + tiles[b].id + ".png";
        border.region.min = A.min.cwiseMin(B.min);
        border.region.max = A.max.cwiseMax(B.max);
        border.region.min(axis) = edge - width;
        border.region.max(axis) = edge + width;
        border.region.min(other) = lo;
        border.region.max(other) = hi;
        border.tiles = {tiles[a].id, tiles[b].id};
        borders.push_back(border);
      }
    }
  return borders;
}

FaceShader textured_shader(const eval::TexturedMesh& m) {
  return [&m](std::size_t f, float b1, float b2) -> Eigen::Vector3f {
    const int t = m.face_texture[f];
    if (t < 0) return {1.f, 0.f, 1.f};
    const auto& uv = m.face_uv[f];
    return m.textures[static_cast<std::size_t>(t)].sample((1 - b1 - b2) * uv[0] + b1 * uv[1] + b2 * uv[2]);
  };
}

std::filesystem::path tile_obj(const std::filesystem::path& run_dir, const std::string& id) {
  return run_dir / "tiles" / id / (id + ".obj");
}

// Draws every tile of `run_dir` that exists into the canvases of the borders it takes part in.
// The OBJ files are in the user's frame, the tiles and borders in the scene's local one.
void draw_borders(const std::filesystem::path& run_dir, const scene::Scene& scene, const std::vector<Border>& borders,
                  std::vector<Canvas>& canvases, const scene::ImageStore& images) {
  for (const auto& tile : scene.tiles) {
    const auto obj = tile_obj(run_dir, tile.id);
    if (!std::filesystem::exists(obj)) continue;
    const eval::TexturedMesh m = eval::load_textured_obj(obj, images, scene.origin);
    const FaceShader shade = textured_shader(m);
    for (std::size_t i = 0; i < borders.size(); ++i)
      if (std::find(borders[i].tiles.begin(), borders[i].tiles.end(), tile.id) != borders[i].tiles.end())
        rasterize_top_down(m.mesh, shade, canvases[i].view, canvases[i].image, canvases[i].zbuffer);
  }
}

}  // namespace

void write_run_folder_report(const std::filesystem::path& run_dir, const scene::Scene& scene,
                             const FolderReportOptions& options) {
  const nlohmann::json run = read_json(run_dir / "run.json");
  if (!run.is_object()) throw std::runtime_error(run_dir.string() + ": no readable run.json (is this a utexgen run folder?)");
  const auto report_dir = run_dir / "report";
  std::filesystem::create_directories(report_dir);
  scene::ImageStore images(scene::ImageStore::Options{512});

  RunSummary summary;
  summary.pipeline = run.value("pipeline", "");
  summary.scene = run.value("scene", "");
  summary.wall_seconds = run.value("wall_seconds", 0.0);
  summary.peak_rss_mib = run.value("peak_rss_mib", 0.0);
  const nlohmann::json global_nodes = run.value("global_nodes", nlohmann::json::array());
  for (const auto& n : global_nodes)
    summary.global_node_seconds[n.value("node", "")] += n.value("seconds", 0.0);
  for (const auto& v : scene.views) summary.camera_centres.push_back(v.camera.center());
  summary.evaluation = read_json(run_dir / "eval" / "eval.json");
  if (summary.evaluation.is_object() && summary.evaluation.contains("summary"))
    summary.evaluation = summary.evaluation["summary"];

  std::map<std::string, nlohmann::json> tile_records;
  const nlohmann::json tiles = run.value("tiles", nlohmann::json::array());
  for (const auto& t : tiles) tile_records[t.value("tile", "")] = t;

  for (const auto& tile : scene.tiles) {
    TileSummary t;
    t.id = tile.id;
    t.box = tile.box;
    const auto record = tile_records.find(tile.id);
    if (record == tile_records.end()) continue;  // not part of this run (--tiles)
    const std::string status = record->second.value("status", "");
    t.status = status == "Done" || status == "done" ? "done" : status;
    if (record->second.contains("error"))
      t.error = record->second.value("failed_node", "") + ": " + record->second.value("error", "");
    const nlohmann::json node_runs = record->second.value("nodes", nlohmann::json::array());
    for (const auto& n : node_runs) {
      const std::string node = n.value("node", "");
      t.node_seconds[node] = n.value("seconds", 0.0);
      const nlohmann::json stats = n.value("stats", nlohmann::json::object());
      for (const auto& [key, value] : stats.items())
        if (value.is_number()) t.numbers[node + "." + key] = value.get<double>();
    }

    const auto obj = tile_obj(run_dir, tile.id);
    if (std::filesystem::exists(obj)) {
      const eval::TexturedMesh m = eval::load_textured_obj(obj, images, scene.origin);
      scene::Box3 region = m.mesh.bounds();
      if (!tile.box.empty()) region = tile.box;
      {
        Canvas canvas(region, options.picture_size);
        rasterize_top_down(m.mesh, textured_shader(m), canvas.view, canvas.image, canvas.zbuffer);
        t.textured = "tile_" + tile.id + "_textured.png";
        save_png(canvas.image, report_dir / t.textured);
      }
      const nlohmann::json faces = read_json(run_dir / "tiles" / tile.id / (tile.id + ".faces.json"));
      if (faces.is_object()) {
        std::vector<std::int64_t> label_of_view;  // sidecar view index -> scene view index, for stable colours
        const nlohmann::json view_names = faces.value("views", nlohmann::json::array());
        for (const auto& name : view_names) {
          const auto index = scene.find_view(name.get<std::string>());
          label_of_view.push_back(index ? static_cast<std::int64_t>(*index) : 100000 + label_of_view.size());
        }
        const auto face_view = faces.value("face_view", std::vector<std::int64_t>());
        std::vector<std::uint8_t> filled(face_view.size(), 0);
        for (const std::size_t k : faces.value("filled_faces", std::vector<std::size_t>()))
          if (k < filled.size()) filled[k] = 1;
        Canvas canvas(region, options.picture_size);
        FaceShader shade = [&](std::size_t f, float, float) -> Eigen::Vector3f {
          const std::size_t obj_face = f < m.source_face.size() ? m.source_face[f] : f;
          if (obj_face < filled.size() && filled[obj_face]) return {1.0f, 1.0f, 1.0f};
          const std::int64_t v = obj_face < face_view.size() ? face_view[obj_face] : -1;
          return label_colour(v >= 0 && v < static_cast<std::int64_t>(label_of_view.size()) ? label_of_view[v] : -1);
        };
        rasterize_top_down(m.mesh, shade, canvas.view, canvas.image, canvas.zbuffer);
        t.patch_map = "tile_" + tile.id + "_patches.png";
        save_png(canvas.image, report_dir / t.patch_map);

        const auto adjustment = faces.value("face_adjustment", std::vector<int>());
        if (adjustment.size() == 3 * face_view.size() && !adjustment.empty()) {
          Canvas adjust_canvas(region, options.picture_size);
          // Grey is no change; each channel brighter or darker as the photo was raised or lowered
          // there (offsets and log gains alike, saturating), so a tint is a white-balance change.
          FaceShader shade_adjustment = [&](std::size_t f, float, float) -> Eigen::Vector3f {
            const std::size_t obj_face = f < m.source_face.size() ? m.source_face[f] : f;
            if (obj_face >= face_view.size() || face_view[obj_face] < 0) return {1.0f, 0.0f, 1.0f};
            Eigen::Vector3f c;
            for (int k = 0; k < 3; ++k) c[k] = 0.5f + 0.5f * std::tanh(4.0f * 0.001f * adjustment[3 * obj_face + k]);
            return c;
          };
          rasterize_top_down(m.mesh, shade_adjustment, adjust_canvas.view, adjust_canvas.image, adjust_canvas.zbuffer);
          t.adjustment_map = "tile_" + tile.id + "_adjustment.png";
          save_png(adjust_canvas.image, report_dir / t.adjustment_map);
        }
      }
    }
    summary.tiles.push_back(std::move(t));
  }

  const std::vector<Border> borders = tile_borders(scene.tiles);
  if (!borders.empty()) {
    std::vector<Canvas> after, before;
    for (const auto& b : borders) after.emplace_back(b.region, options.picture_size);
    draw_borders(run_dir, scene, borders, after, images);
    const bool with_baseline = !options.baseline.empty() && std::filesystem::exists(options.baseline / "tiles");
    if (with_baseline) {
      for (const auto& b : borders) before.emplace_back(b.region, options.picture_size);
      draw_borders(options.baseline, scene, borders, before, images);
      summary.before_label = options.baseline_label;
    }
    for (std::size_t i = 0; i < borders.size(); ++i) {
      BorderView view;
      view.title = borders[i].title;
      view.after = "after_" + borders[i].file;
      save_png(after[i].image, report_dir / view.after);
      if (with_baseline) {
        view.before = "before_" + borders[i].file;
        save_png(before[i].image, report_dir / view.before);
      }
      summary.borders.push_back(view);
    }
  }
  write_html_report(summary, report_dir);
}

}  // namespace utx::report
