#pragma once
// The native scene description, scene.json:
//   {"cameras": {"format": "colmap", "path": "colmap"}, "images": "images", "tiles": "tiles.json",
//    "georeference": {"lat": 50.82, "lon": -0.14, "height": 12.0}}
// "format" is "colmap" (text or binary model folder), "cam" (MVS-Texturing folder of images and
// .cam files), "nvm" (a VisualSFM .nvm file), "bundler" (a bundle.out; "list" names its image list,
// by default <stem>.list.txt or list.txt beside it) or "odm" (an OpenDroneMap project folder).
// "images" is required for "colmap" only. "tiles" is optional. Paths are relative to the file.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/georeference.h"

namespace utx::scene {

enum class CameraFormat { Colmap, Cam, Nvm, Bundler, Odm };

const char* to_string(CameraFormat format);  // scene.json's name: "colmap", "cam", "nvm", "bundler", "odm"

struct SceneDescription {
  CameraFormat camera_format = CameraFormat::Colmap;
  std::filesystem::path cameras;               // resolved against the file's folder
  std::filesystem::path images;                // resolved; empty for "cam" without "images"
  std::optional<std::filesystem::path> tiles;  // resolved
  std::optional<Georeference> georeference;    // origin of the local ENU frame, when given
  std::filesystem::path bundler_list;          // "bundler" only; empty: found beside the bundle file
  // A mesh to texture as one tile when there is no tiles file (an OpenDroneMap project given
  // directly); never written to scene.json.
  std::optional<std::filesystem::path> whole_mesh;
  std::vector<std::string> notes;  // for the user (how a georeference was derived); never written
};

// A scene.json holds a few lines. The limit is the pipeline files' (graph/json_limits.h): it only
// keeps a wrong path (a mesh, a photo archive) from being read whole.
inline constexpr std::uintmax_t kSceneJsonMaxBytes = 16u << 20;

// Throws SceneError naming the file and the key, or what the file is when it is not a regular file
// of at most kSceneJsonMaxBytes.
SceneDescription read_scene_json(const std::filesystem::path& file);
// The same on the file's content (tests, fuzzing); `file` names it and locates relative paths.
SceneDescription parse_scene_json(std::string_view text, const std::filesystem::path& file);
// Paths are written relative to the file's folder when possible. Atomic.
void write_scene_json(const SceneDescription& description, const std::filesystem::path& file);

// A path as it should appear in a JSON file living in `folder`: relative when it lies below or
// beside it, otherwise absolute.
std::string path_for_json(const std::filesystem::path& path, const std::filesystem::path& folder);

}  // namespace utx::scene
