#pragma once
// The two packets the executor feeds into every texturing pipeline: the scene (global source
// "scene") and one tile (per-tile source "tile").

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "graph/packet.h"
#include "scene/image_store.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes {

struct SceneContext {
  std::shared_ptr<const scene::Scene> scene;
  std::shared_ptr<const scene::ImageStore> images;
  std::filesystem::path global_dir;  // where global products (depth maps, SceneIndex) are kept: OUT/global
  std::filesystem::path out_dir;     // OUT: tiles are in OUT/tiles/<id>/, after-tiles nodes write beside them
};

struct TileInput {
  std::string id;
  const scene::Tile* tile = nullptr;       // points into SceneContext::scene
  std::shared_ptr<const scene::TriangleMesh> mesh;
  std::vector<std::uint32_t> views;        // indices into Scene::views assigned to this tile
  std::filesystem::path output_dir;        // OUT/tiles/<id>; Bake writes here atomically
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::SceneContext, "Scene");
UTX_PORT_TYPE(utx::nodes::TileInput, "Tile");
