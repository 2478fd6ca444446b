#include "eval/textured_mesh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "eval/run_record.h"

namespace utx::eval {

namespace fs = std::filesystem;

Eigen::Vector3f Texture::sample(const Eigen::Vector2f& uv) const {
  // ImageRegion::bilinear takes pixel coordinates with centres at +0.5, y down.
  return image.bilinear(static_cast<double>(uv.x()) * width(), (1.0 - static_cast<double>(uv.y())) * height());
}

namespace {

std::string where(const fs::path& file, std::size_t line) { return file.string() + ":" + std::to_string(line) + ": "; }

// OBJ indices are 1-based, negative ones count back from the end.
std::size_t resolve_index(long long index, std::size_t count, const fs::path& file, std::size_t line, const char* what) {
  const long long resolved = index > 0 ? index - 1 : static_cast<long long>(count) + index;
  if (index == 0 || resolved < 0 || resolved >= static_cast<long long>(count))
    throw ResultError(where(file, line) + what + " index " + std::to_string(index) + " out of range (" +
                      std::to_string(count) + " defined so far)");
  return static_cast<std::size_t>(resolved);
}

// newmtl name -> map_Kd path (relative to the MTL file).
std::map<std::string, fs::path> read_mtl(const fs::path& mtl) {
  std::ifstream in(mtl);
  if (!in) throw ResultError(mtl.string() + ": cannot open material library");
  std::map<std::string, fs::path> maps;
  std::string line, current;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "newmtl") {
      ss >> current;
      maps[current];
    } else if (key == "map_Kd") {
      // Options (-s, -o, ...) may precede the file name; the name is the last token.
      std::string token, last;
      while (ss >> token) last = token;
      if (!last.empty()) maps[current] = mtl.parent_path() / last;
    }
  }
  return maps;
}

}  // namespace

TexturedMesh load_textured_obj(const fs::path& obj, const scene::ImageStore& images, const Eigen::Vector3d& origin) {
  std::ifstream in(obj);
  if (!in) throw ResultError(obj.string() + ": cannot open");
  TexturedMesh result;
  result.obj_path = obj;
  std::vector<Eigen::Vector2f> uvs;
  std::map<std::string, fs::path> materials;
  std::map<fs::path, int> texture_of_path;
  int current_texture = -1;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "v") {
      Eigen::Vector3d p;
      if (!(ss >> p.x() >> p.y() >> p.z()) || !p.allFinite()) throw ResultError(where(obj, number) + "bad vertex");
      result.mesh.vertices.push_back((p - origin).cast<float>());
    } else if (key == "vt") {
      Eigen::Vector2f t;
      if (!(ss >> t.x() >> t.y()) || !t.allFinite()) throw ResultError(where(obj, number) + "bad texture coordinate");
      uvs.push_back(t);
    } else if (key == "mtllib") {
      std::string name;
      while (ss >> name) {
        for (auto& [k, v] : read_mtl(obj.parent_path() / name)) materials[k] = v;
      }
    } else if (key == "usemtl") {
      std::string name;
      ss >> name;
      current_texture = -1;
      auto it = materials.find(name);
      if (it != materials.end() && !it->second.empty()) {
        auto [slot, inserted] = texture_of_path.try_emplace(it->second, static_cast<int>(result.textures.size()));
        if (inserted) {
          if (!fs::exists(it->second))
            throw ResultError(where(obj, number) + "texture " + it->second.string() + " of material " + name + " not found");
          result.textures.push_back({it->second, images.read_rgb(it->second)});
        }
        current_texture = slot->second;
      }
    } else if (key == "f") {
      std::vector<std::size_t> corner_vertex;
      std::vector<long long> corner_uv;
      std::string token;
      while (ss >> token) {
        long long v = 0, t = 0;
        const std::size_t slash = token.find('/');
        try {
          v = std::stoll(token.substr(0, slash));
          if (slash != std::string::npos && slash + 1 < token.size() && token[slash + 1] != '/')
            t = std::stoll(token.substr(slash + 1));
        } catch (const std::exception&) {
          throw ResultError(where(obj, number) + "bad face corner '" + token + "'");
        }
        corner_vertex.push_back(resolve_index(v, result.mesh.vertices.size(), obj, number, "vertex"));
        corner_uv.push_back(t == 0 ? -1 : static_cast<long long>(resolve_index(t, uvs.size(), obj, number, "texture coordinate")));
      }
      if (corner_vertex.size() < 3) throw ResultError(where(obj, number) + "face with fewer than 3 corners");
      for (std::size_t k = 1; k + 1 < corner_vertex.size(); ++k) {
        const std::size_t c[3] = {0, k, k + 1};
        scene::Face face;
        std::array<Eigen::Vector2f, 3> face_uv;
        bool has_uv = true;
        for (int i = 0; i < 3; ++i) {
          face[i] = static_cast<std::uint32_t>(corner_vertex[c[i]]);
          has_uv = has_uv && corner_uv[c[i]] >= 0;
          face_uv[i] = corner_uv[c[i]] >= 0 ? uvs[static_cast<std::size_t>(corner_uv[c[i]])] : Eigen::Vector2f::Zero();
        }
        result.mesh.faces.push_back(face);
        result.face_uv.push_back(face_uv);
        result.face_texture.push_back(has_uv ? current_texture : -1);
        result.source_face.push_back(result.obj_faces);
      }
      ++result.obj_faces;
    }
  }
  if (result.mesh.faces.empty()) throw ResultError(obj.string() + ": no faces");
  return result;
}

std::vector<fs::path> find_obj_files(const fs::path& folder) {
  std::vector<fs::path> found;
  if (!fs::is_directory(folder)) throw ResultError(folder.string() + ": result folder not found");
  if (const auto record = read_run_record(folder)) {
    // Only what the run recorded: a leftover of a killed run or an old tile folder is not a result.
    for (const std::string& id : record->finished_tiles) {
      const fs::path obj = folder / "tiles" / id / (id + ".obj");
      if (!fs::is_regular_file(obj))
        throw ResultError(obj.string() + ": missing, but run.json records tile '" + id + "' as finished");
      found.push_back(obj);
    }
  } else {
    // Another tool's folder: its OBJ files, but none in a hidden folder or with a temporary name.
    for (auto it = fs::recursive_directory_iterator(folder); it != fs::recursive_directory_iterator(); ++it) {
      const std::string name = it->path().filename().string();
      if (it->is_directory() && !name.empty() && name[0] == '.') {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && it->path().extension() == ".obj" && !core::is_temporary_name(name))
        found.push_back(it->path());
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> tiles_without_result(const fs::path& folder, const std::vector<std::string>& scene_tiles) {
  const auto record = read_run_record(folder);
  if (!record) return {};
  const std::vector<std::string>& tiles = record->finished_tiles;
  std::vector<std::string> missing;
  for (const std::string& id : scene_tiles)
    if (std::find(tiles.begin(), tiles.end(), id) == tiles.end()) missing.push_back(id);
  return missing;
}

}  // namespace utx::eval
