#include "nodes/tileset/lod_mesh.h"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "core/atomic_file.h"
#include "nodes/common/glb_container.h"
#include "nodes/tileset/page_resample.h"

namespace utx::nodes::tileset {
namespace {

using namespace gltf_codes;

bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void*) {
  image->image.assign(bytes, bytes + size);
  return true;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

template <class T, int N>
std::vector<Eigen::Matrix<T, N, 1>> read_vectors(const tinygltf::Model& model, int index,
                                                 const std::filesystem::path& path, const char* what) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) fail(path, std::string(what) + ": no accessor");
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (a.componentType != kFloat || tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)) != N)
    fail(path, std::string(what) + ": expected " + std::to_string(N) + " floats per vertex");
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const std::size_t stride = view.byteStride != 0 ? view.byteStride : sizeof(T) * N;
  const std::size_t begin = view.byteOffset + a.byteOffset;
  if (a.count > 0 && begin + (a.count - 1) * stride + sizeof(T) * N > buffer.data.size())
    fail(path, std::string(what) + ": accessor runs past its buffer");
  std::vector<Eigen::Matrix<T, N, 1>> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) std::memcpy(out[i].data(), buffer.data.data() + begin + i * stride, sizeof(T) * N);
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::filesystem::path& path) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) fail(path, "primitive without indices");
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (size != 1 && size != 2 && size != 4) fail(path, "indices of an unsupported component type");
  const std::size_t begin = view.byteOffset + a.byteOffset;
  if (begin + a.count * static_cast<std::size_t>(size) > buffer.data.size()) fail(path, "indices run past their buffer");
  std::vector<std::uint32_t> out(a.count);
  const std::uint8_t* p = buffer.data.data() + begin;
  for (std::size_t i = 0; i < a.count; ++i) {
    if (size == 1) out[i] = p[i];
    else if (size == 2) out[i] = static_cast<std::uint32_t>(p[2 * i] | (p[2 * i + 1] << 8));
    else std::memcpy(&out[i], p + 4 * i, 4);
  }
  return out;
}

}  // namespace

std::size_t LodMesh::faces() const {
  std::size_t n = 0;
  for (const auto& p : primitives) n += p.faces();
  return n;
}

double texel_footprint(const LodMesh& mesh) {
  std::vector<std::size_t> all(mesh.primitives.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return texel_footprint(mesh, all);
}

double texel_footprint(const LodMesh& mesh, const std::vector<std::size_t>& primitives) {
  double area = 0, texels = 0;
  for (const std::size_t index : primitives) {
    const LodPrimitive& p = mesh.primitives.at(index);
    if (p.page < 0 || p.texcoords.empty()) continue;
    const PageSize size = page_size(mesh.pages.at(static_cast<std::size_t>(p.page)));
    for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
      const auto& a = p.positions[p.indices[f]];
      const auto& b = p.positions[p.indices[f + 1]];
      const auto& c = p.positions[p.indices[f + 2]];
      const Eigen::Vector3d ab = (b - a).cast<double>(), ac = (c - a).cast<double>();
      area += 0.5 * ab.cross(ac).norm();
      const Eigen::Vector2d ta = p.texcoords[p.indices[f]].cast<double>(), tb = p.texcoords[p.indices[f + 1]].cast<double>(),
                            tc = p.texcoords[p.indices[f + 2]].cast<double>();
      const Eigen::Vector2d u = tb - ta, w = tc - ta;
      texels += 0.5 * std::abs(u.x() * w.y() - u.y() * w.x()) * size.width * size.height;
    }
  }
  return texels > 0 ? std::sqrt(area / texels) : 0.0;
}

LodMesh read_lod_glb(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path.string()))
    fail(path, "not a readable binary glTF file" + (err.empty() ? std::string() : " (" + err + ")"));
  LodMesh mesh;
  std::map<int, int> page_of_image;
  bool first_node = true;
  for (const auto& node : model.nodes) {
    if (node.mesh < 0) continue;
    if (!node.matrix.empty() || !node.rotation.empty() || !node.scale.empty())
      fail(path, "node '" + node.name + "' has a rotation, scale or matrix (only a translation is supported)");
    const Eigen::Vector3d translation =
        node.translation.size() == 3 ? Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2])
                                     : Eigen::Vector3d::Zero();
    if (first_node) mesh.translation = translation;
    else if (translation != mesh.translation) fail(path, "nodes with different translations");
    first_node = false;
    const tinygltf::Mesh& gmesh = model.meshes.at(static_cast<std::size_t>(node.mesh));
    for (const auto& prim : gmesh.primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES) fail(path, "mesh '" + gmesh.name + "': a primitive that is not triangles");
      LodPrimitive p;
      p.tile = node.name.empty() ? gmesh.name : node.name;
      const auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      for (const auto& v : read_vectors<float, 3>(model, attribute("POSITION"), path, "POSITION")) p.positions.push_back(v);
      if (attribute("NORMAL") >= 0) p.normals = read_vectors<float, 3>(model, attribute("NORMAL"), path, "NORMAL");
      else p.normals.assign(p.positions.size(), Eigen::Vector3f(0, 1, 0));
      if (attribute("_VIEW") >= 0)
        for (const auto& v : read_vectors<float, 1>(model, attribute("_VIEW"), path, "_VIEW")) p.views.push_back(v(0));
      else p.views.assign(p.positions.size(), -1.0f);
      p.indices = read_indices(model, prim.indices, path);
      if (p.normals.size() != p.positions.size() || p.views.size() != p.positions.size())
        fail(path, "mesh '" + gmesh.name + "': attributes of different lengths");
      for (auto i : p.indices)
        if (i >= p.positions.size()) fail(path, "mesh '" + gmesh.name + "': an index beyond its vertices");
      if (p.indices.size() % 3 != 0) fail(path, "mesh '" + gmesh.name + "': index count not a multiple of 3");
      int texture = -1;
      if (prim.material >= 0)
        texture = model.materials.at(static_cast<std::size_t>(prim.material)).pbrMetallicRoughness.baseColorTexture.index;
      if (texture >= 0 && attribute("TEXCOORD_0") >= 0) {
        p.texcoords = read_vectors<float, 2>(model, attribute("TEXCOORD_0"), path, "TEXCOORD_0");
        if (p.texcoords.size() != p.positions.size()) fail(path, "mesh '" + gmesh.name + "': TEXCOORD_0 of another length");
        const int image = model.textures.at(static_cast<std::size_t>(texture)).source;
        if (image < 0 || static_cast<std::size_t>(image) >= model.images.size() || model.images[image].image.empty())
          fail(path, "mesh '" + gmesh.name + "': a texture without an embedded image");
        auto [it, inserted] = page_of_image.emplace(image, static_cast<int>(mesh.pages.size()));
        if (inserted) mesh.pages.push_back(model.images[static_cast<std::size_t>(image)].image);
        p.page = it->second;
      }
      mesh.primitives.push_back(std::move(p));
    }
  }
  if (mesh.primitives.empty()) fail(path, "no mesh");
  return mesh;
}

std::uint64_t write_lod_glb(const LodMesh& mesh, const std::filesystem::path& path) {
  nlohmann::json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", "utexgen tileset"}};
  gltf["scene"] = 0;
  nlohmann::json nodes = nlohmann::json::array(), meshes = nlohmann::json::array();
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  nlohmann::json materials = nlohmann::json::array(), images = nlohmann::json::array();
  nlohmann::json textures = nlohmann::json::array();
  GlbBinaryChunk bin;
  std::map<int, int> texture_of_page;
  std::map<std::string, std::size_t> mesh_of_tile;
  for (const LodPrimitive& p : mesh.primitives) {
    if (p.indices.empty()) continue;
    auto [slot, inserted] = mesh_of_tile.emplace(p.tile, meshes.size());
    if (inserted) {
      meshes.push_back({{"name", p.tile}, {"primitives", nlohmann::json::array()}});
      nlohmann::json node = {{"name", p.tile}, {"mesh", slot->second}};
      if (!mesh.translation.isZero(0))
        node["translation"] = {mesh.translation.x(), mesh.translation.y(), mesh.translation.z()};
      nodes.push_back(std::move(node));
    }
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    for (const auto& v : p.positions) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const std::size_t n = p.positions.size();
    const int position = add_gltf_accessor(accessors, bin.add_view(p.positions.data(), n * 12, kArrayBuffer, views), kFloat, n, "VEC3");
    accessors[position]["min"] = {lo.x(), lo.y(), lo.z()};
    accessors[position]["max"] = {hi.x(), hi.y(), hi.z()};
    nlohmann::json attributes = {
        {"POSITION", position},
        {"NORMAL", add_gltf_accessor(accessors, bin.add_view(p.normals.data(), n * 12, kArrayBuffer, views), kFloat, n, "VEC3")},
        {"_VIEW", add_gltf_accessor(accessors, bin.add_view(p.views.data(), n * 4, kArrayBuffer, views), kFloat, n, "SCALAR")}};
    const int index = add_gltf_accessor(accessors, bin.add_view(p.indices.data(), p.indices.size() * 4, kElementArrayBuffer, views),
                                   kUnsignedInt, p.indices.size(), "SCALAR");
    nlohmann::json material;
    if (p.page >= 0) {
      attributes["TEXCOORD_0"] =
          add_gltf_accessor(accessors, bin.add_view(p.texcoords.data(), n * 8, kArrayBuffer, views), kFloat, n, "VEC2");
      auto [t, fresh] = texture_of_page.emplace(p.page, static_cast<int>(textures.size()));
      if (fresh) {
        const auto& png = mesh.pages.at(static_cast<std::size_t>(p.page));
        images.push_back({{"bufferView", bin.add_view(png.data(), png.size(), 0, views)}, {"mimeType", page_mime_type(png)}});
        textures.push_back({{"sampler", 0}, {"source", images.size() - 1}});
      }
      material = {{"pbrMetallicRoughness",
                   {{"baseColorTexture", {{"index", t->second}}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
    } else {
      material = {{"pbrMetallicRoughness",
                   {{"baseColorFactor", {kUntexturedLinear, kUntexturedLinear, kUntexturedLinear, 1.0}},
                    {"metallicFactor", 0.0},
                    {"roughnessFactor", 1.0}}}};
    }
    materials.push_back(std::move(material));
    meshes[slot->second]["primitives"].push_back(
        {{"attributes", attributes}, {"indices", index}, {"material", materials.size() - 1}, {"mode", 4}});
  }
  if (meshes.empty()) throw std::runtime_error(path.string() + ": nothing to write (no faces)");
  bin.pad();
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < nodes.size(); ++i) scene_nodes.push_back(i);
  gltf["scenes"] = nlohmann::json::array({{{"nodes", scene_nodes}}});
  gltf["nodes"] = nodes;
  gltf["meshes"] = meshes;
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
  std::uint64_t total = 0;
  core::write_file_atomically(path, [&](std::ostream& out) { total = write_glb_container(out, gltf.dump(), bin, path.string()); });
  return total;
}

}  // namespace utx::nodes::tileset
