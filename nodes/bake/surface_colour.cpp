#include "nodes/bake/surface_colour.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace utx::nodes::bake {
namespace {

constexpr int kWindowRadius = 2;

struct VertexInChart {
  std::uint32_t slot;   // index into the requested vertices
  std::uint32_t chart;
  std::uint32_t chart_vertex;
};

Eigen::Vector3f window_mean(const scene::ImageStore& images, const scene::View& view, const Eigen::Vector2d& pixel) {
  const int w = view.camera.width(), h = view.camera.height();
  scene::PixelRect rect;
  rect.x0 = std::clamp(static_cast<int>(std::floor(pixel.x())) - kWindowRadius - 1, 0, w - 1);
  rect.y0 = std::clamp(static_cast<int>(std::floor(pixel.y())) - kWindowRadius - 1, 0, h - 1);
  rect.x1 = std::clamp(static_cast<int>(std::ceil(pixel.x())) + kWindowRadius + 1, rect.x0 + 1, w);
  rect.y1 = std::clamp(static_cast<int>(std::ceil(pixel.y())) + kWindowRadius + 1, rect.y0 + 1, h);
  const scene::ImageRegion region = images.read_rgb(view.image_path, rect);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int dy = -kWindowRadius; dy <= kWindowRadius; ++dy)
    for (int dx = -kWindowRadius; dx <= kWindowRadius; ++dx) sum += region.bilinear(pixel.x() + dx, pixel.y() + dy);
  return sum / static_cast<float>((2 * kWindowRadius + 1) * (2 * kWindowRadius + 1));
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

  // Face order, so the sums below do not depend on threads.
  std::vector<VertexInChart> uses;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const std::uint32_t c = face_chart[f];
    if (c == UINT32_MAX || charts[c].view < 0) continue;
    const Chart& chart = charts[c];
    for (const std::uint32_t v : mesh.faces[f]) {
      if (slot_of[v] == kNotRequested) continue;
      const auto it = std::lower_bound(chart.vertices.begin(), chart.vertices.end(), v);
      uses.push_back({slot_of[v], c, static_cast<std::uint32_t>(it - chart.vertices.begin())});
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
        apply_adjustment(window_mean(images, view, pixel), adjustment, patches.model).cwiseMax(0.0f).cwiseMin(1.0f);
  });
  std::vector<Eigen::Vector3f> sum(vertices.size(), Eigen::Vector3f::Zero());
  std::vector<int> count(vertices.size(), 0);
  for (std::size_t u = 0; u < uses.size(); ++u) {
    sum[uses[u].slot] += colour_of_use[u];
    ++count[uses[u].slot];
  }
  for (std::size_t s = 0; s < vertices.size(); ++s)
    if (count[s] > 0) sum[s] /= static_cast<float>(count[s]);
  return sum;
}

}  // namespace utx::nodes::bake
