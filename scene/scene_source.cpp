#include "scene/scene_source.h"

#include <algorithm>

#include "scene/camera_exports.h"
#include "scene/colmap.h"
#include "scene/odm_project.h"
#include "scene/texrecon_cam.h"

namespace utx::scene {
namespace {

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

SceneDescription describe_scene_source(const std::filesystem::path& path, const SceneSourceOptions& options) {
  std::error_code ec;
  // Anything but a folder is a file here, a FIFO or a device included: scene.json's reader names
  // what it is instead of its being taken for a folder of cameras.
  const auto entry_exists = [&](const std::filesystem::path& p) {
    return std::filesystem::symlink_status(p, ec).type() != std::filesystem::file_type::not_found &&
           std::filesystem::symlink_status(p, ec).type() != std::filesystem::file_type::none;
  };
  const bool is_file = entry_exists(path) && !std::filesystem::is_directory(path, ec);
  const std::string ext = lowercase_extension(path);
  SceneDescription d;
  if (is_file && ext == ".nvm") {
    d.camera_format = CameraFormat::Nvm;
    d.cameras = path;
  } else if (is_file && ext == ".out") {
    d.camera_format = CameraFormat::Bundler;
    d.cameras = path;
  } else if (is_file || entry_exists(path / "scene.json")) {
    d = read_scene_json(is_file ? path : path / "scene.json");
  } else if (is_odm_project(path)) {
    d.camera_format = CameraFormat::Odm;
    d.cameras = path;
    if (const std::filesystem::path mesh = odm_mesh_file(path); !mesh.empty()) d.whole_mesh = mesh;
  } else if (is_colmap_model_dir(path)) {
    d.camera_format = CameraFormat::Colmap;
    d.cameras = path;
    // A COLMAP project usually keeps the model in sparse/0 or a sibling of images/.
    d.images = path.parent_path() / "images";
  } else if (std::filesystem::is_directory(path, ec)) {
    d.camera_format = CameraFormat::Cam;
    d.cameras = path;
  } else {
    throw SceneError("scene '" + path.string() + "': " +
                     (std::filesystem::exists(path, ec) ? "neither a scene.json, a .nvm or Bundler .out file, nor a folder"
                                                        : "does not exist"));
  }
  if (!options.images.empty()) d.images = options.images;
  if (!options.bundler_list.empty()) {
    if (d.camera_format != CameraFormat::Bundler)
      throw SceneError("scene '" + path.string() + "': a Bundler image list was given, but the scene's cameras are " +
                       to_string(d.camera_format));
    d.bundler_list = options.bundler_list;
  }
  if (d.camera_format == CameraFormat::Bundler && d.bundler_list.empty()) d.bundler_list = find_bundler_list(d.cameras);
  if (d.camera_format == CameraFormat::Odm && !d.georeference) {
    std::vector<std::string> problems;
    const std::optional<OdmGeoreference> g = read_odm_georeference(d.cameras, problems);
    if (!problems.empty()) throw SceneError("scene '" + path.string() + "': " + problems.front());
    if (g) {
      d.georeference = g->origin;
      d.notes.push_back(g->note);
    }
  }
  return d;
}

std::vector<View> read_views(const SceneDescription& d, std::vector<std::string>& problems) {
  switch (d.camera_format) {
    case CameraFormat::Colmap: return read_colmap_model(d.cameras, d.images, problems);
    case CameraFormat::Cam: {
      std::vector<View> views = read_cam_folder(d.cameras, problems);
      if (!d.images.empty())
        for (View& v : views) v.image_path = d.images / v.name;
      return views;
    }
    case CameraFormat::Nvm: return read_nvm_model(d.cameras, d.images, problems);
    case CameraFormat::Bundler:
      return read_bundler_model(d.cameras, d.bundler_list.empty() ? find_bundler_list(d.cameras) : d.bundler_list, d.images, problems);
    case CameraFormat::Odm: {
      const std::filesystem::path nvm = odm_camera_file(d.cameras);
      if (nvm.empty()) {
        problems.push_back(d.cameras.string() + ": OpenDroneMap project without cameras (neither opensfm/undistorted/"
                           "reconstruction.nvm nor opensfm/reconstruction.nvm)");
        return {};
      }
      return read_nvm_model(nvm, d.images, problems);
    }
  }
  return {};
}

}  // namespace utx::scene
