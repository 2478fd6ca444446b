#include "synth/scene_files.h"

#include "scene/colmap.h"
#include "scene/scene_json.h"
#include "scene/tiles_json.h"

namespace utx::synth {

namespace fs = std::filesystem;

void write_colmap(const std::vector<scene::View>& views, const fs::path& dir) {
  fs::create_directories(dir);
  scene::write_colmap_text(views, dir);
}

void write_scene_files(const fs::path& root, const std::vector<scene::View>& /*views*/, const std::vector<TileMesh>& tiles) {
  std::vector<scene::Tile> records;
  for (const TileMesh& t : tiles) {
    scene::Tile tile;
    tile.id = t.id;
    tile.mesh_path = root / "tiles" / ("tile_" + t.id + ".ply");
    tile.box = t.box;
    tile.cell = t.cell;  // jittered meshes: the overlap is independent, cut at the cell lines
    records.push_back(tile);
  }
  scene::write_tiles_json(records, root / "tiles.json");
  scene::SceneDescription description;
  description.camera_format = scene::CameraFormat::Colmap;
  description.cameras = root / "colmap";
  description.images = root / "images";
  description.tiles = root / "tiles.json";
  scene::write_scene_json(description, root / "scene.json");
}

}  // namespace utx::synth
