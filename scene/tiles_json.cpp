#include "scene/tiles_json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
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

// A cell corner: [x, y], either null for a side the cell does not bound.
bool read_cell_corner(const nlohmann::json& j, double unbounded, double& x, double& y) {
  if (!j.is_array() || j.size() != 2) return false;
  double* out[2] = {&x, &y};
  for (int k = 0; k < 2; ++k) {
    if (j[k].is_null()) {
      *out[k] = unbounded;
    } else {
      if (!j[k].is_number()) return false;
      *out[k] = j[k].get<double>();
      if (!std::isfinite(*out[k])) return false;
    }
  }
  return true;
}

nlohmann::json cell_corner(double x, double y) {
  auto side = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return nlohmann::json::array({side(x), side(y)});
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
  TileOverlap overlap = TileOverlap::Independent;
  if (json.contains("overlap")) {
    const nlohmann::json& o = json["overlap"];
    if (o == "copied") overlap = TileOverlap::Copied;
    else if (o != "independent") problems.push_back(file.string() + ": \"overlap\" must be \"copied\" or \"independent\"");
  }
  std::vector<Tile> tiles;
  std::size_t with_cell = 0;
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
    if (t.contains("cell")) {
      const nlohmann::json& c = t["cell"];
      if (!c.is_object() || !c.contains("min") || !c.contains("max") ||
          !read_cell_corner(c["min"], -TileCell::kUnbounded, tile.cell.min_x, tile.cell.min_y) ||
          !read_cell_corner(c["max"], TileCell::kUnbounded, tile.cell.max_x, tile.cell.max_y)) {
        problems.push_back(where + ": \"cell\" must be {\"min\": [x, y], \"max\": [x, y]} with finite numbers or null "
                           "(unbounded)");
        ok = false;
      }
      ++with_cell;
    }
    tile.overlap = overlap;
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
  if (!problems.empty()) return tiles;
  if (with_cell != 0 && with_cell != tiles.size()) {
    problems.push_back(file.string() + ": " + std::to_string(with_cell) + " of " + std::to_string(tiles.size()) +
                       " tiles have a \"cell\"; give one to every tile or to none (then they come from the boxes)");
    return tiles;
  }
  std::vector<Box3> boxes;
  std::vector<std::string> names;
  for (const Tile& t : tiles) boxes.push_back(t.box), names.push_back(t.id);
  if (with_cell == 0) {
    const std::vector<TileCell> cells = cells_from_boxes(boxes);
    for (std::size_t i = 0; i < tiles.size(); ++i) tiles[i].cell = cells[i];
  }
  std::vector<TileCell> cells;
  for (const Tile& t : tiles) cells.push_back(t.cell);
  std::vector<std::string> cell_problems;
  check_cells(cells, boxes, names, cell_problems);
  for (const std::string& p : cell_problems)
    problems.push_back(file.string() + ": " + p + (with_cell == 0 ? " (cells derived from the boxes)" : ""));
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
  // Cells for every tile or for none (a reader derives them from the boxes).
  const bool write_cells = std::any_of(tiles.begin(), tiles.end(), [](const Tile& t) { return !t.cell.unbounded(); });
  for (const Tile& t : tiles) {
    nlohmann::json j;
    j["id"] = t.id;
    j["mesh"] = path_for_json(t.mesh_path, folder);
    j["box"] = {{"min", {t.box.min.x(), t.box.min.y(), t.box.min.z()}}, {"max", {t.box.max.x(), t.box.max.y(), t.box.max.z()}}};
    if (write_cells)
      j["cell"] = {{"min", cell_corner(t.cell.min_x, t.cell.min_y)}, {"max", cell_corner(t.cell.max_x, t.cell.max_y)}};
    if (!t.cameras.empty()) j["cameras"] = t.cameras;
    list.push_back(std::move(j));
  }
  nlohmann::json doc{{"tiles", list}};
  if (!tiles.empty() && tiles.front().overlap == TileOverlap::Copied) doc["overlap"] = "copied";
  const std::string text = doc.dump(2) + "\n";
  if (!folder.empty()) std::filesystem::create_directories(folder);
  core::write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace utx::scene
