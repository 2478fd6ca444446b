#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "scene/mesh.h"
#include "scene/srgb.h"

namespace utx::scene {
namespace {

template <typename T>
void append(std::vector<char>& buffer, T value) {
  const std::size_t at = buffer.size();
  buffer.resize(at + sizeof(T));
  std::memcpy(buffer.data() + at, &value, sizeof(T));  // little-endian hosts only (x86-64, arm64)
}

std::uint8_t encode_colour(float linear) {
  const float s = linear_to_srgb(std::clamp(linear, 0.0f, 1.0f));
  return static_cast<std::uint8_t>(s * 255.0f + 0.5f);
}

}  // namespace

void save_ply(const TriangleMesh& mesh, const std::filesystem::path& path, const Eigen::Vector3d& origin) {
  // Float coordinates far from 0 are metres apart; away from the origin they are written in double.
  const bool shifted = !origin.isZero(0);
  const bool colours = !mesh.vertex_colors.empty() && mesh.vertex_colors.size() == mesh.vertices.size();
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by utexgen\n";
  header += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  header += shifted ? "property double x\nproperty double y\nproperty double z\n" : "property float x\nproperty float y\nproperty float z\n";
  if (colours) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += "element face " + std::to_string(mesh.faces.size()) + "\n";
  header += "property list uchar int vertex_indices\nend_header\n";

  std::vector<char> body;
  body.reserve(mesh.vertices.size() * ((shifted ? 24 : 12) + (colours ? 3 : 0)) + mesh.faces.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (shifted) append(body, static_cast<double>(mesh.vertices[i][k]) + origin[k]);
      else append(body, mesh.vertices[i][k]);
    }
    if (colours)
      for (int k = 0; k < 3; ++k) append(body, encode_colour(mesh.vertex_colors[i][k]));
  }
  for (const Face& f : mesh.faces) {
    append(body, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) append(body, static_cast<std::int32_t>(f[k]));
  }
  try {
    core::write_file_atomically(path, [&](std::ostream& out) {
      out.write(header.data(), static_cast<std::streamsize>(header.size()));
      out.write(body.data(), static_cast<std::streamsize>(body.size()));
    });
  } catch (const core::FileWriteError& e) {
    throw MeshError(e.what());
  }
}

}  // namespace utx::scene
