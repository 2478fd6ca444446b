#pragma once
// Which faces of a tile share an edge: the neighbourhood of the view-selection MRF.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "scene/mesh.h"

namespace utx::nodes {

struct FaceAdjacency {
  std::vector<std::uint32_t> offsets;    // num_faces + 1
  std::vector<std::uint32_t> neighbours;  // per face sorted ascending, no duplicates
  // Every adjacent pair once, first < second, sorted.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;

  std::span<const std::uint32_t> of(std::size_t f) const {
    return {neighbours.data() + offsets[f], neighbours.data() + offsets[f + 1]};
  }
};

// Faces are adjacent when they share an edge (both vertex indices). At a non-manifold edge every
// pair of its faces is adjacent.
FaceAdjacency build_face_adjacency(const scene::TriangleMesh& mesh);

}  // namespace utx::nodes
