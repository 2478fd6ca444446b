#pragma once
// Collects per-view visibility results and turns them into the compressed per-face and per-vertex
// tables of Candidates. Views are processed in parallel, each into its own ViewResult, grouped by
// the tile's face blocks; assembly runs block by block in parallel (blocks own disjoint faces and
// vertices) and walks the views in ascending order inside each block, so the output never depends
// on thread scheduling.

#include <cstdint>
#include <vector>

#include "nodes/common/candidates.h"
#include "nodes/common/view_culling.h"

namespace utx::nodes {

struct ViewResult {
  std::uint32_t view = 0;               // index into Scene::views
  std::vector<std::uint32_t> faces;     // block by block, in any order inside a block
  std::vector<Candidate> entries;       // aligned with faces
  std::vector<std::uint32_t> vertices;  // vertices that see this view, block by block
  // Where each block's part of faces and vertices ends: one entry per block of the tile, or none
  // at all when the view saw nothing of it.
  std::vector<std::uint32_t> face_ends, vertex_ends;

  void end_block() {
    face_ends.push_back(static_cast<std::uint32_t>(faces.size()));
    vertex_ends.push_back(static_cast<std::uint32_t>(vertices.size()));
  }
};

// `results` sorted by view index (ascending), each holding faces of `blocks[b].faces` and vertices
// of `blocks[b].own_vertices` in its part b.
Candidates assemble_candidates(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                               const std::vector<ViewResult>& results);

// Sorted, unique view indices of a tile.
std::vector<std::uint32_t> sorted_views(std::vector<std::uint32_t> views);

}  // namespace utx::nodes
