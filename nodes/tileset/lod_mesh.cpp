#include "nodes/tileset/lod_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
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

// One component as glTF stores it, as a float: normalized integers per glTF 2.0 section 3.11.
double component_value(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case kFloat: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case kByte: {
      const auto v = static_cast<std::int8_t>(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case kUnsignedByte: return normalized ? *p / 255.0 : *p;
    case kShort: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case kUnsignedShort: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    default: return 0;
  }
}

// An accessor of N components per vertex, each float, or an integer type KHR_mesh_quantization
// allows, as doubles.
template <int N>
std::vector<Eigen::Matrix<double, N, 1>> read_vectors(const tinygltf::Model& model, int index,
                                                      const std::filesystem::path& path, const char* what) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) fail(path, std::string(what) + ": no accessor");
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)) != N)
    fail(path, std::string(what) + ": expected " + std::to_string(N) + " components per vertex");
  const int type = a.componentType;
  if (type != kFloat && type != kByte && type != kUnsignedByte && type != kShort && type != kUnsignedShort)
    fail(path, std::string(what) + ": a component type other than float, byte or short");
  const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(type)));
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
    fail(path, std::string(what) + ": no buffer view");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const tinygltf::Buffer& buffer = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const std::size_t stride = view.byteStride != 0 ? view.byteStride : size * N;
  const std::size_t begin = view.byteOffset + a.byteOffset;
  if (a.count > 0 && begin + (a.count - 1) * stride + size * N > buffer.data.size())
    fail(path, std::string(what) + ": accessor runs past its buffer");
  std::vector<Eigen::Matrix<double, N, 1>> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < N; ++c)
      out[i](c) = component_value(buffer.data.data() + begin + i * stride + static_cast<std::size_t>(c) * size, type, a.normalized);
  return out;
}

// A node's translation and scale (glTF node properties; a rotation or matrix is refused).
struct NodeTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

NodeTransform transform_of(const tinygltf::Node& node, const std::filesystem::path& path) {
  if (!node.matrix.empty() || !node.rotation.empty())
    fail(path, "node '" + node.name + "' has a rotation or matrix (only a translation and scale are supported)");
  NodeTransform t;
  if (node.translation.size() == 3) t.translation = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  if (node.scale.size() == 3) t.scale = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
  return t;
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
  std::vector<int> parent(model.nodes.size(), -1);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    for (const int child : model.nodes[n].children) {
      if (child < 0 || static_cast<std::size_t>(child) >= model.nodes.size() || parent[static_cast<std::size_t>(child)] >= 0 ||
          static_cast<std::size_t>(child) == n)
        fail(path, "node '" + model.nodes[n].name + "': a child that is not a node of a tree");
      parent[static_cast<std::size_t>(child)] = static_cast<int>(n);
    }
  bool first_node = true;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0) continue;
    // The root of the node's tree holds the scene's local origin; the nodes below it, down to this
    // one, place its vertices relative to that (a quantized tile's grid offset and step).
    std::vector<NodeTransform> below_root;
    std::size_t root = n;
    for (std::size_t depth = 0; parent[root] >= 0; ++depth) {
      if (depth > model.nodes.size()) fail(path, "nodes that are their own ancestors");
      below_root.push_back(transform_of(model.nodes[root], path));
      root = static_cast<std::size_t>(parent[root]);
    }
    const NodeTransform origin = transform_of(model.nodes[root], path);
    if (origin.scale != Eigen::Vector3d::Ones()) fail(path, "node '" + model.nodes[root].name + "' has a scale at the root");
    if (first_node) mesh.translation = origin.translation;
    else if (origin.translation != mesh.translation) fail(path, "nodes with different translations");
    first_node = false;
    const auto place = [&](Eigen::Vector3d v) {
      for (const NodeTransform& t : below_root) v = t.translation + t.scale.cwiseProduct(v);
      return v;
    };
    const tinygltf::Mesh& gmesh = model.meshes.at(static_cast<std::size_t>(node.mesh));
    for (const auto& prim : gmesh.primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES) fail(path, "mesh '" + gmesh.name + "': a primitive that is not triangles");
      LodPrimitive p;
      p.tile = node.name.empty() ? gmesh.name : node.name;
      const auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      for (const auto& v : read_vectors<3>(model, attribute("POSITION"), path, "POSITION"))
        p.positions.push_back(place(v).cast<float>());
      if (attribute("NORMAL") >= 0)
        for (const auto& v : read_vectors<3>(model, attribute("NORMAL"), path, "NORMAL")) {
          // A quantized normal is only near unit length; a uniform scale keeps its direction.
          const double length = v.norm();
          p.normals.push_back(length > 0 ? Eigen::Vector3f((v / length).cast<float>()) : Eigen::Vector3f(0, 1, 0));
        }
      if (attribute("_VIEW") >= 0)
        for (const auto& v : read_vectors<1>(model, attribute("_VIEW"), path, "_VIEW")) p.views.push_back(static_cast<float>(v(0)));
      else p.views.assign(p.positions.size(), -1.0f);
      p.indices = read_indices(model, prim.indices, path);
      const bool has_normals = attribute("NORMAL") >= 0;
      if ((has_normals && p.normals.size() != p.positions.size()) || p.views.size() != p.positions.size())
        fail(path, "mesh '" + gmesh.name + "': attributes of different lengths");
      for (auto i : p.indices)
        if (i >= p.positions.size()) fail(path, "mesh '" + gmesh.name + "': an index beyond its vertices");
      if (p.indices.size() % 3 != 0) fail(path, "mesh '" + gmesh.name + "': index count not a multiple of 3");
      if (!has_normals) {
        // Unlit contents have none: the area-weighted mean of the faces' normals around each vertex.
        std::vector<Eigen::Vector3d> sum(p.positions.size(), Eigen::Vector3d::Zero());
        for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
          const Eigen::Vector3d a = p.positions[p.indices[f]].cast<double>(), b = p.positions[p.indices[f + 1]].cast<double>(),
                                c = p.positions[p.indices[f + 2]].cast<double>();
          const Eigen::Vector3d n = (b - a).cross(c - a);
          for (int k = 0; k < 3; ++k) sum[p.indices[f + static_cast<std::size_t>(k)]] += n;
        }
        for (const auto& n : sum) p.normals.push_back(n.norm() > 0 ? Eigen::Vector3f((n / n.norm()).cast<float>()) : Eigen::Vector3f(0, 1, 0));
      }
      int texture = -1;
      if (prim.material >= 0)
        texture = model.materials.at(static_cast<std::size_t>(prim.material)).pbrMetallicRoughness.baseColorTexture.index;
      if (texture >= 0 && attribute("TEXCOORD_0") >= 0) {
        for (const auto& t : read_vectors<2>(model, attribute("TEXCOORD_0"), path, "TEXCOORD_0")) p.texcoords.push_back(t.cast<float>());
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

double position_grid_step(double max_step) {
  if (!(max_step > 0) || !std::isfinite(max_step)) throw std::invalid_argument("position step must be positive");
  return std::exp2(std::floor(std::log2(max_step)));
}

namespace {

// Where a tile's positions lie on the grid: the lowest grid point (in steps) and whether every
// position is within 65535 steps of it on each axis.
struct TileGrid {
  Eigen::Matrix<std::int64_t, 3, 1> low = Eigen::Matrix<std::int64_t, 3, 1>::Constant(INT64_MAX);
  Eigen::Matrix<std::int64_t, 3, 1> high = Eigen::Matrix<std::int64_t, 3, 1>::Constant(INT64_MIN);
  bool fits() const { return ((high - low).array() <= 65535).all(); }
};

Eigen::Matrix<std::int64_t, 3, 1> grid_point(const Eigen::Vector3f& p, double step) {
  return {std::llround(p.x() / step), std::llround(p.y() / step), std::llround(p.z() / step)};
}

// The view's elements are `element` bytes, padded to `stride` (glTF aligns vertex elements to 4 bytes).
template <class T>
int add_strided_view(GlbBinaryChunk& bin, const std::vector<T>& values, int components, int stride, int target,
                     nlohmann::json& views) {
  const std::size_t count = values.size() / static_cast<std::size_t>(components);
  std::vector<std::uint8_t> bytes(count * static_cast<std::size_t>(stride), 0);
  for (std::size_t i = 0; i < count; ++i)
    std::memcpy(bytes.data() + i * static_cast<std::size_t>(stride), values.data() + i * static_cast<std::size_t>(components),
                sizeof(T) * static_cast<std::size_t>(components));
  const int view = bin.add_view(bytes.data(), bytes.size(), target, views);
  if (static_cast<std::size_t>(stride) != sizeof(T) * static_cast<std::size_t>(components)) views[view]["byteStride"] = stride;
  return view;
}

// A primitive of more vertices than 16-bit indices address, cut into primitives that each use at
// most 65535 (faces in order; a vertex that two parts share is in both).
std::vector<LodPrimitive> split_for_short_indices(const LodPrimitive& p) {
  constexpr std::size_t kMaxVertices = 65535;
  std::vector<LodPrimitive> parts;
  std::vector<std::uint32_t> remap(p.positions.size(), UINT32_MAX);
  std::vector<std::uint32_t> used;
  LodPrimitive part;
  const auto finish = [&] {
    for (const std::uint32_t v : used) remap[v] = UINT32_MAX;
    used.clear();
    if (!part.indices.empty()) parts.push_back(std::move(part));
    part = LodPrimitive();
  };
  for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
    std::size_t fresh = 0;
    for (int k = 0; k < 3; ++k) fresh += remap[p.indices[f + static_cast<std::size_t>(k)]] == UINT32_MAX ? 1 : 0;
    if (used.size() + fresh > kMaxVertices) finish();
    if (part.indices.empty()) {
      part.tile = p.tile;
      part.page = p.page;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = p.indices[f + static_cast<std::size_t>(k)];
      if (remap[v] == UINT32_MAX) {
        remap[v] = static_cast<std::uint32_t>(part.positions.size());
        used.push_back(v);
        part.positions.push_back(p.positions[v]);
        part.normals.push_back(p.normals[v]);
        part.views.push_back(p.views[v]);
        if (!p.texcoords.empty()) part.texcoords.push_back(p.texcoords[v]);
      }
      part.indices.push_back(remap[v]);
    }
  }
  finish();
  return parts;
}

std::int8_t normal_byte(float v) { return static_cast<std::int8_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 127.0f)); }

}  // namespace

std::uint64_t write_lod_glb(const LodMesh& mesh, const std::filesystem::path& path, const LodEncoding& encoding) {
  const bool quantized = encoding.geometry == GeometryCoding::quantized;
  const double step = quantized ? position_grid_step(encoding.position_step) : 0.0;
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
  std::map<std::string, TileGrid> grid_of_tile;
  if (quantized)
    for (const LodPrimitive& p : mesh.primitives) {
      if (p.indices.empty()) continue;
      TileGrid& grid = grid_of_tile[p.tile];
      for (const auto& v : p.positions) {
        const Eigen::Matrix<std::int64_t, 3, 1> k = grid_point(v, step);
        grid.low = grid.low.cwiseMin(k);
        grid.high = grid.high.cwiseMax(k);
      }
    }
  // Quantized, the tiles' nodes hang below one that holds the origin (node 0).
  if (quantized) {
    nlohmann::json origin = {{"name", "origin"}, {"children", nlohmann::json::array()}};
    if (!mesh.translation.isZero(0)) origin["translation"] = {mesh.translation.x(), mesh.translation.y(), mesh.translation.z()};
    nodes.push_back(std::move(origin));
  }
  // Quantized, a primitive too large for 16-bit indices is written as several that fit them.
  std::deque<LodPrimitive> split;  // stays where it is as it grows
  std::vector<const LodPrimitive*> primitives;
  for (const LodPrimitive& p : mesh.primitives) {
    if (quantized && p.positions.size() > 65535) {
      for (LodPrimitive& part : split_for_short_indices(p)) {
        split.push_back(std::move(part));
        primitives.push_back(&split.back());
      }
    } else {
      primitives.push_back(&p);
    }
  }
  bool any_quantized = false;
  for (const LodPrimitive* primitive : primitives) {
    const LodPrimitive& p = *primitive;
    if (p.indices.empty()) continue;
    auto [slot, inserted] = mesh_of_tile.emplace(p.tile, meshes.size());
    const TileGrid* grid = quantized ? &grid_of_tile.at(p.tile) : nullptr;
    const bool short_positions = grid != nullptr && grid->fits();
    if (inserted) {
      meshes.push_back({{"name", p.tile}, {"primitives", nlohmann::json::array()}});
      nlohmann::json node = {{"name", p.tile}, {"mesh", slot->second}};
      if (short_positions) {
        node["translation"] = {static_cast<double>(grid->low.x()) * step, static_cast<double>(grid->low.y()) * step,
                               static_cast<double>(grid->low.z()) * step};
        node["scale"] = {step, step, step};
      } else if (!quantized && !mesh.translation.isZero(0)) {
        node["translation"] = {mesh.translation.x(), mesh.translation.y(), mesh.translation.z()};
      }
      if (quantized) nodes[0]["children"].push_back(nodes.size());
      nodes.push_back(std::move(node));
    }
    const std::size_t n = p.positions.size();
    nlohmann::json attributes;
    if (short_positions) {
      std::vector<std::uint16_t> q(3 * n);
      Eigen::Vector3i lo = Eigen::Vector3i::Constant(65535), hi = Eigen::Vector3i::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Matrix<std::int64_t, 3, 1> k = grid_point(p.positions[i], step) - grid->low;
        for (int c = 0; c < 3; ++c) {
          q[3 * i + static_cast<std::size_t>(c)] = static_cast<std::uint16_t>(k[c]);
          lo[c] = std::min(lo[c], static_cast<int>(k[c]));
          hi[c] = std::max(hi[c], static_cast<int>(k[c]));
        }
      }
      const int position = add_gltf_accessor(accessors, add_strided_view(bin, q, 3, 8, kArrayBuffer, views), kUnsignedShort, n, "VEC3");
      accessors[position]["min"] = {lo.x(), lo.y(), lo.z()};
      accessors[position]["max"] = {hi.x(), hi.y(), hi.z()};
      attributes["POSITION"] = position;
      any_quantized = true;
    } else {
      std::vector<Eigen::Vector3f> positions = p.positions;
      if (quantized)  // too wide for 16 bits: floats, on the same grid as its neighbours' points
        for (auto& v : positions) v = (grid_point(v, step).cast<double>() * step).cast<float>();
      Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
      for (const auto& v : positions) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const int position = add_gltf_accessor(accessors, bin.add_view(positions.data(), n * 12, kArrayBuffer, views), kFloat, n, "VEC3");
      accessors[position]["min"] = {lo.x(), lo.y(), lo.z()};
      accessors[position]["max"] = {hi.x(), hi.y(), hi.z()};
      attributes["POSITION"] = position;
    }
    if (!encoding.normals) {
      // No NORMAL: the materials are unlit.
    } else if (quantized) {
      std::vector<std::int8_t> q(3 * n);
      for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) q[3 * i + static_cast<std::size_t>(c)] = normal_byte(p.normals[i][c]);
      const int normal = add_gltf_accessor(accessors, add_strided_view(bin, q, 3, 4, kArrayBuffer, views), kByte, n, "VEC3");
      accessors[normal]["normalized"] = true;
      attributes["NORMAL"] = normal;
      any_quantized = true;
    } else {
      attributes["NORMAL"] =
          add_gltf_accessor(accessors, bin.add_view(p.normals.data(), n * 12, kArrayBuffer, views), kFloat, n, "VEC3");
    }
    attributes["_VIEW"] = add_gltf_accessor(accessors, bin.add_view(p.views.data(), n * 4, kArrayBuffer, views), kFloat, n, "SCALAR");
    int index = 0;
    if (quantized) {  // at most 65535 vertices: 65535 itself, the restart value, is never an index
      std::vector<std::uint16_t> q(p.indices.begin(), p.indices.end());
      index = add_gltf_accessor(accessors, bin.add_view(q.data(), q.size() * 2, kElementArrayBuffer, views), kUnsignedShort,
                                q.size(), "SCALAR");
    } else {
      index = add_gltf_accessor(accessors, bin.add_view(p.indices.data(), p.indices.size() * 4, kElementArrayBuffer, views),
                                kUnsignedInt, p.indices.size(), "SCALAR");
    }
    nlohmann::json material;
    if (p.page >= 0) {
      const bool unit = std::all_of(p.texcoords.begin(), p.texcoords.end(), [](const Eigen::Vector2f& t) {
        return t.x() >= 0 && t.x() <= 1 && t.y() >= 0 && t.y() <= 1;
      });
      if (quantized && unit) {
        std::vector<std::uint16_t> q(2 * n);
        for (std::size_t i = 0; i < n; ++i)
          for (int c = 0; c < 2; ++c)
            q[2 * i + static_cast<std::size_t>(c)] = static_cast<std::uint16_t>(std::lround(p.texcoords[i][c] * 65535.0f));
        const int texcoord = add_gltf_accessor(accessors, bin.add_view(q.data(), q.size() * 2, kArrayBuffer, views), kUnsignedShort, n, "VEC2");
        accessors[texcoord]["normalized"] = true;
        attributes["TEXCOORD_0"] = texcoord;
        any_quantized = true;
      } else {
        attributes["TEXCOORD_0"] =
            add_gltf_accessor(accessors, bin.add_view(p.texcoords.data(), n * 8, kArrayBuffer, views), kFloat, n, "VEC2");
      }
      auto [t, fresh] = texture_of_page.emplace(p.page, static_cast<int>(textures.size()));
      if (fresh) {
        const auto& page = mesh.pages.at(static_cast<std::size_t>(p.page));
        images.push_back({{"bufferView", bin.add_view(page.data(), page.size(), 0, views)}, {"mimeType", page_mime_type(page)}});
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
    if (!encoding.normals) material["extensions"] = {{"KHR_materials_unlit", nlohmann::json::object()}};
    materials.push_back(std::move(material));
    meshes[slot->second]["primitives"].push_back(
        {{"attributes", attributes}, {"indices", index}, {"material", materials.size() - 1}, {"mode", 4}});
  }
  if (meshes.empty()) throw std::runtime_error(path.string() + ": nothing to write (no faces)");
  bin.pad();
  if (any_quantized) {
    // A reader without the extension would take the integers for floats: it is required.
    gltf["extensionsUsed"].push_back("KHR_mesh_quantization");
    gltf["extensionsRequired"] = {"KHR_mesh_quantization"};
  }
  // Not required: a reader without it lights the surface with flat normals, as glTF asks of a mesh without NORMAL.
  if (!encoding.normals) gltf["extensionsUsed"].push_back("KHR_materials_unlit");
  nlohmann::json scene_nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < (quantized ? 1 : nodes.size()); ++i) scene_nodes.push_back(i);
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
