#include "nodes/bake/unseen_fill.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace utx::nodes::bake {
namespace {

constexpr std::uint32_t kNotInSystem = UINT32_MAX;

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t{0}); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

void check_sizes(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& unseen) {
  if (unseen.size() != mesh.num_faces())
    throw std::invalid_argument("unseen-face fill: " + std::to_string(unseen.size()) + " face flags for " +
                                std::to_string(mesh.num_faces()) + " faces");
}

// Each edge of an unseen face once, as (smaller, larger) vertex, sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> unseen_edges(const scene::TriangleMesh& mesh,
                                                                   const std::vector<std::uint8_t>& unseen) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (!unseen[f]) continue;
    const scene::Face& face = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = face[k], b = face[(k + 1) % 3];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

}  // namespace

std::vector<std::uint32_t> unseen_region_boundary(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& unseen) {
  check_sizes(mesh, unseen);
  std::vector<std::uint8_t> touches(mesh.num_vertices(), 0);  // bit 0: an unseen face, bit 1: a textured one
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (const std::uint32_t v : mesh.faces[f]) touches[v] |= unseen[f] ? 1 : 2;
  std::vector<std::uint32_t> boundary;
  for (std::uint32_t v = 0; v < touches.size(); ++v)
    if (touches[v] == 3) boundary.push_back(v);
  return boundary;
}

UnseenFill fill_unseen_faces(const scene::TriangleMesh& mesh, const std::vector<std::uint8_t>& unseen,
                             const std::vector<std::uint32_t>& boundary,
                             const std::vector<Eigen::Vector3f>& boundary_colour) {
  check_sizes(mesh, unseen);
  if (boundary_colour.size() != boundary.size())
    throw std::invalid_argument("unseen-face fill: " + std::to_string(boundary_colour.size()) + " colours for " +
                                std::to_string(boundary.size()) + " boundary vertices");
  const std::size_t num_vertices = mesh.num_vertices();
  UnseenFill out;
  out.vertex_colour.assign(num_vertices, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> known(num_vertices, 0);
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    if (boundary[k] >= num_vertices)
      throw std::invalid_argument("unseen-face fill: boundary vertex " + std::to_string(boundary[k]) +
                                  " is beyond the mesh's " + std::to_string(num_vertices) + " vertices");
    known[boundary[k]] = 1;
    out.vertex_colour[boundary[k]] = boundary_colour[k];
  }

  const auto edges = unseen_edges(mesh, unseen);
  DisjointSets regions(num_vertices);
  for (const auto& [a, b] : edges) regions.unite(a, b);
  std::vector<std::uint8_t> region_has_colour(num_vertices, 0);
  for (const std::uint32_t v : boundary) region_has_colour[regions.find(v)] = 1;

  // Unknowns: vertices of unseen faces without a colour, in regions that have one somewhere.
  std::vector<std::uint8_t> in_unseen_face(num_vertices, 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if (unseen[f])
      for (const std::uint32_t v : mesh.faces[f]) in_unseen_face[v] = 1;
  std::vector<std::uint32_t> unknown_index(num_vertices, kNotInSystem);
  std::vector<std::uint32_t> unknowns;
  for (std::uint32_t v = 0; v < num_vertices; ++v)
    if (in_unseen_face[v] && !known[v] && region_has_colour[regions.find(v)]) {
      unknown_index[v] = static_cast<std::uint32_t>(unknowns.size());
      unknowns.push_back(v);
    }

  if (!unknowns.empty()) {
    // Graph Laplacian restricted to the unknowns; known neighbours move to the right-hand side.
    // Every unknown's region holds a known vertex, so the matrix is positive definite.
    const auto n = static_cast<Eigen::Index>(unknowns.size());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(unknowns.size() + 2 * edges.size());
    std::vector<double> degree(unknowns.size(), 0.0);
    Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n, 3);
    const auto couple = [&](std::uint32_t from, std::uint32_t to) {
      const std::uint32_t i = unknown_index[from];
      if (i == kNotInSystem) return;
      degree[i] += 1.0;
      const std::uint32_t j = unknown_index[to];
      if (j != kNotInSystem)
        entries.emplace_back(i, j, -1.0);
      else
        rhs.row(i) += out.vertex_colour[to].cast<double>().transpose();
    };
    for (const auto& [a, b] : edges) {
      couple(a, b);
      couple(b, a);
    }
    for (std::size_t i = 0; i < unknowns.size(); ++i) entries.emplace_back(i, i, degree[i]);
    Eigen::SparseMatrix<double> laplacian(n, n);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(laplacian);
    if (solver.info() != Eigen::Success)
      throw std::runtime_error("unseen-face fill: the Laplacian of " + std::to_string(unknowns.size()) +
                               " unseen vertices could not be factorised");
    const Eigen::MatrixX3d solution = solver.solve(rhs);
    for (std::size_t i = 0; i < unknowns.size(); ++i)
      out.vertex_colour[unknowns[i]] = solution.row(static_cast<Eigen::Index>(i)).transpose().cast<float>();
  }

  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    if (!unseen[f]) continue;
    const bool coloured = region_has_colour[regions.find(mesh.faces[f][0])] != 0;
    (coloured ? out.filled_faces : out.isolated_faces).push_back(f);
  }
  return out;
}

}  // namespace utx::nodes::bake
