#include "scene/scene_json.h"


#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/input_file.h"
#include "scene/scene.h"

namespace utx::scene {

std::string path_for_json(const std::filesystem::path& path, const std::filesystem::path& folder) {
  std::error_code ec;
  const std::filesystem::path absolute_path = std::filesystem::absolute(path, ec);
  const std::filesystem::path absolute_folder = std::filesystem::absolute(folder.empty() ? "." : folder, ec);
  const std::filesystem::path relative = absolute_path.lexically_normal().lexically_relative(absolute_folder.lexically_normal());
  if (!relative.empty() && *relative.begin() != "..") return relative.generic_string();
  return absolute_path.lexically_normal().generic_string();
}

const char* to_string(CameraFormat format) {
  switch (format) {
    case CameraFormat::Colmap: return "colmap";
    case CameraFormat::Cam: return "cam";
    case CameraFormat::Nvm: return "nvm";
    case CameraFormat::Bundler: return "bundler";
    case CameraFormat::Odm: return "odm";
  }
  return "?";
}

SceneDescription read_scene_json(const std::filesystem::path& file) {
  std::string text;
  if (const std::string problem = core::read_input_file(file, kSceneJsonMaxBytes, text); !problem.empty())
    throw SceneError("scene '" + file.string() + "': " + problem);
  return parse_scene_json(text, file);
}

SceneDescription parse_scene_json(std::string_view text, const std::filesystem::path& file) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number too large for a double
    throw SceneError("scene '" + file.string() + "': invalid JSON (" + e.what() + ")");
  }
  const std::filesystem::path folder = file.parent_path();
  std::vector<std::string> problems;
  auto fail = [&](const std::string& what) { problems.push_back(file.string() + ": " + what); };
  SceneDescription d;
  if (!json.is_object()) {
    throw SceneError("scene '" + file.string() + "': top level must be an object");
  }
  constexpr const char* kFormats = "\"colmap\", \"cam\", \"nvm\", \"bundler\" or \"odm\"";
  const auto cameras = json.find("cameras");
  if (cameras == json.end() || !cameras->is_object()) {
    fail(std::string("\"cameras\" must be an object {\"format\": ") + kFormats + ", \"path\": ...}");
  } else {
    const auto format = cameras->find("format");
    const auto path = cameras->find("path");
    bool known = false;
    if (format != cameras->end() && format->is_string())
      for (CameraFormat f : {CameraFormat::Colmap, CameraFormat::Cam, CameraFormat::Nvm, CameraFormat::Bundler, CameraFormat::Odm})
        if (*format == to_string(f)) {
          d.camera_format = f;
          known = true;
        }
    if (format == cameras->end() || !format->is_string()) fail(std::string("\"cameras.format\" must be ") + kFormats);
    else if (!known) fail("\"cameras.format\" is '" + format->get<std::string>() + "', expected " + kFormats);
    if (path == cameras->end() || !path->is_string()) fail("\"cameras.path\" must be a string");
    else d.cameras = folder / path->get<std::string>();
    const auto list = cameras->find("list");
    if (list != cameras->end()) {
      if (!list->is_string()) fail("\"cameras.list\" must be a string (the Bundler image list)");
      else if (d.camera_format != CameraFormat::Bundler) fail("\"cameras.list\" is only for \"format\": \"bundler\"");
      else d.bundler_list = folder / list->get<std::string>();
    }
  }
  const auto images = json.find("images");
  if (images != json.end()) {
    if (!images->is_string()) fail("\"images\" must be a string");
    else d.images = folder / images->get<std::string>();
  } else if (d.camera_format == CameraFormat::Colmap) {
    fail("\"images\" (the photo folder) is required with \"format\": \"colmap\"");
  }
  const auto tiles = json.find("tiles");
  if (tiles != json.end()) {
    if (!tiles->is_string()) fail("\"tiles\" must be a string");
    else d.tiles = folder / tiles->get<std::string>();
  }
  const auto georeference = json.find("georeference");
  if (georeference != json.end()) {
    Georeference g;
    bool complete = georeference->is_object();
    if (!complete) fail("\"georeference\" must be an object {\"lat\": degrees, \"lon\": degrees, \"height\": metres}");
    const auto number = [&](const char* key, const char* range, double lo, double hi, double& value) {
      if (!georeference->is_object()) return;
      const auto it = georeference->find(key);
      if (it == georeference->end() || !it->is_number()) {
        fail(std::string("\"georeference.") + key + "\" must be a number");
        complete = false;
      } else if (value = it->get<double>(); !(value >= lo && value <= hi)) {
        fail(std::string("\"georeference.") + key + "\" is " + it->dump() + ", outside " + range);
        complete = false;
      }
    };
    number("lat", "[-90, 90] degrees", -90, 90, g.lat);
    number("lon", "[-180, 180] degrees", -180, 180, g.lon);
    number("height", "[-100000, 100000] metres", -1e5, 1e5, g.height);
    if (complete) d.georeference = g;
  }
  if (!problems.empty()) {
    std::string message = "scene '" + file.string() + "' is invalid:";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  return d;
}

void write_scene_json(const SceneDescription& d, const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path();
  nlohmann::json json;
  json["cameras"] = {{"format", to_string(d.camera_format)}, {"path", path_for_json(d.cameras, folder)}};
  if (d.camera_format == CameraFormat::Bundler && !d.bundler_list.empty())
    json["cameras"]["list"] = path_for_json(d.bundler_list, folder);
  if (!d.images.empty()) json["images"] = path_for_json(d.images, folder);
  if (d.tiles) json["tiles"] = path_for_json(*d.tiles, folder);
  if (d.georeference)
    json["georeference"] = {{"lat", d.georeference->lat}, {"lon", d.georeference->lon}, {"height", d.georeference->height}};
  const std::string text = json.dump(2) + "\n";
  if (!folder.empty()) std::filesystem::create_directories(folder);
  core::write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace utx::scene
