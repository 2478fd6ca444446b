#pragma once
// Colours for the faces no photo textures (no usable candidate view, or behind their photo's
// camera), taken from the textured surface around them: the harmonic fill of vertex colours over
// each unseen region, with the colours of the vertices it shares with textured faces as boundary
// values. On the mesh graph with unit edge weights the result is, at every unseen vertex, the mean
// of its neighbours, so it never leaves the range of the surrounding colours and continues them
// smoothly into the hole. A region that touches no textured face has nothing to take a colour from
// and is left as it was.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"

namespace utx::nodes::bake {

struct UnseenFill {
  std::vector<std::uint32_t> filled_faces;    // unseen faces that got a colour, ascending
  std::vector<std::uint32_t> isolated_faces;  // unseen faces of regions touching no textured face, ascending
  // Per tile vertex, linear RGB: the boundary colour or the solved one for the vertices of filled
  // faces, zero elsewhere.
  std::vector<Eigen::Vector3f> vertex_colour;
};

// The vertices an unseen face shares with a textured one, ascending: the ones whose colour
// fill_unseen_faces needs. `unseen` has one entry per tile face.
std::vector<std::uint32_t> unseen_region_boundary(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& unseen);

// `boundary` as returned by unseen_region_boundary, `boundary_colour` one linear RGB colour each.
// Throws std::invalid_argument when the sizes disagree with the mesh or with each other.
UnseenFill fill_unseen_faces(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& unseen,
                             const std::vector<std::uint32_t>& boundary,
                             const std::vector<Eigen::Vector3f>& boundary_colour);

}  // namespace utx::nodes::bake
