// The tileset: 3D Tiles 1.1 structure (every content parses with tinygltf, boxes contain their
// children, errors fall with depth, the finest level holds exactly the input faces), no cracks
// (tiles that share a border still share it at every level, with either kind of coarse atlas),
// +Y up contents, pages halved per level (`halve`), rebaked levels that simplify across chart
// seams and carry the finer level's texture (`rebake`), reruns that rebuild only what changed and
// remove only the node's own files the new tileset no longer references, and the same files
// whatever the thread count.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tiny_gltf.h>

#include "nodes/tileset/build_tileset.h"
#include "nodes/tileset/lod_mesh.h"
#include "nodes/tileset/page_resample.h"
#include "nodes/tileset/rebake_level.h"
#include "nodes/tileset/simplify.h"
#include "nodes/tileset/stale_contents.h"
#include "nodes/tileset/tile_surface.h"
#include "scene/georeference.h"
#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::nodes::tileset {
namespace {

namespace fs = std::filesystem;
using Key = std::array<float, 3>;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(UTEXGEN_BINARY_DIR) / "test_output" / "tileset" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::uint8_t> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double height(double x, double y) { return 0.4 * std::sin(3.0 * x) * std::cos(2.0 * y) + 0.1 * x; }

// A tile as Bake writes it: the scene cell [x0, x0 + 1] x [y0, y0 + 1] as an n x n grid of a
// height field (scene z up), in glTF's +Y-up frame, one textured page of 64 x 64 texels.
// Neighbouring cells compute the same positions on their shared edge.
// `texel(i, j)`: the sRGB code of the page's texel (i, j), channel c; by default a pattern that
// differs from tile to tile.
using TexelCode = std::function<std::uint8_t(int i, int j, int c)>;
LodMesh grid_tile(const std::string& id, double x0, double y0, int n, const fs::path& dir, TexelCode texel = {}) {
  LodPrimitive p;
  p.tile = id;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + static_cast<double>(i) / n, y = y0 + static_cast<double>(j) / n;
      p.positions.emplace_back(static_cast<float>(x), static_cast<float>(height(x, y)), static_cast<float>(-y));
      p.normals.emplace_back(0.0f, 1.0f, 0.0f);
      p.texcoords.emplace_back(static_cast<float>(i) / n, 1.0f - static_cast<float>(j) / n);
      p.views.push_back(static_cast<float>((i / 8 + j / 8) % 3));
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (auto v : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)}) p.indices.push_back(v);
  p.page = 0;
  std::vector<std::uint8_t> texels(64 * 64 * 3);
  for (std::size_t k = 0; k < texels.size(); ++k)
    texels[k] = texel ? texel(static_cast<int>(k / 3 % 64), static_cast<int>(k / 3 / 64), static_cast<int>(k % 3))
                      : static_cast<std::uint8_t>((k * 37 + id.size() * 11) % 251);
  const fs::path png = dir / (id + "_page.png");
  scene::write_srgb8_image(png, 64, 64, 3, texels);
  LodMesh mesh;
  mesh.primitives.push_back(std::move(p));
  mesh.pages.push_back(file_bytes(png));
  return mesh;
}

struct Scene2x2 {
  fs::path out;
  TilesetInput input;
};

// Four tiles meeting at (1, 1), 48 x 48 quads each, written under OUT/tiles/<id>/<id>.glb.
Scene2x2 make_scene(const std::string& name) {
  Scene2x2 s;
  s.out = fresh_dir(name);
  for (int ty = 0; ty < 2; ++ty)
    for (int tx = 0; tx < 2; ++tx) {
      const std::string id = std::to_string(tx) + "_" + std::to_string(ty);
      const fs::path dir = s.out / "tiles" / id;
      fs::create_directories(dir);
      write_lod_glb(grid_tile(id, tx, ty, 48, dir), dir / (id + ".glb"));
      s.input.tiles.push_back({id, dir / (id + ".glb")});
    }
  s.input.out_dir = s.out / "3dtiles";
  return s;
}

TilesetOptions small_options() {
  TilesetOptions o;
  o.min_faces = 400;
  o.min_page_side = 4;
  return o;
}

tinygltf::Model load_model(const fs::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(
      [](tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size,
         void*) {
        image->image.assign(bytes, bytes + size);
        return true;
      },
      nullptr);
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << path << ": " << err;
  return model;
}

// What KHR_mesh_quantization and glTF 2.0 ask of a content written with the default (quantized)
// geometry: the extension used and required, each attribute of a type the extension allows, every
// accessor inside its buffer view and every view inside the buffer, vertex elements 4-byte aligned.
// Unlit by default: no NORMAL, every material KHR_materials_unlit (used, not required).
void expect_valid_quantized_gltf(const tinygltf::Model& model, const fs::path& file, bool unlit = true) {
  const std::vector<std::string> used = unlit ? std::vector<std::string>{"KHR_mesh_quantization", "KHR_materials_unlit"}
                                              : std::vector<std::string>{"KHR_mesh_quantization"};
  EXPECT_EQ(model.extensionsUsed, used) << file;
  for (const auto& material : model.materials) EXPECT_EQ(material.extensions.count("KHR_materials_unlit"), unlit ? 1u : 0u) << file;
  EXPECT_EQ(model.extensionsRequired, std::vector<std::string>{"KHR_mesh_quantization"}) << file;
  ASSERT_EQ(model.buffers.size(), 1u) << file;
  for (const auto& view : model.bufferViews) {
    EXPECT_LE(view.byteOffset + view.byteLength, model.buffers[0].data.size()) << file;
    EXPECT_EQ(view.byteOffset % 4, 0u) << file;
    EXPECT_EQ(view.byteStride % 4, 0u) << file;
  }
  for (const auto& mesh : model.meshes)
    for (const auto& prim : mesh.primitives) {
      const auto& position = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("POSITION")));
      EXPECT_EQ(position.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) << file;
      EXPECT_FALSE(position.normalized) << file;
      EXPECT_EQ(prim.attributes.count("NORMAL"), unlit ? 0u : 1u) << file;
      if (!unlit) {
        const auto& normal = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("NORMAL")));
        EXPECT_EQ(normal.componentType, TINYGLTF_COMPONENT_TYPE_BYTE) << file;
        EXPECT_TRUE(normal.normalized) << file;
      }
      if (prim.attributes.count("TEXCOORD_0")) {
        const auto& uv = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("TEXCOORD_0")));
        EXPECT_EQ(uv.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) << file;
        EXPECT_TRUE(uv.normalized) << file;
      }
      const auto& indices = model.accessors.at(static_cast<std::size_t>(prim.indices));
      EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) << file;  // fewer than 65535 vertices
      for (const auto& [name, index] : prim.attributes) {
        const auto& a = model.accessors.at(static_cast<std::size_t>(index));
        const auto& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
        const std::size_t element = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
                                                             tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
        const std::size_t stride = view.byteStride != 0 ? view.byteStride : element;
        EXPECT_EQ(stride % 4, 0u) << file << " " << name;
        EXPECT_GE(stride, element) << file << " " << name;
        EXPECT_LE(a.byteOffset + (a.count - 1) * stride + element, view.byteLength) << file << " " << name;
      }
    }
}

struct BoxBounds {
  Eigen::Vector3d lo, hi;
};
BoxBounds bounds_of(const nlohmann::json& node) {
  const auto& b = node.at("boundingVolume").at("box");
  const Eigen::Vector3d c(b[0], b[1], b[2]);
  const Eigen::Vector3d h(std::abs(b[3].get<double>()) + std::abs(b[6].get<double>()) + std::abs(b[9].get<double>()),
                          std::abs(b[4].get<double>()) + std::abs(b[7].get<double>()) + std::abs(b[10].get<double>()),
                          std::abs(b[5].get<double>()) + std::abs(b[8].get<double>()) + std::abs(b[11].get<double>()));
  return {c - h, c + h};
}

// Walks the tree: checks per node, collects leaf faces and the contents' files.
struct Walk {
  fs::path base;
  std::size_t leaf_faces = 0;
  std::size_t nodes = 0;
  std::size_t depth = 0;
  std::vector<std::pair<fs::path, std::size_t>> contents;  // file, depth

  void visit(const nlohmann::json& node, std::size_t d) {
    ++nodes;
    depth = std::max(depth, d);
    EXPECT_EQ(node.at("refine"), "REPLACE");
    const fs::path file = base / node.at("content").at("uri").get<std::string>();
    ASSERT_TRUE(fs::exists(file)) << file;
    contents.emplace_back(file, d);
    const tinygltf::Model model = load_model(file);
    EXPECT_EQ(model.asset.version, "2.0");
    expect_valid_quantized_gltf(model, file);
    const BoxBounds box = bounds_of(node);
    std::size_t faces = 0;
    for (const auto& gnode : model.nodes) {
      if (gnode.mesh < 0) continue;
      // The tile's node places the quantized positions (its parent holds the origin, zero here).
      const Eigen::Vector3d t(gnode.translation.at(0), gnode.translation.at(1), gnode.translation.at(2));
      const Eigen::Vector3d scale(gnode.scale.at(0), gnode.scale.at(1), gnode.scale.at(2));
      for (const auto& prim : model.meshes.at(static_cast<std::size_t>(gnode.mesh)).primitives) {
        faces += model.accessors.at(static_cast<std::size_t>(prim.indices)).count / 3;
        // glTF min/max are in the +Y-up frame: scene (x, y, z) = glTF (x, -z, y).
        const auto& pos = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("POSITION")));
        const Eigen::Vector3d gmin = t + scale.cwiseProduct(Eigen::Vector3d(pos.minValues[0], pos.minValues[1], pos.minValues[2]));
        const Eigen::Vector3d gmax = t + scale.cwiseProduct(Eigen::Vector3d(pos.maxValues[0], pos.maxValues[1], pos.maxValues[2]));
        const Eigen::Vector3d lo(gmin.x(), -gmax.z(), gmin.y());
        const Eigen::Vector3d hi(gmax.x(), -gmin.z(), gmax.y());
        for (int k = 0; k < 3; ++k) {
          EXPECT_GE(lo[k], box.lo[k] - 1e-5) << file;
          EXPECT_LE(hi[k], box.hi[k] + 1e-5) << file;
        }
      }
    }
    const double error = node.at("geometricError");
    if (!node.contains("children")) {
      EXPECT_EQ(error, 0.0) << file;
      leaf_faces += faces;
      return;
    }
    EXPECT_GT(error, 0.0) << file;
    for (const auto& child : node.at("children")) {
      const BoxBounds inner = bounds_of(child);
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(box.lo[k], inner.lo[k] + 1e-9);
        EXPECT_GE(box.hi[k], inner.hi[k] - 1e-9);
      }
      EXPECT_LE(child.at("geometricError").get<double>(), error);
      visit(child, d + 1);
    }
  }
};

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(Tileset, StructureIsA3dTiles11TreeOverTheInputFaces) {
  const Scene2x2 s = make_scene("structure");
  const TilesetResult result = build_tileset(s.input, small_options(), graph::no_interrupter());
  const nlohmann::json tileset = read_json(result.tileset_json);
  EXPECT_EQ(tileset.at("asset").at("version"), "1.1");
  EXPECT_FALSE(tileset.at("root").contains("transform"));  // no georeference: identity
  EXPECT_GE(tileset.at("geometricError").get<double>(), tileset.at("root").at("geometricError").get<double>());
  Walk walk{s.input.out_dir};
  walk.visit(tileset.at("root"), 0);
  EXPECT_EQ(walk.leaf_faces, 4u * 48 * 48 * 2);
  EXPECT_EQ(result.level0_faces, 4u * 48 * 48 * 2);
  // 4608 faces -> about 1152 -> 288 (<= 400: the pyramid ends) per tile, then one merged root.
  EXPECT_EQ(walk.depth, 3u);
  EXPECT_EQ(walk.nodes, 4u * 3 + 1);
  EXPECT_EQ(result.nodes, walk.nodes);
  const LodMesh root = read_lod_glb(walk.contents.front().first);
  std::set<std::string> tiles;
  for (const auto& p : root.primitives) tiles.insert(p.tile);
  EXPECT_EQ(tiles, (std::set<std::string>{"0_0", "0_1", "1_0", "1_1"}));
  EXPECT_LT(root.faces(), 4u * 48 * 48 * 2 / 16);
}

std::set<Key> keys_of(const std::vector<Eigen::Vector3f>& points) {
  std::set<Key> out;
  for (const auto& p : points) out.insert({p.x(), p.y(), p.z()});
  return out;
}

std::set<Key> borders(const LodMesh& mesh, const std::string& tile) { return keys_of(tile_border_positions(mesh, tile)); }

void expect_borders_kept(CoarseAtlas atlas) {
  const Scene2x2 s = make_scene(atlas == CoarseAtlas::rebake ? "cracks_rebake" : "cracks_halve");
  TilesetOptions options = small_options();
  options.coarse_atlas = atlas;
  build_tileset(s.input, options, graph::no_interrupter());
  // The points of the shared edge x = 1 between tiles 0_0 and 1_0 (glTF: x = 1, z in [-1, 0]).
  std::set<Key> shared;
  // The tileset's own level 0: the tile's points on the positions' grid.
  const LodMesh left0 = read_lod_glb(s.input.out_dir / "tiles" / "0_0" / "L0.glb");
  for (const auto& k : borders(left0, "0_0"))
    if (k[0] == 1.0f) shared.insert(k);
  ASSERT_EQ(shared.size(), 49u);
  const std::set<Key> border0 = borders(left0, "0_0");
  for (int level = 1; level <= 2; ++level) {
    const std::string file = "L" + std::to_string(level) + ".glb";
    const LodMesh left = read_lod_glb(s.input.out_dir / "tiles" / "0_0" / file);
    const LodMesh right = read_lod_glb(s.input.out_dir / "tiles" / "1_0" / file);
    EXPECT_LT(left.faces(), left0.faces());
    const std::set<Key> l = borders(left, "0_0"), r = borders(right, "1_0");
    EXPECT_EQ(l, border0) << "level " << level << ": the tile's border moved";
    for (const auto& k : shared) {
      EXPECT_TRUE(l.count(k)) << "level " << level;
      EXPECT_TRUE(r.count(k)) << "level " << level;
    }
  }
  const LodMesh root = read_lod_glb(s.input.out_dir / "merged" / "r.glb");
  for (const auto& k : shared) {
    EXPECT_TRUE(borders(root, "0_0").count(k));
    EXPECT_TRUE(borders(root, "1_0").count(k));
  }
}

TEST(Tileset, NeighboursStillShareTheirBorderAtEveryLevel) {
  expect_borders_kept(CoarseAtlas::rebake);
  expect_borders_kept(CoarseAtlas::halve);
}

TEST(Tileset, ContentsAreYUpAndPagesHalvePerLevel) {
  for (const CoarseAtlas atlas : {CoarseAtlas::rebake, CoarseAtlas::halve}) {
    const bool halve = atlas == CoarseAtlas::halve;
    const Scene2x2 s = make_scene(halve ? "yup_halve" : "yup_rebake");
    TilesetOptions options = small_options();
    options.coarse_atlas = atlas;
    build_tileset(s.input, options, graph::no_interrupter());
    const LodMesh l1 = read_lod_glb(s.input.out_dir / "tiles" / "1_1" / "L1.glb");
    ASSERT_EQ(l1.pages.size(), 1u);
    EXPECT_EQ(page_mime_type(l1.pages[0]), "image/jpeg");
    if (halve) {
      EXPECT_EQ(page_size(l1.pages[0]).width, 32);
      EXPECT_EQ(page_size(l1.pages[0]).height, 32);
    }
    // Every vertex of tile 1_1 lies over scene cell [1, 2] x [1, 2]: glTF x in [1, 2], z in [-2, -1], y its height.
    for (const auto& p : l1.primitives)
      for (const auto& v : p.positions) {
        EXPECT_GE(v.x(), 1.0f);
        EXPECT_LE(v.x(), 2.0f);
        EXPECT_GE(v.z(), -2.0f);
        EXPECT_LE(v.z(), -1.0f);
        // Positions on the 2^-10 m grid: x and z within half a step, so the height within a few.
        EXPECT_NEAR(v.y(), height(v.x(), -v.z()), 3 * position_grid_step(TilesetOptions().position_step));
      }
  }
}

// Level 0 of the tileset is the tile's .glb re-encoded: the same faces, positions within half a
// grid step, and JPEG pages that decode to the PNG's size and (where faces cover them) colours.
TEST(Tileset, LevelZeroIsTheTileWithJpegPagesAndQuantizedGeometry) {
  // One tile with a smooth page, as photos give.
  Scene2x2 s;
  s.out = fresh_dir("level0");
  const fs::path dir = s.out / "tiles" / "0_0";
  fs::create_directories(dir);
  write_lod_glb(grid_tile("0_0", 0, 0, 48, dir, [](int i, int j, int c) { return static_cast<std::uint8_t>(2 * i + j + 30 * c); }),
                dir / "0_0.glb");
  s.input.tiles.push_back({"0_0", dir / "0_0.glb"});
  s.input.out_dir = s.out / "3dtiles";
  build_tileset(s.input, small_options(), graph::no_interrupter());
  const LodMesh bake = read_lod_glb(s.input.tiles[0].glb);
  const LodMesh level0 = read_lod_glb(s.input.out_dir / "tiles" / "0_0" / "L0.glb");
  ASSERT_EQ(level0.primitives.size(), 1u);
  const LodPrimitive &a = bake.primitives[0], &b = level0.primitives[0];
  ASSERT_EQ(b.positions.size(), a.positions.size());
  ASSERT_EQ(b.indices, a.indices);
  const double half_step = 0.5 * position_grid_step(TilesetOptions().position_step);
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_LE((b.positions[i] - a.positions[i]).cwiseAbs().maxCoeff(), half_step + 1e-7) << i;
    EXPECT_LE((b.texcoords[i] - a.texcoords[i]).cwiseAbs().maxCoeff(), 0.5 / 65535 + 1e-7) << i;
    EXPECT_EQ(b.views[i], a.views[i]) << i;
  }
  ASSERT_EQ(level0.pages.size(), 1u);
  EXPECT_EQ(page_mime_type(level0.pages[0]), "image/jpeg");
  const DecodedPage png = decode_page(bake.pages[0]), jpeg = decode_page(level0.pages[0]);
  ASSERT_EQ(jpeg.width, png.width);
  ASSERT_EQ(jpeg.height, png.height);
  int worst = 0;
  for (std::size_t k = 0; k < png.srgb8.size(); ++k) worst = std::max(worst, std::abs(int{png.srgb8[k]} - int{jpeg.srgb8[k]}));
  EXPECT_LE(worst, 4);
  EXPECT_GT(file_bytes(s.input.tiles[0].glb).size(), file_bytes(s.input.out_dir / "tiles" / "0_0" / "L0.glb").size());
}

// With jpeg_quality 0, float geometry and normals, level 0 holds the tile's own pages, positions and normals.
TEST(Tileset, LevelZeroKeepsPngPagesAndFloatsWhenAsked) {
  const Scene2x2 s = make_scene("level0_as_is");
  TilesetOptions options = small_options();
  options.jpeg_quality = 0;
  options.geometry = GeometryCoding::floats;
  options.unlit = false;
  build_tileset(s.input, options, graph::no_interrupter());
  const LodMesh bake = read_lod_glb(s.input.tiles[0].glb);
  const LodMesh level0 = read_lod_glb(s.input.out_dir / "tiles" / "0_0" / "L0.glb");
  EXPECT_EQ(level0.pages, bake.pages);
  ASSERT_EQ(level0.primitives.size(), 1u);
  EXPECT_EQ(level0.primitives[0].positions, bake.primitives[0].positions);
  EXPECT_EQ(level0.primitives[0].normals, bake.primitives[0].normals);
  EXPECT_TRUE(load_model(s.input.out_dir / "tiles" / "0_0" / "L0.glb").extensionsUsed.empty());
}

// Quantized positions: two tiles that share a point decode it to the same float, whether a tile
// fits 16-bit steps or, wider than 65535 steps, keeps floats on the same grid; the origin
// (translation) survives in double.
TEST(LodMesh, QuantizedPositionsShareOneGridAcrossTiles) {
  const fs::path dir = fresh_dir("quantized_grid");
  LodMesh mesh;
  mesh.translation = Eigen::Vector3d(500000.25, 30.5, -4200000.125);
  const Eigen::Vector3f shared(10.123456f, 2.345678f, -7.654321f);
  for (const double width : {20.0, 100.0}) {  // 100 m at 2^-10 m is more than 65535 steps
    LodPrimitive p;
    p.tile = width < 50 ? "narrow" : "wide";
    p.positions = {shared, shared + Eigen::Vector3f(static_cast<float>(width), 0, 0), shared + Eigen::Vector3f(0, 0, 1.5f)};
    p.normals.assign(3, Eigen::Vector3f(0, 1, 0));
    p.views = {0, 1, -1};
    p.indices = {0, 1, 2};
    mesh.primitives.push_back(p);
  }
  LodEncoding encoding;
  encoding.geometry = GeometryCoding::quantized;
  write_lod_glb(mesh, dir / "q.glb", encoding);
  const LodMesh back = read_lod_glb(dir / "q.glb");
  EXPECT_EQ(back.translation, mesh.translation);
  ASSERT_EQ(back.primitives.size(), 2u);
  EXPECT_EQ(back.primitives[0].positions[0], back.primitives[1].positions[0]);
  const double half_step = 0.5 * position_grid_step(encoding.position_step);
  for (const auto& p : back.primitives) {
    EXPECT_LE((p.positions[0] - shared).cwiseAbs().maxCoeff(), half_step + 1e-6);
    EXPECT_EQ(p.views, (std::vector<float>{0, 1, -1}));
  }
  // The narrow tile's positions are 16-bit, the wide one's floats.
  const tinygltf::Model model = load_model(dir / "q.glb");
  int shorts = 0, floats = 0;
  for (const auto& m : model.meshes)
    for (const auto& prim : m.primitives) {
      const int type = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("POSITION"))).componentType;
      (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? shorts : floats) += 1;
    }
  EXPECT_EQ(shorts, 1);
  EXPECT_EQ(floats, 1);
  EXPECT_EQ(position_grid_step(0.001), std::exp2(-10.0));
  EXPECT_EQ(position_grid_step(0.25), 0.25);
}

// A primitive with more vertices than 16-bit indices address is written as several that each
// use at most 65535, with 16-bit indices; together they hold the same triangles.
TEST(LodMesh, QuantizedPrimitiveOverSixtyFiveThousandVerticesIsSplit) {
  const fs::path dir = fresh_dir("quantized_split");
  constexpr int n = 300;  // 301^2 vertices
  LodPrimitive p;
  p.tile = "big";
  p.page = 0;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      // On the 2^-10 m grid, so positions come back exactly.
      p.positions.emplace_back(static_cast<float>(i * 0.0625), static_cast<float>((i + j) % 7 * 0.125), static_cast<float>(-j * 0.0625));
      p.normals.emplace_back(0.0f, 1.0f, 0.0f);
      p.texcoords.emplace_back(static_cast<float>(i) / n, static_cast<float>(j) / n);
      p.views.push_back(static_cast<float>(i % 5));
    }
  const auto at = [](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (auto v : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)}) p.indices.push_back(v);
  LodMesh mesh;
  mesh.primitives.push_back(p);
  mesh.pages.push_back(grid_tile("page", 0, 0, 1, dir).pages[0]);
  LodEncoding encoding;
  encoding.geometry = GeometryCoding::quantized;
  write_lod_glb(mesh, dir / "big.glb", encoding);
  const tinygltf::Model model = load_model(dir / "big.glb");
  expect_valid_quantized_gltf(model, dir / "big.glb", false);
  const LodMesh back = read_lod_glb(dir / "big.glb");
  ASSERT_GE(back.primitives.size(), 2u);
  using Corner = std::array<float, 6>;  // position, texture coordinates and view
  const auto triangles = [](const LodPrimitive& q, std::multiset<std::array<Corner, 3>>& out) {
    for (std::size_t f = 0; f < q.indices.size(); f += 3) {
      std::array<Corner, 3> t;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = q.indices[f + static_cast<std::size_t>(k)];
        t[static_cast<std::size_t>(k)] = {q.positions[v].x(), q.positions[v].y(), q.positions[v].z(),
                                          std::round(q.texcoords[v].x() * 65535.0f), std::round(q.texcoords[v].y() * 65535.0f), q.views[v]};
      }
      out.insert(t);
    }
  };
  std::multiset<std::array<Corner, 3>> expected, got;
  triangles(p, expected);
  for (const auto& q : back.primitives) {
    EXPECT_LE(q.positions.size(), 65535u);
    EXPECT_EQ(q.page, 0);
    triangles(q, got);
  }
  EXPECT_EQ(got, expected);
}

// Lit (unlit false): byte normals that come back within their rounding; unlit, none are written
// and reading gives the faces' normals.
TEST(LodMesh, NormalsAreBytesOrComputedWhenUnlit) {
  const fs::path dir = fresh_dir("normals");
  LodMesh mesh;
  LodPrimitive p;
  p.tile = "t";
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};  // glTF frame: a horizontal face, normal +y
  p.normals = {Eigen::Vector3f(0.6f, 0.8f, 0), Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0.8f, 0.6f)};
  p.views = {0, 0, 0};
  p.indices = {0, 1, 2};
  mesh.primitives.push_back(p);
  LodEncoding lit;
  lit.geometry = GeometryCoding::quantized;
  write_lod_glb(mesh, dir / "lit.glb", lit);
  const LodMesh back = read_lod_glb(dir / "lit.glb");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_GT(back.primitives[0].normals[i].dot(p.normals[i]), 0.9999f) << i;
  LodEncoding unlit = lit;
  unlit.normals = false;
  write_lod_glb(mesh, dir / "unlit.glb", unlit);
  EXPECT_EQ(load_model(dir / "unlit.glb").meshes[0].primitives[0].attributes.count("NORMAL"), 0u);
  const LodMesh computed = read_lod_glb(dir / "unlit.glb");
  for (const auto& n : computed.primitives[0].normals) EXPECT_GT(n.y(), 0.9999f);
}

TEST(PageResample, HalvingAveragesEachBlockInLinearLight) {
  // A 3 x 2 grey page: a black-and-white 2 x 2 block, then an odd column of two equal texels.
  const fs::path dir = fresh_dir("halve");
  const std::vector<std::uint8_t> codes = {0, 255, 100, 255, 0, 100};
  std::vector<std::uint8_t> texels;
  for (const std::uint8_t c : codes) texels.insert(texels.end(), {c, c, c});
  scene::write_srgb8_image(dir / "page.png", 3, 2, 3, texels);
  const std::vector<std::uint8_t> halved = halve_page(file_bytes(dir / "page.png"), 1, 0);
  ASSERT_EQ(page_mime_type(halved), "image/png");
  ASSERT_EQ(page_size(halved).width, 2);
  ASSERT_EQ(page_size(halved).height, 1);
  std::ofstream(dir / "halved.png", std::ios::binary).write(reinterpret_cast<const char*>(halved.data()),
                                                            static_cast<std::streamsize>(halved.size()));
  const scene::ImageRegion out = scene::ImageStore().read_rgb(dir / "halved.png");
  // Half of the light (an average of the sRGB codes would give code 128, 0.216 in linear light).
  EXPECT_NEAR(out.pixel(0, 0)[0], 0.5f, 0.005f);
  EXPECT_NEAR(out.pixel(1, 0)[1], scene::srgb_to_linear(100.0f / 255.0f), 0.002f);
}

TEST(Tileset, RerunRebuildsOnlyWhatChanged) {
  Scene2x2 s = make_scene("rerun");
  const TilesetResult first = build_tileset(s.input, small_options(), graph::no_interrupter());
  EXPECT_EQ(first.reused, 0u);
  EXPECT_EQ(first.built, 4u * 3 + 1);
  const auto root_before = file_bytes(s.input.out_dir / "merged" / "r.glb");
  const TilesetResult again = build_tileset(s.input, small_options(), graph::no_interrupter());
  EXPECT_EQ(again.built, 0u);
  EXPECT_EQ(again.reused, 4u * 3 + 1);
  // One tile rebaked with different content: its levels and the root are rebuilt, nothing else.
  const fs::path dir = s.out / "tiles" / "1_0";
  write_lod_glb(grid_tile("1_0-changed", 1, 0, 40, dir), s.input.tiles[1].glb);
  const auto other_before = file_bytes(s.input.out_dir / "tiles" / "0_0" / "L1.glb");
  const TilesetResult changed = build_tileset(s.input, small_options(), graph::no_interrupter());
  EXPECT_EQ(changed.built, 3u + 1);
  EXPECT_EQ(changed.reused, 3u * 3);
  EXPECT_NE(file_bytes(s.input.out_dir / "merged" / "r.glb"), root_before);
  EXPECT_EQ(file_bytes(s.input.out_dir / "tiles" / "0_0" / "L1.glb"), other_before);
  // A damaged content is noticed and rebuilt, not reused: that tile's chain is built again, to the
  // same bytes, so the root above it (keyed by what it was built from) stays.
  const fs::path damaged = s.input.out_dir / "tiles" / "0_0" / "L2.glb";
  const auto intact = file_bytes(damaged);
  {
    std::ofstream damage(damaged, std::ios::binary | std::ios::app);
    damage << "x";
  }
  const TilesetResult repaired = build_tileset(s.input, small_options(), graph::no_interrupter());
  EXPECT_EQ(repaired.built, 3u);
  EXPECT_EQ(file_bytes(damaged), intact);
  EXPECT_EQ(file_bytes(s.input.out_dir / "tiles" / "0_0" / "L1.glb"), other_before);
}

// Every regular file below `dir`, relative and '/'-separated.
std::set<std::string> files_below(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) out.insert(fs::relative(entry.path(), dir).generic_string());
  return out;
}

void collect_content_uris(const nlohmann::json& node, std::set<std::string>& uris) {
  uris.insert(node.at("content").at("uri").get<std::string>());
  if (node.contains("children"))
    for (const auto& child : node.at("children")) collect_content_uris(child, uris);
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

TEST(Tileset, RerunRemovesTheContentsItNoLongerReferencesAndKeepsUsersFiles) {
  Scene2x2 s = make_scene("stale");
  build_tileset(s.input, small_options(), graph::no_interrupter());
  const fs::path dir = s.input.out_dir;
  ASSERT_TRUE(fs::exists(dir / "tiles" / "1_1" / "L2.glb"));
  // Files that are not the node's: they must survive whatever the rerun drops.
  write_text(dir / "NOTES.txt", "user");
  write_text(dir / "tiles" / "0_0" / "L1.glb.bak", "user");
  write_text(dir / "merged" / "readme.txt", "user");
  // The node's own names that no tileset references: a merged node of a grid the scene once had,
  // and the temporary of a level write a killed run left.
  fs::copy_file(dir / "merged" / "r.glb", dir / "merged" / "r3.glb");
  write_text(dir / "tiles" / "0_0" / "L2.tmp999_0.glb", "partial");

  // The rerun drops tile 1_1 and, with min_faces above level 1's 1152 faces, every level 2.
  s.input.tiles.pop_back();
  TilesetOptions fewer = small_options();
  fewer.min_faces = 2000;
  const TilesetResult rerun = build_tileset(s.input, fewer, graph::no_interrupter());

  const std::set<std::string> expected = {
      "build.json",       "tileset.json",         "NOTES.txt",        "merged/r.glb",     "merged/readme.txt",
      "tiles/0_0/L0.glb", "tiles/0_0/L1.glb",     "tiles/0_0/L1.glb.bak", "tiles/0_1/L0.glb", "tiles/0_1/L1.glb",
      "tiles/1_0/L0.glb", "tiles/1_0/L1.glb"};
  EXPECT_EQ(files_below(dir), expected);
  EXPECT_EQ(rerun.removed, 3u + 3 + 2);  // three L2, 1_1's L0, L1 and L2, r3 and the temporary
  EXPECT_FALSE(fs::exists(dir / "tiles" / "1_1"));  // emptied by the rerun, so removed
  // Every file the node owns is referenced by the new tileset.json, and every reference exists.
  std::set<std::string> uris;
  collect_content_uris(read_json(dir / "tileset.json").at("root"), uris);
  for (const std::string& file : files_below(dir))
    if (is_tileset_content_name(file)) {
      EXPECT_TRUE(uris.count(file)) << file << " is not referenced";
    }
  for (const std::string& uri : uris) EXPECT_TRUE(fs::is_regular_file(dir / uri)) << uri;
  EXPECT_EQ(uris.size(), 3u * 2 + 1);  // three tiles with levels 0 and 1, one merged root
}

TEST(Tileset, FailedRerunLeavesThePreviousTilesetWhole) {
  Scene2x2 s = make_scene("stale_failed");
  build_tileset(s.input, small_options(), graph::no_interrupter());
  const fs::path dir = s.input.out_dir;
  const auto before = files_below(dir);
  { std::ofstream(s.input.tiles[3].glb, std::ios::trunc) << "not a glb"; }
  TilesetOptions fewer = small_options();
  fewer.min_faces = 2000;
  EXPECT_THROW(build_tileset(s.input, fewer, graph::no_interrupter()), std::runtime_error);
  // Nothing was removed: the old tileset.json still finds every content it references.
  EXPECT_EQ(files_below(dir), before);
  std::set<std::string> uris;
  collect_content_uris(read_json(dir / "tileset.json").at("root"), uris);
  for (const std::string& uri : uris) EXPECT_TRUE(fs::is_regular_file(dir / uri)) << uri;
}

TEST(Tileset, OwnContentNamesAreOnlyTheNamesItWrites) {
  EXPECT_TRUE(is_tileset_content_name("tiles/0_0/L1.glb"));
  EXPECT_TRUE(is_tileset_content_name("tiles/a-b.c/L12.glb"));
  EXPECT_TRUE(is_tileset_content_name("merged/r.glb"));
  EXPECT_TRUE(is_tileset_content_name("merged/r0312.glb"));
  EXPECT_TRUE(is_tileset_content_name("merged/r01.tmp4_7.glb"));
  EXPECT_TRUE(is_tileset_content_name("tiles/0_0/L0.glb"));
  EXPECT_FALSE(is_tileset_content_name("tiles/0_0/L01.glb"));
  EXPECT_FALSE(is_tileset_content_name("tiles/0_0/L1.glb.bak"));
  EXPECT_FALSE(is_tileset_content_name("tiles/0_0/l1.glb"));
  EXPECT_FALSE(is_tileset_content_name("tiles/L1.glb"));
  EXPECT_FALSE(is_tileset_content_name("tiles/0_0/sub/L1.glb"));
  EXPECT_FALSE(is_tileset_content_name("merged/r4.glb"));
  EXPECT_FALSE(is_tileset_content_name("merged/root.glb"));
  EXPECT_FALSE(is_tileset_content_name("L1.glb"));
  EXPECT_FALSE(is_tileset_content_name("tileset.json"));
  EXPECT_FALSE(is_tileset_content_name("build.json"));
}

TEST(Tileset, SameFilesWithOneAndTwoThreads) {
  std::map<std::string, std::vector<std::uint8_t>> results[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const Scene2x2 s = make_scene("threads" + std::to_string(threads));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena arena(threads);
    arena.execute([&] { build_tileset(s.input, small_options(), graph::no_interrupter()); });
    for (const auto& entry : fs::recursive_directory_iterator(s.input.out_dir))
      if (entry.is_regular_file())
        results[threads - 1][fs::relative(entry.path(), s.input.out_dir).generic_string()] = file_bytes(entry.path());
  }
  ASSERT_EQ(results[0].size(), results[1].size());
  for (const auto& [name, bytes] : results[0]) EXPECT_EQ(bytes, results[1].at(name)) << name;
}

TEST(Tileset, GeoreferencedRootTransformIsEnuToEcef) {
  Scene2x2 s = make_scene("georef");
  s.input.root_transform = scene::enu_to_ecef({50.0, 10.0, 100.0});
  const nlohmann::json tileset = read_json(build_tileset(s.input, small_options(), graph::no_interrupter()).tileset_json);
  const auto& m = tileset.at("root").at("transform");
  ASSERT_EQ(m.size(), 16u);
  // Column-major: the translation is the ECEF position of 50 N 10 E, 100 m above the ellipsoid,
  // evaluated separately from the WGS84 formulas (a = 6378137, 1/f = 298.257223563).
  EXPECT_NEAR(m[12].get<double>(), 4045519.7076, 1e-3);
  EXPECT_NEAR(m[13].get<double>(), 713334.2754, 1e-3);
  EXPECT_NEAR(m[14].get<double>(), 4862865.6422, 1e-3);
  // Up (third column) points along the ellipsoid normal.
  EXPECT_NEAR(m[10].get<double>(), std::sin(50.0 * M_PI / 180.0), 1e-12);
  EXPECT_EQ(m[15].get<double>(), 1.0);
}

TEST(Tileset, UnreadableTileGlbIsAnErrorNamingTheFile) {
  Scene2x2 s = make_scene("broken");
  { std::ofstream(s.input.tiles[2].glb, std::ios::trunc) << "not a glb"; }
  try {
    build_tileset(s.input, small_options(), graph::no_interrupter());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(s.input.tiles[2].glb.string()));
  }
  EXPECT_FALSE(fs::exists(s.input.out_dir / "tileset.json"));
}

// The faces of a tile's primitive split into charts of block x block quads, as Bake's atlas cuts
// a tile: each chart has its own copies of the vertices on its edges, so the seams are open edges
// of the primitive although the surface is closed there.
LodMesh split_into_charts(LodMesh mesh, int n, int block) {
  LodPrimitive& p = mesh.primitives.at(0);
  LodPrimitive split = p;
  split.positions.clear();
  split.normals.clear();
  split.texcoords.clear();
  split.views.clear();
  split.indices.clear();
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> copy_of;  // (vertex, chart) -> split vertex
  for (std::size_t f = 0; f < p.faces(); ++f) {
    const int quad = static_cast<int>(f / 2);
    const int chart = (quad % n) / block + 1000 * ((quad / n) / block);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = p.indices[3 * f + k];
      auto [it, fresh] = copy_of.emplace(std::make_pair(v, chart), static_cast<std::uint32_t>(split.positions.size()));
      if (fresh) {
        split.positions.push_back(p.positions[v]);
        split.normals.push_back(p.normals[v]);
        split.texcoords.push_back(p.texcoords[v]);
        split.views.push_back(p.views[v]);
      }
      split.indices.push_back(it->second);
    }
  }
  p = std::move(split);
  return mesh;
}

TEST(Rebake, ChartSeamsDoNotHoldTheSimplifierBack) {
  const fs::path dir = fresh_dir("seams");
  // 48 x 48 quads in charts of 2 x 2, as small as the patches of a busy roof: meshoptimizer keeps
  // every vertex where charts meet.
  const LodMesh tile = split_into_charts(grid_tile("0_0", 0, 0, 48, dir), 48, 2);
  const std::size_t faces = tile.faces();
  ASSERT_EQ(faces, 48u * 48 * 2);
  const SimplifyResult halved = simplify_level(tile, 0.25);
  RebakeOptions options;
  options.keep = 0.25;
  const SimplifyResult rebaked = rebake_coarser_level(tile, options).value();
  EXPECT_GT(halved.mesh.faces(), faces * 35 / 100) << "halve no longer keeps chart seams: this test needs a new reference";
  EXPECT_LE(rebaked.mesh.faces(), faces * 27 / 100);
  EXPECT_GT(rebaked.mesh.faces(), faces * 15 / 100);
  // Only the seams went: the tile's outer border is where it was.
  EXPECT_EQ(borders(rebaked.mesh, "0_0"), borders(tile, "0_0"));
  // A step that keeps more than max_kept of the faces is refused before it is baked.
  options.max_kept = 0.2;
  EXPECT_FALSE(rebake_coarser_level(tile, options).has_value());
  options.max_kept = 0.3;
  EXPECT_TRUE(rebake_coarser_level(tile, options).has_value());
}

TEST(Rebake, CoarserTextureIsTheFinerOneAtTheSameSurfacePoint) {
  const fs::path dir = fresh_dir("rebake_colour");
  // Red rises with the page's x and green with its y; grid_tile maps the page linearly onto the
  // tile, so the colour at a surface point is known from where the point is.
  const auto code = [](double t) { return std::clamp(20.0 + 215.0 * t, 0.0, 255.0); };
  const TexelCode gradient = [&](int i, int j, int c) -> std::uint8_t {
    if (c == 2) return 90;
    return static_cast<std::uint8_t>(std::lround(code(((c == 0 ? i : j) + 0.5) / 64.0)));
  };
  const LodMesh tile = split_into_charts(grid_tile("0_0", 0, 0, 48, dir, gradient), 48, 8);
  RebakeOptions options;
  options.keep = 0.25;
  options.jpeg_quality = 0;  // PNG: no coding error in the comparison
  const SimplifyResult coarse = rebake_coarser_level(tile, options).value();
  ASSERT_FALSE(coarse.mesh.pages.empty());
  std::vector<DecodedPage> pages;
  for (const auto& page : coarse.mesh.pages) pages.push_back(decode_page(page));
  std::size_t checked = 0;
  double worst = 0;
  for (const auto& p : coarse.mesh.primitives) {
    ASSERT_GE(p.page, 0);
    const DecodedPage& page = pages[static_cast<std::size_t>(p.page)];
    for (std::size_t f = 0; f < p.faces(); ++f) {
      Eigen::Vector3f centre = Eigen::Vector3f::Zero();
      Eigen::Vector2f uv = Eigen::Vector2f::Zero();
      for (int k = 0; k < 3; ++k) {
        centre += p.positions[p.indices[3 * f + k]] / 3.0f;
        uv += p.texcoords[p.indices[3 * f + k]] / 3.0f;
      }
      const int i = std::clamp(static_cast<int>(uv.x() * static_cast<float>(page.width)), 0, page.width - 1);
      const int j = std::clamp(static_cast<int>(uv.y() * static_cast<float>(page.height)), 0, page.height - 1);
      const std::uint8_t* texel = &page.srgb8[(static_cast<std::size_t>(j) * page.width + i) * 3];
      // The finer page's (u, v) at this point: u = x, v = 1 - y (scene y = -glTF z).
      const double u = centre.x(), v = 1.0 + centre.z();
      worst = std::max({worst, std::abs(texel[0] - code(u)), std::abs(texel[1] - code(v)), std::abs(texel[2] - 90.0)});
      ++checked;
    }
  }
  EXPECT_EQ(checked, coarse.mesh.faces());
  // A texel spans 1/32 of the tile, 6.7 codes of the gradient: the centroid's texel is within one.
  EXPECT_LE(worst, 9.0);
}

}  // namespace
}  // namespace utx::nodes::tileset
