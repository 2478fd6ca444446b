#include "nodes/bake/glb_writer.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "nodes/common/glb_container.h"
#include "scene/image_store.h"

namespace utx::nodes::bake {
namespace {

using namespace gltf_codes;

std::vector<Eigen::Vector3f> vertex_normals(const scene::TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> normals;
  normals.reserve(mesh.num_vertices());
  for (const Eigen::Vector3d& sum : mesh.vertex_normal_sums()) {
    const double length = sum.norm();
    normals.push_back(length > 0 && std::isfinite(length) ? Eigen::Vector3f((sum / length).cast<float>())
                                                          : Eigen::Vector3f(0, 0, 1));
  }
  return normals;
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the page to embed it");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct PrimitiveArrays {
  std::vector<Eigen::Vector3f> positions, normals;  // glTF frame (+Y up)
  std::vector<Eigen::Vector2f> texcoords;
  std::vector<float> views;  // per vertex: index of the photo that textures it, -1 for untextured faces
  std::vector<std::uint32_t> indices;
};

// Vertices of a glTF primitive are (chart, chart vertex) pairs on a page, or tile vertices for
// the untextured material.
PrimitiveArrays build_primitive(const TileLayout& layout, const MaterialGroup& group,
                                const std::vector<Eigen::Vector3f>& normals) {
  const scene::TriangleMesh& mesh = *layout.mesh;
  PrimitiveArrays arrays;
  arrays.indices.reserve(group.faces.size() * 3);
  if (group.page < 0) {
    std::vector<std::uint32_t> remap(mesh.num_vertices(), UINT32_MAX);
    for (auto f : group.faces)
      for (auto v : mesh.faces[f]) {
        if (remap[v] == UINT32_MAX) {
          remap[v] = static_cast<std::uint32_t>(arrays.positions.size());
          arrays.positions.push_back(scene_to_gltf(mesh.vertices[v]));
          arrays.normals.push_back(scene_to_gltf(normals[v]));
          arrays.views.push_back(-1.0f);
        }
        arrays.indices.push_back(remap[v]);
      }
    return arrays;
  }
  const RectSize& page = layout.pages[static_cast<std::size_t>(group.page)];
  std::vector<std::uint32_t> first_vertex(layout.charts.size(), UINT32_MAX);
  for (std::size_t c = 0; c < layout.charts.size(); ++c) {
    const Chart& chart = layout.charts[c];
    if (chart.page != group.page) continue;
    first_vertex[c] = static_cast<std::uint32_t>(arrays.positions.size());
    for (std::uint32_t k = 0; k < chart.vertices.size(); ++k) {
      arrays.positions.push_back(scene_to_gltf(mesh.vertices[chart.vertices[k]]));
      arrays.normals.push_back(scene_to_gltf(normals[chart.vertices[k]]));
      arrays.views.push_back(static_cast<float>(chart.view));
      const Eigen::Vector2d t = layout.page_texel(chart, k);
      arrays.texcoords.emplace_back(static_cast<float>(t.x() / page.width), static_cast<float>(t.y() / page.height));
    }
  }
  for (auto f : group.faces) {
    const std::uint32_t c = layout.face_chart[f];
    for (auto k : layout.charts[c].corners[layout.face_slot[f]]) arrays.indices.push_back(first_vertex[c] + k);
  }
  return arrays;
}

}  // namespace

void write_glb(const TileLayout& layout, const std::filesystem::path& page_dir, const std::filesystem::path& path) {
  nlohmann::json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", "utexgen bake"}};
  gltf["scene"] = 0;
  gltf["scenes"] = nlohmann::json::array({{{"nodes", {0}}}});
  nlohmann::json node = {{"mesh", 0}, {"name", layout.tile_id}};
  if (!layout.origin.isZero(0)) {
    const Eigen::Vector3d t = scene_to_gltf(layout.origin);
    node["translation"] = {t.x(), t.y(), t.z()};
  }
  gltf["nodes"] = nlohmann::json::array({node});
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  nlohmann::json materials = nlohmann::json::array(), primitives = nlohmann::json::array();
  nlohmann::json images = nlohmann::json::array(), textures = nlohmann::json::array();
  GlbBinaryChunk bin;

  const std::vector<Eigen::Vector3f> normals = vertex_normals(*layout.mesh);
  for (const MaterialGroup& group : layout.groups) {
    const PrimitiveArrays a = build_primitive(layout, group, normals);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    for (const auto& p : a.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const int position = add_gltf_accessor(
        accessors, bin.add_view(a.positions.data(), a.positions.size() * 12, kArrayBuffer, views), kFloat,
        a.positions.size(), "VEC3");
    accessors[position]["min"] = {lo.x(), lo.y(), lo.z()};
    accessors[position]["max"] = {hi.x(), hi.y(), hi.z()};
    const int normal = add_gltf_accessor(accessors, bin.add_view(a.normals.data(), a.normals.size() * 12, kArrayBuffer, views),
                                    kFloat, a.normals.size(), "VEC3");
    const int index = add_gltf_accessor(
        accessors, bin.add_view(a.indices.data(), a.indices.size() * 4, kElementArrayBuffer, views), kUnsignedInt,
        a.indices.size(), "SCALAR");
    const int view = add_gltf_accessor(accessors, bin.add_view(a.views.data(), a.views.size() * 4, kArrayBuffer, views),
                                  kFloat, a.views.size(), "SCALAR");
    nlohmann::json attributes = {{"POSITION", position}, {"NORMAL", normal}, {kViewAttribute, view}};
    nlohmann::json material = {{"name", group.page < 0 ? "untextured" : "page" + std::to_string(group.page)}};
    if (group.page >= 0) {
      attributes["TEXCOORD_0"] = add_gltf_accessor(
          accessors, bin.add_view(a.texcoords.data(), a.texcoords.size() * 8, kArrayBuffer, views), kFloat,
          a.texcoords.size(), "VEC2");
      const std::vector<std::uint8_t> page = read_bytes(page_dir / layout.page_file(group.page));
      images.push_back(
          {{"bufferView", bin.add_view(page.data(), page.size(), 0, views)}, {"mimeType", layout.page_mime_type()}});
      textures.push_back({{"sampler", 0}, {"source", images.size() - 1}});
      material["pbrMetallicRoughness"] = {
          {"baseColorTexture", {{"index", textures.size() - 1}}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    } else {
      const float grey = scene::srgb_to_linear(kUntexturedSrgb);  // glTF factors are linear
      material["pbrMetallicRoughness"] = {
          {"baseColorFactor", {grey, grey, grey, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    }
    materials.push_back(std::move(material));
    primitives.push_back({{"attributes", attributes}, {"indices", index}, {"material", materials.size() - 1}, {"mode", 4}});
  }
  bin.pad();

  gltf["meshes"] = nlohmann::json::array({{{"name", layout.tile_id}, {"primitives", primitives}}});
  gltf["materials"] = materials;
  if (!images.empty()) {
    gltf["images"] = images;
    gltf["textures"] = textures;
    gltf["samplers"] = nlohmann::json::array(
        {{{"magFilter", kLinear}, {"minFilter", kLinearMipmapLinear}, {"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}}});
  }
  gltf["accessors"] = accessors;
  gltf["bufferViews"] = views;
  gltf["buffers"] = nlohmann::json::array({{{"byteLength", bin.bytes().size()}}});

  core::write_file_atomically(path, [&](std::ostream& out) { write_glb_container(out, gltf.dump(), bin, path.string()); });
}

}  // namespace utx::nodes::bake
