#include "bake_test_scene.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scene/image_write.h"

namespace utx::bake_test {

Eigen::Vector3f world_pattern(double x, double y) {
  const double period = 0.37;  // world units; about 9 pixels at the test cameras' scale
  return Eigen::Vector3f(static_cast<float>(0.45 + 0.3 * std::sin(2 * M_PI * x / period)),
                         static_cast<float>(0.45 + 0.3 * std::cos(2 * M_PI * y / (1.3 * period))),
                         static_cast<float>(0.35 + 0.25 * std::sin(2 * M_PI * (x + y) / (0.8 * period))));
}

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(UTEXGEN_BINARY_DIR) / "bake_test_tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

scene::Camera camera_at(const Eigen::Vector3d& center, int width, int height, double f) {
  scene::Intrinsics k;
  k.model = scene::CameraModel::Pinhole;
  k.width = width;
  k.height = height;
  k.fx = k.fy = f;
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  return scene::Camera(k, Eigen::Matrix3d::Identity(), -center);
}

void render_photo(const scene::Camera& camera, double plane_z, const std::filesystem::path& path) {
  const int w = camera.width(), h = camera.height();
  std::vector<float> pixels(static_cast<std::size_t>(w) * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Eigen::Vector3d d = camera.unproject_direction(Eigen::Vector2d(i + 0.5, j + 0.5));
      const double t = (plane_z - camera.center().z()) / d.z();
      const Eigen::Vector3d p = camera.center() + t * d;
      const Eigen::Vector3f c = world_pattern(p.x(), p.y());
      for (int ch = 0; ch < 3; ++ch) pixels[(static_cast<std::size_t>(j) * w + i) * 3 + ch] = c[ch];
    }
  scene::write_image(path, w, h, 3, pixels, scene::Encoding::Srgb8);
}

scene::TriangleMesh plane_grid(int nx, int ny, double x0, double x1, double y0, double y1, double z) {
  scene::TriangleMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      mesh.vertices.emplace_back(static_cast<float>(x0 + (x1 - x0) * i / nx), static_cast<float>(y0 + (y1 - y0) * j / ny),
                                 static_cast<float>(z));
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

void append_mesh(scene::TriangleMesh& mesh, const scene::TriangleMesh& other) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& f : other.faces) mesh.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

nodes::TexturePatches patches_for(const scene::TriangleMesh& mesh, const nodes::Labeling& labeling,
                                  Eigen::Vector3f (*adjust)(const Eigen::Vector3f&)) {
  nodes::TexturePatches out;
  out.face_patch.assign(mesh.num_faces(), UINT32_MAX);
  std::map<int, std::uint32_t> patch_of_view;
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const int view = labeling.face_view[f];
    if (view == nodes::kNoView) continue;
    auto [it, added] = patch_of_view.emplace(view, static_cast<std::uint32_t>(out.patches.size()));
    if (added) {
      out.patches.emplace_back();
      out.patches.back().view = view;
    }
    out.patches[it->second].faces.push_back(f);
    out.face_patch[f] = it->second;
  }
  for (auto& patch : out.patches) {
    for (auto f : patch.faces)
      for (auto v : mesh.faces[f]) patch.vertices.push_back(v);
    std::sort(patch.vertices.begin(), patch.vertices.end());
    patch.vertices.erase(std::unique(patch.vertices.begin(), patch.vertices.end()), patch.vertices.end());
    patch.boundary.assign(patch.vertices.size(), 0);
    for (auto v : patch.vertices) patch.adjustment.push_back(adjust(mesh.vertices[v]));
  }
  out.adjustments_complete = true;
  return out;
}

ObjFile read_obj(const std::filesystem::path& obj_path) {
  std::ifstream in(obj_path);
  if (!in) throw std::runtime_error("cannot open " + obj_path.string());
  ObjFile obj;
  std::string line, material, mtllib;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::Vector3f p;
      s >> p.x() >> p.y() >> p.z();
      obj.positions.push_back(p);
    } else if (tag == "vt") {
      Eigen::Vector2f t;
      s >> t.x() >> t.y();
      obj.texcoords.push_back(t);
    } else if (tag == "usemtl") {
      s >> material;
    } else if (tag == "mtllib") {
      s >> mtllib;
    } else if (tag == "f") {
      scene::Face face{};
      std::array<int, 3> uv{-1, -1, -1};
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        s >> corner;
        const auto slash = corner.find('/');
        face[k] = static_cast<std::uint32_t>(std::stoul(corner.substr(0, slash)) - 1);
        if (slash != std::string::npos) uv[k] = std::stoi(corner.substr(slash + 1)) - 1;
      }
      std::string extra;
      if (s >> extra) throw std::runtime_error("OBJ face with more than 3 corners: " + line);
      obj.faces.push_back(face);
      obj.face_uv.push_back(uv);
      obj.face_material.push_back(material);
    }
  }
  std::ifstream mtl(obj_path.parent_path() / mtllib);
  std::string current;
  while (std::getline(mtl, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "newmtl") s >> current;
    if (tag == "map_Kd") {
      std::string file;
      s >> file;
      obj.material_maps.emplace_back(current, file);
    }
  }
  return obj;
}

Sidecar read_sidecar(const std::filesystem::path& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  Sidecar s;
  s.tile = j.at("tile").get<std::string>();
  s.views = j.at("views").get<std::vector<std::string>>();
  s.face_view = j.at("face_view").get<std::vector<int>>();
  s.tile_face = j.at("tile_face").get<std::vector<std::uint32_t>>();
  s.adjustment_model = j.at("adjustment_model").get<std::string>();
  s.face_adjustment = j.at("face_adjustment").get<std::vector<int>>();
  return s;
}

}  // namespace utx::bake_test
