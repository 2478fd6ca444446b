#include "nodes/coarse_visibility/candidate_table.h"

#include <algorithm>

namespace utx::nodes {

Candidates assemble_candidates(std::size_t num_faces, std::size_t num_vertices, const std::vector<ViewResult>& results) {
  Candidates out;
  out.face_offsets.assign(num_faces + 1, 0);
  out.vertex_offsets.assign(num_vertices + 1, 0);
  for (const ViewResult& r : results) {
    for (std::uint32_t f : r.faces) ++out.face_offsets[f + 1];
    for (std::uint32_t v : r.vertices) ++out.vertex_offsets[v + 1];
  }
  for (std::size_t f = 0; f < num_faces; ++f) out.face_offsets[f + 1] += out.face_offsets[f];
  for (std::size_t v = 0; v < num_vertices; ++v) out.vertex_offsets[v + 1] += out.vertex_offsets[v];
  out.entries.resize(out.face_offsets.back());
  out.vertex_views.resize(out.vertex_offsets.back());

  std::vector<std::uint32_t> face_fill(out.face_offsets.begin(), out.face_offsets.end() - 1);
  std::vector<std::uint32_t> vertex_fill(out.vertex_offsets.begin(), out.vertex_offsets.end() - 1);
  for (const ViewResult& r : results) {
    for (std::size_t i = 0; i < r.faces.size(); ++i) out.entries[face_fill[r.faces[i]]++] = r.entries[i];
    for (std::uint32_t v : r.vertices) out.vertex_views[vertex_fill[v]++] = r.view;
  }
  return out;
}

std::vector<std::uint32_t> sorted_views(std::vector<std::uint32_t> views) {
  std::sort(views.begin(), views.end());
  views.erase(std::unique(views.begin(), views.end()), views.end());
  return views;
}

}  // namespace utx::nodes
