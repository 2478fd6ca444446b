#pragma once
// COLMAP sparse models (cameras + images; points3D are not needed), text or binary.
// COLMAP's poses are world-to-camera, quaternion order qw qx qy qz.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace utx::scene {

// Reads cameras.txt + images.txt, or cameras.bin + images.bin (text preferred when both exist).
// Views are sorted by image name; image_path = images_dir / name. Throws SceneError listing every
// malformed line, unknown camera id, unsupported model and bad focal length.
std::vector<View> read_colmap_model(const std::filesystem::path& model_dir, const std::filesystem::path& images_dir);

// Same, but appends problems to `problems` instead of throwing, and returns the views that could
// be read (load_scene reports these together with its own checks).
std::vector<View> read_colmap_model(const std::filesystem::path& model_dir, const std::filesystem::path& images_dir,
                                    std::vector<std::string>& problems);

enum class ColmapEncoding { Text, Binary };

// The same on the two files' contents, already open (tests, fuzzing); the names stand for the
// files in messages.
std::vector<View> read_colmap_streams(ColmapEncoding encoding, std::istream& cameras, const std::string& cameras_name,
                                      std::istream& images, const std::string& images_name,
                                      const std::filesystem::path& images_dir, std::vector<std::string>& problems);

bool is_colmap_model_dir(const std::filesystem::path& dir);

// One camera per distinct set of intrinsics, image ids 1..N in the order given. images.txt has
// an empty POINTS2D line per image. Files are written atomically.
void write_colmap_text(const std::vector<View>& views, const std::filesystem::path& dir);
void write_colmap_binary(const std::vector<View>& views, const std::filesystem::path& dir);

// COLMAP's model ids and parameter counts.
int colmap_model_id(CameraModel model);
std::size_t colmap_param_count(CameraModel model);

}  // namespace utx::scene
