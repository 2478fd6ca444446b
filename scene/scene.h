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
#include "scene/tile_cells.h"

namespace utx::scene {

struct View {
  std::string name;                  // image file name as the camera model calls it, e.g. "img_0001.png"
  std::filesystem::path image_path;  // absolute or relative to the working directory
  Camera camera;
};

struct Tile {
  std::string id;                    // e.g. "0_0"
  std::filesystem::path mesh_path;
  Box3 box;                          // in the scene's local frame (tiles.json's box minus Scene::origin)
  std::vector<std::string> cameras;  // view names assigned to this tile; empty = all
  // The part of the surface the tile delivers (scene/tile_cells.h), in the local frame like `box`;
  // tiles.json's, or derived from the boxes. Unbounded (the default): the whole mesh.
  TileCell cell;
  TileOverlap overlap = TileOverlap::Independent;  // tiles.json's "overlap"
};

// Everything in a loaded scene (camera poses, tile boxes, the meshes load_tile_mesh returns) is in
// its local frame: the user's coordinates minus `origin` (scene/local_origin.h). Outputs in the
// user's frame add `origin` back, in double.
struct Scene {
  std::filesystem::path root;        // folder of scene.json
  std::vector<View> views;
  std::vector<Tile> tiles;
  std::optional<Georeference> georeference;  // scene.json's, of the user's frame; absent: not placed on the Earth
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // of the local frame, in the user's frame

  // The tile's mesh in the local frame (read in double, then moved by -origin). Throws MeshError.
  TriangleMesh load_tile_mesh(const Tile& tile, MeshReport* report = nullptr) const;

  std::optional<std::size_t> find_view(const std::string& name) const;
  Box3 bounds() const;               // union of tile boxes
  // Indices of the views assigned to a tile (all views when its list is empty).
  std::vector<std::size_t> tile_views(const Tile& tile) const;
};

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // message names file, line or item, and the problem
};

struct SceneSourceOptions;

// `path` is a scene.json or a folder holding one, or any other source `describe_scene_source`
// takes (scene/scene_source.h: COLMAP, .cam, .nvm, Bundler .out, OpenDroneMap project). Checks that
// every image exists and has the size of its camera; throws SceneError listing every problem
// found. Chooses the local origin from the tile boxes (the camera centres when there are no tiles)
// and moves cameras and boxes into it.
Scene load_scene(const std::filesystem::path& path);
Scene load_scene(const std::filesystem::path& path, const SceneSourceOptions& options);

}  // namespace utx::scene
