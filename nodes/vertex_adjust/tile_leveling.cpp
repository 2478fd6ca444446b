#include "nodes/vertex_adjust/tile_leveling.h"

#include <algorithm>
#include <utility>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "nodes/common/window_sampler.h"

namespace utx::nodes {

namespace {

// Keeps the system positive definite (the seam and smoothness terms leave a constant per connected
// group free) and picks the smallest adjustments; too small to move the seam solution measurably.
inline constexpr double kRidge = 1e-6;

}  // namespace

TileLevelingStats level_tile(const scene::Scene& scene, const scene::ImageStore& images,
                             const scene::TriangleMesh& mesh, const TileLevelingOptions& options,
                             TexturePatches& patches) {
  TileLevelingStats stats;
  std::vector<std::size_t> first_unknown(patches.patches.size() + 1, 0);
  for (std::size_t p = 0; p < patches.patches.size(); ++p)
    first_unknown[p + 1] = first_unknown[p] + patches.patches[p].vertices.size();
  const std::size_t n = first_unknown.back();
  stats.unknowns = n;

  // (vertex, patch) pairs of vertices on several patches: the seam vertices.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_patch;
  for (std::size_t p = 0; p < patches.patches.size(); ++p) {
    const auto& patch = patches.patches[p];
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      if (patch.boundary[i]) vertex_patch.emplace_back(patch.vertices[i], static_cast<std::uint32_t>(p));
  }
  std::sort(vertex_patch.begin(), vertex_patch.end());

  std::vector<WindowRequest> requests(vertex_patch.size());
  for (std::size_t k = 0; k < vertex_patch.size(); ++k)
    requests[k] = {static_cast<std::uint32_t>(patches.patches[vertex_patch[k].second].view),
                   mesh.vertices[vertex_patch[k].first].cast<double>()};
  const std::vector<WindowSample> colour = sample_windows(scene, images, requests, options.window);

  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 3);
  auto add_difference = [&](std::size_t i, std::size_t j, double weight) {
    triplets.emplace_back(i, i, weight);
    triplets.emplace_back(j, j, weight);
    triplets.emplace_back(i, j, -weight);
    triplets.emplace_back(j, i, -weight);
  };
  auto unknown = [&](std::uint32_t patch, std::uint32_t vertex) {
    return first_unknown[patch] + static_cast<std::size_t>(patches.patches[patch].local_index(vertex));
  };
  for (std::size_t begin = 0; begin < vertex_patch.size();) {
    std::size_t end = begin;
    while (end < vertex_patch.size() && vertex_patch[end].first == vertex_patch[begin].first) ++end;
    for (std::size_t a = begin; a < end; ++a)
      for (std::size_t b = a + 1; b < end; ++b) {
        if (!colour[a].valid || !colour[b].valid) continue;
        const std::size_t ia = unknown(vertex_patch[a].second, vertex_patch[a].first);
        const std::size_t ib = unknown(vertex_patch[b].second, vertex_patch[b].first);
        add_difference(ia, ib, 1.0);
        // d/dg of |f_a + g_a - f_b - g_b|^2 moves (f_b - f_a) to the right-hand side.
        const Eigen::Vector3d diff = (colour[b].mean - colour[a].mean).cast<double>();
        rhs.row(static_cast<Eigen::Index>(ia)) += diff.transpose();
        rhs.row(static_cast<Eigen::Index>(ib)) -= diff.transpose();
        ++stats.seam_terms;
      }
    begin = end;
  }
  for (std::size_t p = 0; p < patches.patches.size(); ++p) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::uint32_t f : patches.patches[p].faces)
      for (int k = 0; k < 3; ++k) {
        std::uint32_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [a, b] : edges)
      add_difference(unknown(static_cast<std::uint32_t>(p), a), unknown(static_cast<std::uint32_t>(p), b),
                     options.lambda);
  }
  for (std::size_t i = 0; i < n; ++i) triplets.emplace_back(i, i, kRidge);

  Eigen::SparseMatrix<double> system(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd solution = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 3);
  if (n > 0 && stats.seam_terms > 0) {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
    solver.setMaxIterations(options.max_iterations);
    solver.setTolerance(options.tolerance);
    solver.compute(system);
    for (int c = 0; c < 3; ++c) {
      solution.col(c) = solver.solve(rhs.col(c));
      stats.iterations = std::max(stats.iterations, static_cast<int>(solver.iterations()));
      stats.error = std::max(stats.error, solver.error());
    }
  }
  for (std::size_t p = 0; p < patches.patches.size(); ++p) {
    auto& patch = patches.patches[p];
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      patch.adjustment[i] = solution.row(static_cast<Eigen::Index>(first_unknown[p] + i)).transpose().cast<float>();
  }
  patches.adjustments_complete = true;
  return stats;
}

}  // namespace utx::nodes
