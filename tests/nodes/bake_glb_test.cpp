// The .glb parses back with tinygltf (an independent reader) and agrees with the OBJ: the same
// faces in the same order, +Y up where the scene (and the OBJ) is +Z up, texture coordinates with
// v flipped, PNG pages embedded, and the photo of every vertex in _VIEW.

#include <cstring>
#include <fstream>

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "bake_test_scene.h"
#include "graph/harness.h"
#include "nodes/bake/baked_tile.h"
#include "nodes/bake/register.h"
#include "scene/image_store.h"

namespace utx {
namespace {

// Keeps the embedded bytes undecoded; the test checks they are PNG.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void*) {
  image->image.assign(bytes, bytes + size);
  return true;
}

template <class T>
std::vector<T> read_accessor(const tinygltf::Model& model, int index, int components) {
  const tinygltf::Accessor& a = model.accessors.at(static_cast<std::size_t>(index));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const std::size_t bytes = a.count * components * sizeof(T);
  EXPECT_LE(a.byteOffset + bytes, view.byteLength);
  EXPECT_LE(view.byteOffset + view.byteLength, buffer.data.size());
  std::vector<T> out(a.count * components);
  std::memcpy(out.data(), buffer.data.data() + view.byteOffset + a.byteOffset, bytes);
  return out;
}

// Two photos of a plane, a labeling that splits it between them and leaves every 17th face
// without a photo, baked with `params` into ROOT/tiles/g.
struct BakedPlane {
  std::filesystem::path root;
  nodes::BakedTile result;
};

BakedPlane bake_plane(const std::string& name, const std::vector<std::pair<std::string, nlohmann::json>>& params,
                      std::filesystem::path root = {}, const scene::Tile* scene_tile = nullptr) {
  if (root.empty()) root = bake_test::fresh_dir(name);
  auto sc = std::make_shared<scene::Scene>();
  for (int v = 0; v < 2; ++v) {
    scene::View view;
    view.name = "v" + std::to_string(v) + ".png";
    view.image_path = root / view.name;
    view.camera = bake_test::camera_at({0.3 * v, 0, 0}, 96, 64, 80);
    bake_test::render_photo(view.camera, 3, view.image_path);
    sc->views.push_back(view);
  }
  auto mesh = std::make_shared<scene::TriangleMesh>(bake_test::plane_grid(10, 6, -1, 1, -0.6, 0.6, 3));
  nodes::Labeling labeling;
  for (std::size_t f = 0; f < mesh->num_faces(); ++f)
    labeling.face_view.push_back(f % 17 == 0 ? nodes::kNoView : (mesh->face_centroid(f).x() < 0.1 ? 0 : 1));
  const auto patches = bake_test::patches_for(*mesh, labeling, [](const Eigen::Vector3f&) {
    return Eigen::Vector3f(0.01f, 0.0f, 0.0f);
  });
  nodes::TileInput tile;
  tile.id = "g";
  tile.tile = scene_tile;
  tile.mesh = mesh;
  tile.output_dir = root / "tiles" / "g";
  graph::Registry registry;
  nodes::register_bake(registry);
  graph::NodeHarness h(registry, "Bake");
  for (const auto& [key, value] : params) h.param(key, value);
  h.input("scene", nodes::SceneContext{sc, std::make_shared<scene::ImageStore>(), root})
      .input("tile", tile)
      .input("labeling", labeling)
      .input("patches", patches);
  h.run();
  return {root, h.output<nodes::BakedTile>("result")};
}

std::string file_start(const std::filesystem::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(n, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(n));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

const std::string kJpegStart = "\xFF\xD8\xFF";

TEST(BakeGlb, JpegPagesAreWrittenEmbeddedAsImageJpegAndNamedByTheMtl) {
  const BakedPlane baked = bake_plane("glb_jpeg", {{"page_format", "jpeg"}, {"jpeg_quality", 80}});
  const nodes::BakedTile& result = baked.result;
  ASSERT_GE(result.pages, 1u);
  ASSERT_EQ(result.page_paths.size(), result.pages);
  for (const auto& page : result.page_paths) {
    EXPECT_EQ(page.extension(), ".jpg");
    EXPECT_EQ(file_start(page, 3), kJpegStart) << page;
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(page).replace_extension(".png"))) << page;
    const scene::ImageInfo info = scene::ImageStore().info(page);
    EXPECT_GT(info.width, 0);
  }
  const auto obj = bake_test::read_obj(result.obj_path);
  ASSERT_FALSE(obj.material_maps.empty());
  for (const auto& [material, file] : obj.material_maps) {
    EXPECT_EQ(std::filesystem::path(file).extension(), ".jpg") << material;
    EXPECT_TRUE(std::filesystem::exists(result.obj_path.parent_path() / file)) << file;
  }

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, result.glb_path.string())) << err;
  ASSERT_EQ(model.images.size(), result.pages);
  for (const auto& image : model.images) {
    EXPECT_EQ(image.mimeType, "image/jpeg");
    ASSERT_GE(image.image.size(), 3u);
    EXPECT_EQ(std::string(image.image.begin(), image.image.begin() + 3), kJpegStart);
  }

  // Baked again as PNG into the same folder: the JPEG pages of the first bake do not stay behind.
  const BakedPlane again = bake_plane("glb_jpeg", {{"page_format", "png"}}, baked.root);
  for (const auto& page : result.page_paths) EXPECT_FALSE(std::filesystem::exists(page)) << page;
  for (const auto& page : again.result.page_paths) EXPECT_EQ(page.extension(), ".png");
}

// A tile whose cell holds none of its faces (all of them are its neighbours' to deliver) writes
// no GLB: glTF has no valid empty mesh. Its OBJ is empty and a warning names the tile.
TEST(BakeGlb, ATileThatDeliversNoFaceWritesNoGlb) {
  scene::Tile far_cell;
  far_cell.id = "g";
  far_cell.box.extend(Eigen::Vector3d(-1, -0.6, -1));
  far_cell.box.extend(Eigen::Vector3d(1, 0.6, 1));
  far_cell.cell = scene::TileCell{5, 5, 6, 6};
  far_cell.overlap = scene::TileOverlap::Copied;
  const BakedPlane baked = bake_plane("bake_glb_empty_cell", {}, {}, &far_cell);
  EXPECT_EQ(baked.result.delivered_faces, 0u);
  EXPECT_TRUE(baked.result.glb_path.empty());
  EXPECT_FALSE(std::filesystem::exists(baked.root / "tiles" / "g" / "g.glb"));
  EXPECT_TRUE(std::filesystem::exists(baked.root / "tiles" / "g" / "g.obj"));
}

TEST(BakeGlb, ParsesBackAndMatchesTheObj) {
  // Keep an untextured face, so the grey material is checked too.
  const nodes::BakedTile result = bake_plane("glb", {{"fill_unseen", false}}).result;

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, result.glb_path.string())) << err;
  EXPECT_TRUE(err.empty()) << err;
  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.buffers.size(), 1u);
  ASSERT_EQ(model.images.size(), result.pages);
  for (const auto& image : model.images) {
    EXPECT_EQ(image.mimeType, "image/png");
    EXPECT_GE(image.bufferView, 0);
    ASSERT_GE(image.image.size(), 8u);
    EXPECT_EQ(std::memcmp(image.image.data(), "\x89PNG\r\n\x1a\n", 8), 0);
  }
  const auto& primitives = model.meshes[0].primitives;
  ASSERT_EQ(primitives.size(), result.pages + 1);  // one per page, one untextured

  const auto obj = bake_test::read_obj(result.obj_path);
  std::size_t obj_face = 0;
  for (const auto& prim : primitives) {
    EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
    ASSERT_TRUE(prim.attributes.count("POSITION"));
    ASSERT_TRUE(prim.attributes.count("NORMAL"));
    const auto& pos_accessor = model.accessors[static_cast<std::size_t>(prim.attributes.at("POSITION"))];
    EXPECT_EQ(pos_accessor.minValues.size(), 3u);
    EXPECT_EQ(pos_accessor.maxValues.size(), 3u);
    const auto positions = read_accessor<float>(model, prim.attributes.at("POSITION"), 3);
    const auto normals = read_accessor<float>(model, prim.attributes.at("NORMAL"), 3);
    EXPECT_EQ(normals.size(), positions.size());
    // The plane lies at scene z = 3 facing +z: in glTF it is at height y = 3 facing +y.
    for (std::size_t v = 0; v < positions.size() / 3; ++v) {
      EXPECT_FLOAT_EQ(positions[v * 3 + 1], 3.0f);
      EXPECT_NEAR(normals[v * 3 + 0], 0.0f, 1e-6);
      EXPECT_NEAR(normals[v * 3 + 1], 1.0f, 1e-6);
      EXPECT_NEAR(normals[v * 3 + 2], 0.0f, 1e-6);
    }
    ASSERT_TRUE(prim.attributes.count("_VIEW"));
    const auto views = read_accessor<float>(model, prim.attributes.at("_VIEW"), 1);
    EXPECT_EQ(views.size(), positions.size() / 3);
    const auto indices = read_accessor<std::uint32_t>(model, prim.indices, 1);
    ASSERT_EQ(indices.size() % 3, 0u);
    const bool textured = prim.attributes.count("TEXCOORD_0") > 0;
    std::vector<float> texcoords;
    const tinygltf::Material& material = model.materials.at(static_cast<std::size_t>(prim.material));
    if (textured) {
      texcoords = read_accessor<float>(model, prim.attributes.at("TEXCOORD_0"), 2);
      EXPECT_EQ(texcoords.size() / 2, positions.size() / 3);
      const int texture = material.pbrMetallicRoughness.baseColorTexture.index;
      ASSERT_GE(texture, 0);
      EXPECT_GE(model.textures.at(static_cast<std::size_t>(texture)).source, 0);
    } else {
      EXPECT_LT(material.pbrMetallicRoughness.baseColorTexture.index, 0);
    }
    for (std::size_t k = 0; k < indices.size(); ++k, obj_face += (k % 3 == 0)) {
      ASSERT_LT(indices[k] * 3, positions.size());
      ASSERT_LT(obj_face, obj.faces.size());
      const int corner = static_cast<int>(k % 3);
      // glTF (x, y, z) is the scene's (x, -z, y).
      const Eigen::Vector3f p(positions[indices[k] * 3], -positions[indices[k] * 3 + 2], positions[indices[k] * 3 + 1]);
      EXPECT_EQ(p, obj.positions[obj.faces[obj_face][corner]]) << "face " << obj_face;
      Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
      for (int c = 0; c < 3; ++c) centroid += obj.positions[obj.faces[obj_face][c]] / 3.0f;
      const float expected_view = textured ? (centroid.x() < 0.1f ? 0.0f : 1.0f) : -1.0f;
      EXPECT_EQ(views[indices[k]], expected_view) << "face " << obj_face;
      EXPECT_EQ(textured, obj.face_uv[obj_face][0] >= 0);
      if (textured) {
        const Eigen::Vector2f obj_uv = obj.texcoords[static_cast<std::size_t>(obj.face_uv[obj_face][corner])];
        EXPECT_NEAR(texcoords[indices[k] * 2], obj_uv.x(), 1e-6);
        EXPECT_NEAR(texcoords[indices[k] * 2 + 1], 1.0f - obj_uv.y(), 1e-6);  // glTF's v points down
      }
    }
  }
  EXPECT_EQ(obj_face, obj.faces.size());
}

}  // namespace
}  // namespace utx
