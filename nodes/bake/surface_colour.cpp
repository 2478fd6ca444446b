#include "nodes/bake/surface_colour.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace utx::nodes::bake {
namespace {

constexpr float kMinAlignedWeight = 0.05f;  // a face at 77 degrees to the unseen surface

struct VertexInChart {
  std::uint32_t slot;   // index into the requested vertices
  std::uint32_t chart;
  std::uint32_t chart_vertex;
  float weight;  // squared cosine between the face's normal and the unseen surface's
};

// The photo's bilinear colour at `pixel`, as Bake samples it for the texel there.
Eigen::Vector3f photo_colour(const scene::ImageStore& images, const scene::View& view, const Eigen::Vector2d& pixel) {
  const int w = view.camera.width(), h = view.camera.height();
  scene::PixelRect rect;
  rect.x0 = std::clamp(static_cast<int>(std::floor(pixel.x())) - 1, 0, w - 1);
  rect.y0 = std::clamp(static_cast<int>(std::floor(pixel.y())) - 1, 0, h - 1);
  rect.x1 = std::clamp(static_cast<int>(std::ceil(pixel.x())) + 1, rect.x0 + 1, w);
  rect.y1 = std::clamp(static_cast<int>(std::ceil(pixel.y())) + 1, rect.y0 + 1, h);
  return images.read_rgb(view.image_path, rect).bilinear(pixel.x(), pixel.y());
}

}  // namespace

Eigen::Vector3f patch_adjustment(const TexturePatch& patch, std::uint32_t vertex, bool complete) {
  const auto local = static_cast<std::size_t>(patch.local_index(vertex));
  if (local >= patch.adjustment.size()) return Eigen::Vector3f::Zero();
  if (!complete && local < patch.boundary.size() && !patch.boundary[local]) return Eigen::Vector3f::Zero();
  return patch.adjustment[local];
}

std::vector<Eigen::Vector3f> textured_vertex_colours(const scene::TriangleMesh& mesh, const std::vector<Chart>& charts,
                                                     const std::vector<std::uint32_t>& face_chart,
                                                     const TexturePatches& patches, const std::vector<scene::View>& views,
                                                     const scene::ImageStore& images,
                                                     const std::vector<std::uint32_t>& vertices) {
  constexpr std::uint32_t kNotRequested = UINT32_MAX;
  std::vector<std::uint32_t> slot_of(mesh.num_vertices(), kNotRequested);
  for (std::uint32_t s = 0; s < vertices.size(); ++s) slot_of[vertices[s]] = s;

  // Per requested vertex, the area-weighted normal of its faces without a chart: the surface the
  // colour is wanted for.
  std::vector<Eigen::Vector3d> unseen_normal(vertices.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (face_chart[f] != UINT32_MAX) continue;
    const Eigen::Vector3d area_normal = mesh.face_normal(f) * mesh.face_area(f);
    for (const std::uint32_t v : mesh.faces[f])
      if (slot_of[v] != kNotRequested) unseen_normal[slot_of[v]] += area_normal;
  }
  // Face order, so the sums below do not depend on threads.
  std::vector<VertexInChart> uses;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const std::uint32_t c = face_chart[f];
    if (c == UINT32_MAX || charts[c].view < 0) continue;
    const Chart& chart = charts[c];
    for (const std::uint32_t v : mesh.faces[f]) {
      if (slot_of[v] == kNotRequested) continue;
      const auto it = std::lower_bound(chart.vertices.begin(), chart.vertices.end(), v);
      const double alignment = std::max(0.0, mesh.face_normal(f).dot(unseen_normal[slot_of[v]].normalized()));
      uses.push_back({slot_of[v], c, static_cast<std::uint32_t>(it - chart.vertices.begin()),
                      static_cast<float>(alignment * alignment)});
    }
  }
  std::vector<Eigen::Vector3f> colour_of_use(uses.size());
  tbb::parallel_for(std::size_t{0}, uses.size(), [&](std::size_t u) {
    const VertexInChart& use = uses[u];
    const Chart& chart = charts[use.chart];
    const scene::View& view = views[static_cast<std::size_t>(chart.view)];
    const Eigen::Vector2d pixel = (chart.texel_uv[use.chart_vertex] + chart.origin) / chart.scale;
    const Eigen::Vector3f adjustment =
        patch_adjustment(patches.patches[chart.patch], vertices[use.slot], patches.adjustments_complete);
    colour_of_use[u] =
        apply_adjustment(photo_colour(images, view, pixel), adjustment, patches.model).cwiseMax(0.0f).cwiseMin(1.0f);
  });
  // Faces that continue the unseen surface count most: at a crease (the foot of a wall) the
  // ground's colour is wanted for the ground, not the wall's. Where no face is aligned at all,
  // every face counts alike.
  std::vector<Eigen::Vector3f> weighted(vertices.size(), Eigen::Vector3f::Zero()), plain = weighted;
  std::vector<float> weight(vertices.size(), 0.0f);
  std::vector<int> count(vertices.size(), 0);
  for (std::size_t u = 0; u < uses.size(); ++u) {
    const std::uint32_t s = uses[u].slot;
    weighted[s] += uses[u].weight * colour_of_use[u];
    weight[s] += uses[u].weight;
    plain[s] += colour_of_use[u];
    ++count[s];
  }
  for (std::size_t s = 0; s < vertices.size(); ++s) {
    if (weight[s] >= kMinAlignedWeight)
      plain[s] = weighted[s] / weight[s];
    else if (count[s] > 0)
      plain[s] /= static_cast<float>(count[s]);
  }
  return plain;
}

}  // namespace utx::nodes::bake
