#include "nodes/vertex_adjust/pinned_vertices.h"

namespace utx::nodes {

std::vector<std::uint8_t> vertices_near_other_tiles(const scene::TriangleMesh& mesh, const std::vector<scene::Tile>& tiles,
                                                    const std::string& tile_id, double margin) {
  std::vector<std::uint8_t> shared(mesh.num_vertices(), 0);
  for (const scene::Tile& other : tiles) {
    if (other.id == tile_id || other.box.empty()) continue;
    for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
      if (p.x() >= other.box.min.x() - margin && p.x() <= other.box.max.x() + margin &&
          p.y() >= other.box.min.y() - margin && p.y() <= other.box.max.y() + margin)
        shared[v] = 1;
    }
  }
  return shared;
}

std::size_t pin_vertices(const std::vector<std::uint8_t>& pinned, TexturePatches& patches) {
  std::size_t added = 0;
  for (TexturePatch& patch : patches.patches)
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      if (pinned[patch.vertices[i]] && !patch.boundary[i]) {
        patch.boundary[i] = 1;
        ++added;
      }
  return added;
}

}  // namespace utx::nodes
