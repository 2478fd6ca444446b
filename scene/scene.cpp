#include "scene/scene.h"

#include <map>

#include <tbb/parallel_for.h>

#include "core/input_file.h"
#include "scene/image_store.h"
#include "scene/local_origin.h"
#include "scene/scene_json.h"
#include "scene/scene_source.h"
#include "scene/tiles_json.h"

namespace utx::scene {

std::optional<std::size_t> Scene::find_view(const std::string& name) const {
  for (std::size_t i = 0; i < views.size(); ++i)
    if (views[i].name == name) return i;
  return std::nullopt;
}

Box3 Scene::bounds() const {
  Box3 box;
  for (const Tile& t : tiles) box.extend(t.box);
  return box;
}

TriangleMesh Scene::load_tile_mesh(const Tile& tile, MeshReport* report) const {
  return load_mesh(tile.mesh_path, origin, report);
}

std::vector<std::size_t> Scene::tile_views(const Tile& tile) const {
  std::vector<std::size_t> out;
  if (tile.cameras.empty()) {
    for (std::size_t i = 0; i < views.size(); ++i) out.push_back(i);
    return out;
  }
  for (const std::string& name : tile.cameras)
    if (auto i = find_view(name)) out.push_back(*i);
  return out;
}

namespace {

// A mesh without a tiles file (an OpenDroneMap project's) as one tile named after the file, its
// box the mesh's bounds in the user's frame.
Tile whole_mesh_tile(const std::filesystem::path& mesh_path, std::vector<std::string>& problems) {
  Tile tile;
  tile.id = mesh_path.stem().string();
  tile.mesh_path = mesh_path;
  try {
    TriangleMesh mesh = load_mesh(mesh_path);
    const Eigen::Vector3d origin = choose_local_origin(mesh.bounds());
    if (!origin.isZero(0)) mesh = load_mesh(mesh_path, origin);
    tile.box = mesh.bounds();
    tile.box.min += origin;
    tile.box.max += origin;
  } catch (const MeshError& e) {
    problems.push_back(e.what());
  }
  return tile;
}

// Opens every image header (in parallel: thousands of photos on a network disk) and checks its
// size against its camera. Problems are kept per view so their order does not depend on threads.
void check_images(const std::vector<View>& views, std::vector<std::string>& problems) {
  std::vector<std::string> per_view(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t i) {
    const View& v = views[i];
    try {
      const ImageInfo info = probe_image(v.image_path);
      if (info.width != v.camera.width() || info.height != v.camera.height()) {
        per_view[i] = "image '" + v.image_path.string() + "' is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                      " but its camera says " + std::to_string(v.camera.width()) + "x" + std::to_string(v.camera.height());
      }
    } catch (const ImageError& e) {
      per_view[i] = std::string(e.what()) + " (view '" + v.name + "')";
    }
  });
  for (std::string& p : per_view)
    if (!p.empty()) problems.push_back(std::move(p));
}

void check_tiles(const Scene& scene, const std::filesystem::path& tiles_file, std::vector<std::string>& problems) {
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < scene.views.size(); ++i) names.emplace(scene.views[i].name, i);
  for (const Tile& t : scene.tiles) {
    const std::string where = tiles_file.string() + " (tile '" + t.id + "')";
    if (const std::string problem = core::input_file_problem(t.mesh_path); !problem.empty())
      problems.push_back(where + ": mesh file '" + t.mesh_path.string() + "' " + problem);
    for (const std::string& c : t.cameras)
      if (!names.count(c)) problems.push_back(where + ": names unknown camera '" + c + "'");
  }
}

// x_cam = R x + t with x = x_local + origin: the local pose keeps R and takes t + R origin, in
// double before any coordinate becomes a float.
void move_to_local_frame(Scene& scene) {
  Box3 extent = scene.bounds();
  if (scene.tiles.empty())
    for (const View& v : scene.views) extent.extend(v.camera.center());
  scene.origin = choose_local_origin(extent);
  if (scene.origin.isZero(0)) return;
  for (View& v : scene.views) {
    const Camera& c = v.camera;
    v.camera = Camera(c.intrinsics(), c.rotation(), c.translation() + c.rotation() * scene.origin);
  }
  for (Tile& t : scene.tiles) {
    t.box.min -= scene.origin;
    t.box.max -= scene.origin;
    t.cell = t.cell.shifted(scene.origin.x(), scene.origin.y());
  }
}

}  // namespace

Scene load_scene(const std::filesystem::path& path) { return load_scene(path, SceneSourceOptions{}); }

Scene load_scene(const std::filesystem::path& path, const SceneSourceOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SceneError("scene '" + path.string() + "': does not exist");
  const SceneDescription d = describe_scene_source(path, options);
  const std::filesystem::path file =
      std::filesystem::is_directory(path, ec) && std::filesystem::is_regular_file(path / "scene.json", ec) ? path / "scene.json" : path;

  Scene scene;
  scene.root = std::filesystem::is_directory(path, ec) && file == path ? path : file.parent_path();
  scene.georeference = d.georeference;
  std::vector<std::string> problems;
  scene.views = read_views(d, problems);
  check_images(scene.views, problems);
  if (d.tiles) {
    scene.tiles = read_tiles_json(*d.tiles, problems);
    check_tiles(scene, *d.tiles, problems);
  } else if (d.whole_mesh) {
    scene.tiles.push_back(whole_mesh_tile(*d.whole_mesh, problems));
  }
  if (!problems.empty()) {
    std::string message = "scene '" + file.string() + "' has " + std::to_string(problems.size()) + " problem(s):";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  move_to_local_frame(scene);
  return scene;
}

}  // namespace utx::scene
