#pragma once
// A scene: calibrated photos (views) and the tiles of the mesh, as read from scene.json.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/georeference.h"
#include "scene/mesh.h"

namespace utx::scene {

struct View {
  std::string name;                  // image file name as the camera model calls it, e.g. "img_0001.png"
  std::filesystem::path image_path;  // absolute or relative to the working directory
  Camera camera;
};

struct Tile {
  std::string id;                    // e.g. "0_0"
  std::filesystem::path mesh_path;
  Box3 box;
  std::vector<std::string> cameras;  // view names assigned to this tile; empty = all
};

struct Scene {
  std::filesystem::path root;        // folder of scene.json
  std::vector<View> views;
  std::vector<Tile> tiles;
  std::optional<Georeference> georeference;  // scene.json's; absent: the frame is not placed on the Earth

  std::optional<std::size_t> find_view(const std::string& name) const;
  Box3 bounds() const;               // union of tile boxes
  // Indices of the views assigned to a tile (all views when its list is empty).
  std::vector<std::size_t> tile_views(const Tile& tile) const;
};

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // message names file, line or item, and the problem
};

// `path` is a scene.json or a folder holding one. Checks that every image exists and has the size
// of its camera; throws SceneError listing every problem found.
Scene load_scene(const std::filesystem::path& path);

}  // namespace utx::scene
