#include "scene/tiles_json.h"

#include <cctype>
#include <set>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/input_file.h"
#include "scene/scene_json.h"
#include "scene/tile_id.h"

namespace utx::scene {
namespace {

bool read_point(const nlohmann::json& j, Eigen::Vector3d& out) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return false;
    out[k] = j[k].get<double>();
  }
  return out.allFinite();
}

}  // namespace

std::vector<Tile> read_tiles_json(const std::filesystem::path& file, std::vector<std::string>& problems) {
  std::string text;
  if (const std::string problem = core::read_input_file(file, kTilesJsonMaxBytes, text); !problem.empty()) {
    problems.push_back(file.string() + ": the tiles file " + problem);
    return {};
  }
  return parse_tiles_json(text, file, problems);
}

std::vector<Tile> parse_tiles_json(std::string_view text, const std::filesystem::path& file,
                                   std::vector<std::string>& problems) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number too large for a double
    problems.push_back(file.string() + ": invalid JSON (" + e.what() + ")");
    return {};
  }
  if (!json.is_object() || !json.contains("tiles") || !json["tiles"].is_array()) {
    problems.push_back(file.string() + ": expected {\"tiles\": [...]}");
    return {};
  }
  const std::filesystem::path folder = file.parent_path();
  std::vector<Tile> tiles;
  std::set<std::string> ids;
  const auto& list = json["tiles"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& t = list[i];
    std::string where = file.string() + ": tiles[" + std::to_string(i) + "]";
    if (!t.is_object()) {
      problems.push_back(where + " is not an object");
      continue;
    }
    Tile tile;
    bool ok = true;
    if (!t.contains("id") || !t["id"].is_string() || t["id"].get<std::string>().empty()) {
      problems.push_back(where + ": \"id\" must be a non-empty string");
      ok = false;
    } else {
      tile.id = t["id"].get<std::string>();
      where += " (tile '" + tile.id + "')";
      std::string lower = tile.id;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (const std::string bad = tile_id_problem(tile.id); !bad.empty()) {
        problems.push_back(where + ": id " + bad);
        ok = false;
      } else if (!ids.insert(lower).second) {
        // Compared ignoring case: on a case-insensitive file system both would share one folder.
        problems.push_back(where + ": id appears twice");
        ok = false;
      }
    }
    if (!t.contains("mesh") || !t["mesh"].is_string()) {
      problems.push_back(where + ": \"mesh\" must be a path string");
      ok = false;
    } else {
      tile.mesh_path = folder / t["mesh"].get<std::string>();
    }
    if (!t.contains("box") || !t["box"].is_object() || !t["box"].contains("min") || !t["box"].contains("max") ||
        !read_point(t["box"]["min"], tile.box.min) || !read_point(t["box"]["max"], tile.box.max)) {
      problems.push_back(where + ": \"box\" must be {\"min\": [x, y, z], \"max\": [x, y, z]} with finite numbers");
      ok = false;
    } else if ((tile.box.min.array() > tile.box.max.array()).any()) {
      problems.push_back(where + ": box min exceeds max");
      ok = false;
    }
    if (t.contains("cameras")) {
      if (!t["cameras"].is_array()) {
        problems.push_back(where + ": \"cameras\" must be a list of image names");
        ok = false;
      } else {
        for (const auto& c : t["cameras"]) {
          if (!c.is_string()) {
            problems.push_back(where + ": \"cameras\" entries must be strings");
            ok = false;
            break;
          }
          tile.cameras.push_back(c.get<std::string>());
        }
      }
    }
    if (ok) tiles.push_back(std::move(tile));
  }
  return tiles;
}

std::vector<Tile> read_tiles_json(const std::filesystem::path& file) {
  std::vector<std::string> problems;
  std::vector<Tile> tiles = read_tiles_json(file, problems);
  if (!problems.empty()) {
    std::string message = "tiles file '" + file.string() + "' is invalid:";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  return tiles;
}

void write_tiles_json(const std::vector<Tile>& tiles, const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path();
  nlohmann::json list = nlohmann::json::array();
  for (const Tile& t : tiles) {
    nlohmann::json j;
    j["id"] = t.id;
    j["mesh"] = path_for_json(t.mesh_path, folder);
    j["box"] = {{"min", {t.box.min.x(), t.box.min.y(), t.box.min.z()}}, {"max", {t.box.max.x(), t.box.max.y(), t.box.max.z()}}};
    if (!t.cameras.empty()) j["cameras"] = t.cameras;
    list.push_back(std::move(j));
  }
  const std::string text = nlohmann::json{{"tiles", list}}.dump(2) + "\n";
  if (!folder.empty()) std::filesystem::create_directories(folder);
  core::write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace utx::scene
