// `utexgen tile` (cut a mesh into overlapping grid tiles, assign cameras) and `utexgen info`
// (what a scene holds and what is wrong with it). docs/scene-format.md describes the files.

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "apps/utexgen/option_checks.h"
#include "apps/utexgen/grid_arg.h"
#include "scene/local_origin.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "scene/scene_cut.h"
#include "scene/scene_json.h"
#include "scene/scene_source.h"
#include "scene/tile_box_reach.h"
#include "scene/tiles_json.h"
#include "scene/tiling.h"

namespace utx::app {
namespace {

namespace fs = std::filesystem;

struct TileArgs {
  std::string mesh, grid, scene, images, bundler_list, out;
  double overlap = 0.01;
  double max_gsd_ratio = 3.0;
  std::vector<double> georeference;  // lat, lon, height; empty: the --scene's own, if any
};

// Problems with the flags themselves; the rest is scene::cut_scene's to find.
std::optional<std::string> tile_args_problem(const TileArgs& args, scene::CutOptions& options) {
  options.grid.overlap = args.overlap;
  if (!parse_grid(args.grid, options.grid.nx, options.grid.ny)) return "--grid must look like 4x3, got '" + args.grid + "'";
  if (!(args.max_gsd_ratio >= 1)) return "--max-gsd-ratio must be at least 1";
  options.assign.max_gsd_ratio = args.max_gsd_ratio;
  if (!args.georeference.empty()) {
    const double lat = args.georeference[0], lon = args.georeference[1], height = args.georeference[2];
    if (!(lat >= -90 && lat <= 90) || !(lon >= -180 && lon <= 180) || !(height >= -1e5 && height <= 1e5))
      return "--georeference needs latitude in [-90, 90], longitude in [-180, 180] and height in [-100000, 100000] "
             "metres";
    if (args.scene.empty()) return "--georeference goes into scene.json, which only --scene makes";
    options.georeference = scene::Georeference{lat, lon, height};
  }
  if (args.mesh.empty() && args.scene.empty())
    return "--mesh is required (only an OpenDroneMap project as --scene brings its own mesh)";
  options.mesh = args.mesh;
  options.cameras = args.scene;
  options.source = {args.images, args.bundler_list};
  options.out = args.out;
  return std::nullopt;
}

int run_tile(const TileArgs& args) {
  scene::CutOptions options;
  if (const auto problem = tile_args_problem(args, options)) {
    std::cerr << "tile: " << *problem << '\n';
    return 2;
  }
  scene::CutResult result;
  try {
    result = scene::cut_scene(options);
  } catch (const scene::SceneError& e) {
    std::cerr << "tile: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tile: " << e.what() << '\n';
    return 1;
  }
  for (const std::string& note : result.source_notes) std::cout << "tile: note: " << note << '\n';
  for (const std::string& w : result.mesh_warnings) std::cerr << "tile: warning: " << result.mesh.string() << ": " << w << '\n';
  for (const std::string& id : result.empty_cells) std::cerr << "tile: note: cell " << id << " holds no faces and is skipped\n";
  for (const scene::CutTile& tile : result.tiles) {
    std::cout << "tile " << tile.id << ": " << tile.faces << " faces";
    if (tile.cameras && tile.cameras->views.empty()) std::cout << ", WARNING: no camera sees it (listed with all cameras)";
    else if (tile.cameras)
      std::cout << ", " << tile.cameras->views.size() << " cameras (best GSD " << std::to_string(tile.cameras->best_gsd) << " m/px)";
    std::cout << '\n';
  }
  std::cout << "tile: wrote " << result.tiles.size() << " tiles to " << args.out << '\n';
  return 0;
}

// `b` moved by `origin`: boxes are shown in the user's frame.
std::string format_box(const scene::Box3& local, const Eigen::Vector3d& origin) {
  scene::Box3 b = local;
  b.min += origin;
  b.max += origin;
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "[" << b.min.x() << ", " << b.min.y() << ", " << b.min.z() << "] - [" << b.max.x()
    << ", " << b.max.y() << ", " << b.max.z() << "]";
  return s.str();
}

int run_info(const std::string& scene_path, bool skip_meshes) {
  scene::Scene s;
  try {
    s = scene::load_scene(scene_path);
  } catch (const std::exception& e) {
    std::cerr << "info: " << e.what() << '\n';
    return 2;
  }
  std::cout << "scene: " << fs::absolute(s.root).lexically_normal().string() << '\n';
  std::cout << "views: " << s.views.size() << '\n';
  std::map<std::string, int> sizes, models;
  for (const scene::View& v : s.views) {
    ++sizes[std::to_string(v.camera.width()) + "x" + std::to_string(v.camera.height())];
    ++models[scene::to_string(v.camera.intrinsics().model)];
  }
  for (const auto& [size, n] : sizes) std::cout << "  image size " << size << ": " << n << '\n';
  for (const auto& [model, n] : models) std::cout << "  camera model " << model << ": " << n << '\n';
  if (!s.origin.isZero(0))
    std::cout << "local origin: " << std::fixed << std::setprecision(3) << s.origin.x() << ", " << s.origin.y() << ", "
              << s.origin.z() << std::defaultfloat << " (meshes are computed relative to it)\n";
  std::cout << "tiles: " << s.tiles.size() << '\n';
  int problems = 0;
  std::size_t total_faces = 0;
  for (const scene::Tile& t : s.tiles) {
    std::cout << "  " << t.id << ": " << (t.cameras.empty() ? std::string("all") : std::to_string(t.cameras.size()))
              << " cameras, box " << format_box(t.box, s.origin);
    if (!skip_meshes) {
      try {
        scene::MeshReport report;
        const scene::TriangleMesh mesh = s.load_tile_mesh(t, &report);
        total_faces += mesh.num_faces();
        std::cout << ", " << mesh.num_faces() << " faces, " << mesh.num_vertices() << " vertices";
        for (const std::string& w : report.warnings()) std::cout << "\n    warning: " << w;
        const scene::TileBoxReach reach = scene::tile_box_reach(t.box, mesh.bounds());
        if (reach.outside()) {
          std::cout << "\n    problem: mesh extends beyond the tile box (" << format_box(mesh.bounds(), s.origin)
                    << ") by " << reach.beyond;
          if (reach.too_far()) std::cout << ", more than the " << reach.allowed << " `run` allows: run refuses this tile";
          ++problems;
        }
      } catch (const std::exception& e) {
        std::cout << "\n    problem: " << e.what();
        ++problems;
      }
    }
    std::cout << '\n';
  }
  if (!skip_meshes && !s.tiles.empty()) std::cout << "faces: " << total_faces << '\n';
  if (!s.tiles.empty()) std::cout << "bounding box: " << format_box(s.bounds(), s.origin) << '\n';
  std::cout << "problems: " << problems << '\n';
  return problems ? 2 : 0;
}

}  // namespace

void add_scene_commands(CLI::App& app, CommandStatus& status) {
  auto tile = std::make_shared<TileArgs>();
  CLI::App* cmd = app.add_subcommand("tile", "Cut one mesh into a grid of overlapping tiles and assign cameras to each");
  cmd->add_option("--mesh", tile->mesh, "the mesh to cut (PLY or OBJ; default: an OpenDroneMap --scene's own)");
  cmd->add_option("--grid", tile->grid, "tiles in x and y, e.g. 4x3")->required();
  cmd->add_option("--overlap", tile->overlap, "overlap as a fraction of the tile size")->check(real_number(0, 0.5))->capture_default_str();
  cmd->add_option("--scene", tile->scene,
                  "scene.json, its folder, a COLMAP model folder, a .cam folder, a .nvm or Bundler .out file, or an "
                  "OpenDroneMap project folder");
  cmd->add_option("--images", tile->images,
                  "photo folder (default: <COLMAP model>/../images; beside the .nvm file or the Bundler list)");
  cmd->add_option("--bundler-list", tile->bundler_list,
                  "a Bundler .out's image list (default: <name>.list.txt or list.txt beside it)");
  cmd->add_option("--max-gsd-ratio", tile->max_gsd_ratio,
                  "drop cameras whose ground sampling distance at a tile exceeds this multiple of the best one")
      ->check(real_number(1, 1e6))
      ->capture_default_str();
  cmd->add_option("--georeference", tile->georeference,
                  "LAT,LON,HEIGHT: origin of the mesh's east-north-up frame on WGS84 (degrees, metres), written to "
                  "scene.json (default: the --scene's own)")
      ->expected(3)
      ->delimiter(',');
  cmd->add_option("--out", tile->out, "output folder (tiles/, tiles.json, scene.json)")->required();
  cmd->callback([tile, &status] { status.exit_code = run_tile(*tile); });

  auto scene_path = std::make_shared<std::string>();
  auto skip_meshes = std::make_shared<bool>(false);
  CLI::App* info = app.add_subcommand("info", "Summarise a scene: views, camera models, tiles, problems");
  info->add_option("--scene", *scene_path,
                   "scene.json or its folder, a COLMAP model or .cam folder, a .nvm or Bundler .out file, or an "
                   "OpenDroneMap project folder")
      ->required();
  info->add_flag("--no-meshes", *skip_meshes, "do not load the tile meshes (faster)");
  info->callback([scene_path, skip_meshes, &status] { status.exit_code = run_info(*scene_path, *skip_meshes); });
}

}  // namespace utx::app
