// OBJ geometry reader: 'v' (with optional r g b) and 'f' lines; texture coordinates, normals,
// groups and materials are ignored. Our own rather than OpenMesh's for the same reasons as the PLY
// reader: faces at non-manifold edges must be kept, and errors must name the line.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_file.h"
#include "scene/srgb.h"
#include "scene/mesh_readers.h"

namespace utx::scene {
namespace {

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& what) {
  throw MeshError("mesh '" + name + "', line " + std::to_string(line) + ": " + what);
}

bool parse_double(const std::string& token, double& out) {
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

// How much of the file's end is looked at for bytes no text holds before the file is read.
constexpr std::size_t kObjTailBytes = 4096;

}  // namespace

// OBJ declares no counts to check the file's size against; what it has of PLY's check is that it is
// text: a file whose end is binary (an OBJ with zeros appended, or no OBJ at all) is refused before
// it is read line by line.
TriangleMesh read_obj(const std::filesystem::path& path, const Eigen::Vector3d& origin) {
  if (const std::string problem = core::input_file_problem(path); !problem.empty())
    throw MeshError("mesh '" + path.string() + "': " + problem);
  if (const auto at = core::binary_byte_near_end(path, kObjTailBytes)) {
    std::error_code ec;
    throw MeshError("mesh '" + path.string() + "': byte " + std::to_string(*at) + " of the file's " +
                    std::to_string(std::filesystem::file_size(path, ec)) + " is not text: an OBJ file is text");
  }
  std::ifstream in(path);
  if (!in) throw MeshError("mesh '" + path.string() + "': cannot open the file");
  return parse_obj(in, path.string(), origin);
}

TriangleMesh parse_obj(std::istream& in, const std::string& name, const Eigen::Vector3d& origin) {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3f> colours;
  std::vector<long long> polygon;
  std::string line, keyword, token;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    if (!(words >> keyword) || keyword[0] == '#') continue;
    if (keyword == "v") {
      std::vector<double> values;
      while (words >> token) {
        double v = 0;
        if (!parse_double(token, v)) fail(name, line_number, "vertex value '" + token + "' is not a number");
        values.push_back(v);
      }
      if (values.size() != 3 && values.size() != 4 && values.size() != 6)
        fail(name, line_number, "a vertex needs 3 coordinates (optionally w or r g b), found " + std::to_string(values.size()));
      const Eigen::Vector3d p(values[0], values[1], values[2]);
      if (!p.allFinite()) fail(name, line_number, "vertex " + std::to_string(mesh.vertices.size()) + " has a NaN or infinite coordinate");
      const Eigen::Vector3f pf = (p - origin).cast<float>();
      if (!pf.allFinite())
        fail(name, line_number, "vertex " + std::to_string(mesh.vertices.size()) +
                                    " has a coordinate that does not fit a float (even relative to the scene's local origin)");
      mesh.vertices.push_back(pf);
      if (values.size() == 6) {
        colours.emplace_back(srgb_to_linear(static_cast<float>(values[3])), srgb_to_linear(static_cast<float>(values[4])),
                             srgb_to_linear(static_cast<float>(values[5])));
      }
    } else if (keyword == "f") {
      polygon.clear();
      while (words >> token) {
        // v, v/vt, v//vn or v/vt/vn: only the vertex index matters here.
        const std::string index_text = token.substr(0, token.find('/'));
        char* end = nullptr;
        const long long index = std::strtoll(index_text.c_str(), &end, 10);
        if (index_text.empty() || end != index_text.c_str() + index_text.size() || index == 0)
          fail(name, line_number, "face index '" + token + "' is not a valid vertex reference");
        // Negative indices count back from the last vertex read so far.
        const long long resolved = index > 0 ? index - 1 : static_cast<long long>(mesh.vertices.size()) + index;
        if (resolved < 0 || resolved >= static_cast<long long>(mesh.vertices.size()))
          fail(name, line_number, "face refers to vertex " + std::to_string(index) + " but only " +
                                      std::to_string(mesh.vertices.size()) + " vertices are defined before it");
        polygon.push_back(resolved);
      }
      if (polygon.size() < 3) fail(name, line_number, "a face needs at least 3 vertices, has " + std::to_string(polygon.size()));
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
        mesh.faces.push_back({static_cast<std::uint32_t>(polygon[0]), static_cast<std::uint32_t>(polygon[k]),
                              static_cast<std::uint32_t>(polygon[k + 1])});
    }
  }
  if (in.bad()) throw MeshError("mesh '" + name + "': read error");
  if (!colours.empty()) {
    if (colours.size() != mesh.vertices.size())
      throw MeshError("mesh '" + name + "': only some vertices have colours");
    mesh.vertex_colors = std::move(colours);
  }
  return mesh;
}

}  // namespace utx::scene
