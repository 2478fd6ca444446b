#include "nodes/coarse_visibility/candidate_table.h"

#include <algorithm>
#include <numeric>

#include <tbb/parallel_for.h>

#include "nodes/common/huge_pages.h"

namespace utx::nodes {
namespace {

struct Part {
  std::uint32_t face_begin, face_end, vertex_begin, vertex_end;
};

Part part_of(const ViewResult& r, std::size_t block) {
  if (r.face_ends.empty()) return {0, 0, 0, 0};
  return {block == 0 ? 0 : r.face_ends[block - 1], r.face_ends[block], block == 0 ? 0 : r.vertex_ends[block - 1],
          r.vertex_ends[block]};
}

// Exclusive prefix sum of per-item counts stored at [1..n]: offsets[i] becomes where item i starts.
void counts_to_offsets(std::vector<std::uint32_t>& offsets) {
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
}

}  // namespace

Candidates assemble_candidates(const scene::TriangleMesh& mesh, const std::vector<FaceBlock>& blocks,
                               const std::vector<ViewResult>& results) {
  Candidates out;
  out.face_offsets.assign(mesh.num_faces() + 1, 0);
  out.vertex_offsets.assign(mesh.num_vertices() + 1, 0);
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t b) {
    for (const ViewResult& r : results) {
      const Part p = part_of(r, b);
      for (std::uint32_t i = p.face_begin; i < p.face_end; ++i) ++out.face_offsets[r.faces[i] + 1];
      for (std::uint32_t i = p.vertex_begin; i < p.vertex_end; ++i) ++out.vertex_offsets[r.vertices[i] + 1];
    }
  });
  counts_to_offsets(out.face_offsets);
  counts_to_offsets(out.vertex_offsets);
  resize_on_huge_pages(out.entries, out.face_offsets.back());
  resize_on_huge_pages(out.vertex_views, out.vertex_offsets.back());

  // Where the next entry of each face and vertex goes; a block touches only its own faces' and
  // vertices' slots, and walks the views in ascending order, which keeps every row sorted by view.
  std::vector<std::uint32_t> face_fill(out.face_offsets.begin(), out.face_offsets.end() - 1);
  std::vector<std::uint32_t> vertex_fill(out.vertex_offsets.begin(), out.vertex_offsets.end() - 1);
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t b) {
    for (const ViewResult& r : results) {
      const Part p = part_of(r, b);
      for (std::uint32_t i = p.face_begin; i < p.face_end; ++i) out.entries[face_fill[r.faces[i]]++] = r.entries[i];
      for (std::uint32_t i = p.vertex_begin; i < p.vertex_end; ++i) out.vertex_views[vertex_fill[r.vertices[i]]++] = r.view;
    }
  });
  return out;
}

std::vector<std::uint32_t> sorted_views(std::vector<std::uint32_t> views) {
  std::sort(views.begin(), views.end());
  views.erase(std::unique(views.begin(), views.end()), views.end());
  return views;
}

}  // namespace utx::nodes
