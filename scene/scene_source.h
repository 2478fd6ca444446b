#pragma once
// What `--scene PATH` names, as a scene description: a scene.json or the folder holding one, a
// COLMAP model folder, an MVS-Texturing .cam folder, a VisualSFM .nvm file, a Bundler .out file,
// or an OpenDroneMap project folder (cameras, mesh and georeference). docs/scene-format.md.

#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene/scene_json.h"

namespace utx::scene {

struct SceneSourceOptions {
  std::filesystem::path images;        // the photo folder, replacing the source's own
  std::filesystem::path bundler_list;  // a Bundler .out's image list, when not beside it
};

// Throws SceneError when the path is none of those (or a scene.json that does not parse). A COLMAP
// folder's photos default to <model>/../images; an ODM project's mesh becomes `whole_mesh`.
SceneDescription describe_scene_source(const std::filesystem::path& path, const SceneSourceOptions& options = {});

// The cameras of a description, whatever its format; appends every problem found.
std::vector<View> read_views(const SceneDescription& description, std::vector<std::string>& problems);

}  // namespace utx::scene
