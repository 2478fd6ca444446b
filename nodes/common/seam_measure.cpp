#include "nodes/common/seam_measure.h"

#include <array>
#include <vector>

#include "nodes/common/edge_uses.h"
#include "nodes/common/window_sampler.h"

namespace utx::nodes {

namespace {

struct SeamPoint {
  std::uint32_t patch_a, patch_b;
  std::uint32_t v0, v1;
  double t;  // position along v0 -> v1
  Eigen::Vector3d normal;  // of the two faces together
};

Eigen::Vector3f adjustment_at(const TexturePatch& patch, std::uint32_t v0, std::uint32_t v1, double t) {
  const auto i0 = patch.local_index(v0), i1 = patch.local_index(v1);
  const Eigen::Vector3f a0 = patch.adjustment[static_cast<std::size_t>(i0)];
  const Eigen::Vector3f a1 = patch.adjustment[static_cast<std::size_t>(i1)];
  return (1.0f - static_cast<float>(t)) * a0 + static_cast<float>(t) * a1;
}

}  // namespace

PatchSeamMeasure measure_patch_seams(const scene::Scene& scene, const scene::ImageStore& images,
                                     const scene::TriangleMesh& mesh, const TexturePatches& patches,
                                     int window, WindowFootprint footprint) {
  PatchSeamMeasure measure;
  const std::vector<EdgeUse> edges = sorted_edge_uses(mesh);
  std::vector<SeamPoint> points;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    if (edges[i].a != edges[i + 1].a || edges[i].b != edges[i + 1].b) continue;
    // Only manifold edges: exactly two faces.
    if (i + 2 < edges.size() && edges[i + 2].a == edges[i].a && edges[i + 2].b == edges[i].b) continue;
    if (i > 0 && edges[i - 1].a == edges[i].a && edges[i - 1].b == edges[i].b) continue;
    const std::uint32_t pa = patches.face_patch[edges[i].face], pb = patches.face_patch[edges[i + 1].face];
    if (pa == pb || pa == UINT32_MAX || pb == UINT32_MAX) continue;
    ++measure.seam_edges;
    const Eigen::Vector3d normal = mesh.face_normal(edges[i].face) + mesh.face_normal(edges[i + 1].face);
    for (double t : {0.0, 0.5, 1.0}) points.push_back({pa, pb, edges[i].a, edges[i].b, t, normal});
  }

  std::vector<WindowRequest> requests;
  requests.reserve(points.size() * 2);
  for (const SeamPoint& p : points) {
    const Eigen::Vector3d position =
        (1.0 - p.t) * mesh.vertices[p.v0].cast<double>() + p.t * mesh.vertices[p.v1].cast<double>();
    const std::uint32_t views[2] = {static_cast<std::uint32_t>(patches.patches[p.patch_a].view),
                                    static_cast<std::uint32_t>(patches.patches[p.patch_b].view)};
    const SurfaceSquare square =
        footprint == WindowFootprint::Surface ? surface_square(scene, position, p.normal, views, window) : SurfaceSquare{};
    for (const std::uint32_t view : views) requests.push_back({view, position, square});
  }
  const std::vector<WindowSample> samples = sample_windows(scene, images, requests, window);

  double adjusted = 0, unadjusted = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const WindowSample &a = samples[2 * k], &b = samples[2 * k + 1];
    if (!a.valid || !b.valid) continue;
    const SeamPoint& p = points[k];
    const Eigen::Vector3f adjusted_a =
        apply_adjustment(a.mean, adjustment_at(patches.patches[p.patch_a], p.v0, p.v1, p.t), patches.model);
    const Eigen::Vector3f adjusted_b =
        apply_adjustment(b.mean, adjustment_at(patches.patches[p.patch_b], p.v0, p.v1, p.t), patches.model);
    adjusted += (adjusted_a - adjusted_b).cast<double>().norm();
    unadjusted += (a.mean - b.mean).cast<double>().norm();
    ++measure.samples;
  }
  if (measure.samples > 0) {
    measure.mean_difference = adjusted / static_cast<double>(measure.samples);
    measure.mean_unadjusted = unadjusted / static_cast<double>(measure.samples);
  }
  return measure;
}

}  // namespace utx::nodes
