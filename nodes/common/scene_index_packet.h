#pragma once
// The SceneIndex port type: the scene-wide occupancy index, shared read-only with every tile.

#include <memory>

#include "graph/packet.h"
#include "scene/index/scene_index.h"

namespace utx::nodes {

struct SceneIndexPacket {
  std::shared_ptr<const scene::SceneIndex> index;
  std::filesystem::path path;  // the .vdb file it was loaded from or saved to
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::SceneIndexPacket, "SceneIndex");
