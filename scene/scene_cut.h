#pragma once
// `utexgen tile` as a function: one mesh cut into a grid of overlapping tiles, each tile given the
// cameras that see it, written as tile meshes, tiles.json and (with cameras) scene.json. The
// options say everything; the result says what was made; the CLI only parses and prints.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/georeference.h"
#include "scene/scene_source.h"
#include "scene/tiling.h"

namespace utx::scene {

struct CutOptions {
  std::filesystem::path mesh;          // empty: the camera source's own mesh (an OpenDroneMap project)
  std::filesystem::path cameras;       // any source describe_scene_source reads; empty: tiles without cameras
  SceneSourceOptions source;           // its photo folder and Bundler list, when not the default
  std::optional<Georeference> georeference;  // replaces the source's own; needs `cameras`
  GridOptions grid;
  AssignOptions assign;
  std::filesystem::path out;           // receives tiles/, tiles.json and scene.json
};

struct CutTile {
  std::string id;
  std::size_t faces = 0;
  std::optional<CameraAssignment> cameras;  // with a camera source only
};

struct CutResult {
  std::vector<CutTile> tiles;
  std::vector<std::string> empty_cells;   // grid cells that hold no face: no tile
  std::vector<std::string> source_notes;  // what the camera source left to defaults
  std::vector<std::string> mesh_warnings;
  std::filesystem::path mesh;             // the mesh that was cut
  bool wrote_scene_json = false;
};

// Reads and checks everything before the first file is written: throws SceneError for bad input
// (the grid, the mesh, the cameras) before any write, and another std::exception when a write
// fails (core::FileWriteError, std::filesystem::filesystem_error). tiles.json and scene.json come last, so a cut that fails midway leaves no
// index pointing at missing meshes.
CutResult cut_scene(const CutOptions& options);

}  // namespace utx::scene
