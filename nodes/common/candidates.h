#pragma once
// The per-tile candidate table: for every face, the views that see it. Compressed rows (CSR) so a
// tile of a million faces and 50 views per face stays a few hundred MB at most.

#include <cstdint>
#include <span>
#include <vector>

#include "graph/packet.h"

namespace utx::nodes {

enum class PairStatus : std::uint8_t {
  Visible = 0,    // decided visible (depth test or exact ray)
  Undecided = 1,  // inside the zone of uncertainty; RayRefine turns these into Visible or drops them
};

struct Candidate {
  std::uint32_t view = 0;      // index into Scene::views
  PairStatus status = PairStatus::Visible;
  float cos_angle = 0;         // cosine between face normal and direction to the camera
  float depth = 0;             // camera-z depth of the face centroid
  float projected_area = 0;    // area of the face's projection, pixels^2
};

struct Candidates {
  std::vector<std::uint32_t> face_offsets;  // num_faces + 1; face f owns entries[face_offsets[f] .. face_offsets[f+1])
  std::vector<Candidate> entries;           // per face sorted by view index
  // Views that see each vertex (the global, tile-independent candidate set of a position).
  std::vector<std::uint32_t> vertex_offsets;  // num_vertices + 1
  std::vector<std::uint32_t> vertex_views;    // per vertex sorted ascending

  std::size_t num_faces() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  std::size_t num_vertices() const { return vertex_offsets.empty() ? 0 : vertex_offsets.size() - 1; }
  std::span<const Candidate> of_face(std::size_t f) const {
    return {entries.data() + face_offsets[f], entries.data() + face_offsets[f + 1]};
  }
  std::span<const std::uint32_t> of_vertex(std::size_t v) const {
    return {vertex_views.data() + vertex_offsets[v], vertex_views.data() + vertex_offsets[v + 1]};
  }
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::Candidates, "Candidates");
