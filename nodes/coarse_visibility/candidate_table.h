#pragma once
// Collects per-view visibility results and turns them into the compressed per-face and per-vertex
// tables of Candidates. Views are processed in parallel, each into its own ViewResult; assembly
// walks them in ascending view order, so the output never depends on thread scheduling.

#include <cstdint>
#include <vector>

#include "nodes/common/candidates.h"

namespace utx::nodes {

struct ViewResult {
  std::uint32_t view = 0;                            // index into Scene::views
  std::vector<std::uint32_t> faces;                  // in any order
  std::vector<Candidate> entries;                    // aligned with faces
  std::vector<std::uint32_t> vertices;               // vertices that see this view, in any order
};

// `results` sorted by view index (ascending).
Candidates assemble_candidates(std::size_t num_faces, std::size_t num_vertices, const std::vector<ViewResult>& results);

// Sorted, unique view indices of a tile.
std::vector<std::uint32_t> sorted_views(std::vector<std::uint32_t> views);

}  // namespace utx::nodes
