#include "nodes/mvc_interpolate/mean_value_interpolation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <tbb/parallel_for.h>

namespace utx::nodes {

namespace {

// Projections of the patch's vertices into its photo (z = 0), or the 3D positions when any vertex
// fails to project.
std::vector<Eigen::Vector3d> embed_patch(const scene::Scene& scene, const scene::TriangleMesh& mesh,
                                         const TexturePatch& patch, bool& on_surface) {
  std::vector<Eigen::Vector3d> embedding(patch.vertices.size());
  const scene::Camera& camera = scene.views[static_cast<std::size_t>(patch.view)].camera;
  on_surface = false;
  for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
    Eigen::Vector2d pixel;
    const Eigen::Vector3d world = mesh.vertices[patch.vertices[i]].cast<double>();
    if (!camera.project(world, pixel) || !pixel.allFinite()) {
      on_surface = true;
      break;
    }
    embedding[i] = Eigen::Vector3d(pixel.x(), pixel.y(), 0.0);
  }
  if (on_surface)
    for (std::size_t i = 0; i < patch.vertices.size(); ++i) embedding[i] = mesh.vertices[patch.vertices[i]].cast<double>();
  return embedding;
}

// tan(theta / 2) of the angle between e1 and e2, from sin / (1 + cos) without trigonometry.
double half_angle_tangent(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const double denominator = e1.norm() * e2.norm() + e1.dot(e2);
  const double numerator = e1.cross(e2).norm();
  return denominator > 0 ? numerator / denominator : 0.0;
}

void solve_patch(const scene::Scene& scene, const scene::TriangleMesh& mesh, std::size_t patch_index,
                 TexturePatch& patch, bool& on_surface) {
  const std::size_t n = patch.vertices.size();
  std::vector<std::int64_t> unknown(n, -1);
  Eigen::Index num_unknowns = 0;
  // A patch is edge-connected, so one given value anywhere makes the system non-singular; a patch
  // without any (closed, or no target found) is left at zero by the caller.
  for (std::size_t i = 0; i < n; ++i)
    if (!patch.boundary[i]) unknown[i] = num_unknowns++;
  if (num_unknowns == 0) return;

  const std::vector<Eigen::Vector3d> p = embed_patch(scene, mesh, patch, on_surface);
  struct Weight {
    std::size_t row, neighbour;
    double value;
  };
  std::vector<Weight> weights;
  weights.reserve(patch.faces.size() * 6);
  for (std::uint32_t f : patch.faces) {
    std::size_t local[3];
    for (int k = 0; k < 3; ++k) local[k] = static_cast<std::size_t>(patch.local_index(mesh.faces[f][k]));
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = local[k], j = local[(k + 1) % 3], l = local[(k + 2) % 3];
      if (unknown[i] < 0) continue;
      const Eigen::Vector3d e1 = p[j] - p[i], e2 = p[l] - p[i];
      const double t = half_angle_tangent(e1, e2);
      const double n1 = e1.norm(), n2 = e2.norm();
      weights.push_back({i, j, n1 > 0 ? t / n1 : 0.0});
      weights.push_back({i, l, n2 > 0 ? t / n2 : 0.0});
    }
  }
  // A vertex whose one-ring collapses in the embedding has no positive weight: uniform weights keep
  // its row solvable.
  std::vector<double> row_total(n, 0.0);
  for (const Weight& w : weights) row_total[w.row] += w.value;
  for (Weight& w : weights)
    if (!(row_total[w.row] > 0) || !std::isfinite(row_total[w.row])) w.value = 1.0;

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(weights.size() * 2);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(num_unknowns, 3);
  for (const Weight& w : weights) {
    const Eigen::Index row = unknown[w.row];
    triplets.emplace_back(row, row, w.value);
    if (unknown[w.neighbour] >= 0)
      triplets.emplace_back(row, unknown[w.neighbour], -w.value);
    else
      rhs.row(row) += w.value * patch.adjustment[w.neighbour].cast<double>().transpose();
  }
  Eigen::SparseMatrix<double> system(num_unknowns, num_unknowns);
  system.setFromTriplets(triplets.begin(), triplets.end());
  system.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> solver;
  solver.compute(system);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("mean value system of patch " + std::to_string(patch_index) + " (view " +
                             std::to_string(patch.view) + ", " + std::to_string(num_unknowns) +
                             " inner vertices) cannot be factorised: " + solver.lastErrorMessage());
  const Eigen::MatrixXd solution = solver.solve(rhs);
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0) patch.adjustment[i] = solution.row(unknown[i]).transpose().cast<float>();
}

}  // namespace

MeanValueStats interpolate_inner_adjustments(const scene::Scene& scene, const scene::TriangleMesh& mesh,
                                             TexturePatches& patches) {
  MeanValueStats stats;
  for (std::size_t k = 0; k < patches.patches.size(); ++k) {
    const TexturePatch& patch = patches.patches[k];
    if (patch.view < 0 || static_cast<std::size_t>(patch.view) >= scene.views.size())
      throw std::invalid_argument("patch " + std::to_string(k) + " names view " + std::to_string(patch.view) +
                                  ", but the scene has " + std::to_string(scene.views.size()) + " views");
    if (patch.boundary.size() != patch.vertices.size() || patch.adjustment.size() != patch.vertices.size())
      throw std::invalid_argument("patch " + std::to_string(k) + " has " + std::to_string(patch.vertices.size()) +
                                  " vertices but " + std::to_string(patch.boundary.size()) + " boundary flags and " +
                                  std::to_string(patch.adjustment.size()) + " adjustments");
    for (std::uint32_t f : patch.faces) {
      if (f >= mesh.num_faces())
        throw std::invalid_argument("patch " + std::to_string(k) + " names face " + std::to_string(f) +
                                    ", but the tile mesh has " + std::to_string(mesh.num_faces()) + " faces");
      for (std::uint32_t v : mesh.faces[f])
        if (patch.local_index(v) < 0)
          throw std::invalid_argument("patch " + std::to_string(k) + ": vertex " + std::to_string(v) + " of face " +
                                      std::to_string(f) + " is missing from its vertex list");
    }
    std::size_t inner = 0, boundary = 0;
    for (std::uint8_t b : patch.boundary) (b ? boundary : inner) += 1;
    if (inner > 0) ++stats.patches_solved;
    if (boundary == 0) ++stats.patches_without_boundary;
    stats.inner_vertices += inner;
  }

  std::vector<std::uint8_t> on_surface(patches.patches.size(), 0);
  tbb::parallel_for(std::size_t{0}, patches.patches.size(), [&](std::size_t k) {
    TexturePatch& patch = patches.patches[k];
    std::size_t boundary = 0;
    for (std::uint8_t b : patch.boundary) boundary += b;
    if (boundary == 0) {
      std::fill(patch.adjustment.begin(), patch.adjustment.end(), Eigen::Vector3f::Zero());
      return;
    }
    bool surface = false;
    solve_patch(scene, mesh, k, patch, surface);
    on_surface[k] = surface;
  });
  for (std::uint8_t s : on_surface) stats.surface_embeddings += s;
  patches.adjustments_complete = true;
  return stats;
}

}  // namespace utx::nodes
