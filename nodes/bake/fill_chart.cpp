#include "nodes/bake/fill_chart.h"

#include <algorithm>

#include "scene/image_write.h"

namespace utx::nodes::bake {

Chart make_fill_chart(const scene::TriangleMesh& mesh, std::uint32_t face, int padding) {
  const scene::Face& f = mesh.faces[face];
  Chart chart;
  chart.view = -1;
  chart.patch = UINT32_MAX;
  chart.faces = {face};
  chart.vertices.assign(f.begin(), f.end());
  std::sort(chart.vertices.begin(), chart.vertices.end());
  chart.vertices.erase(std::unique(chart.vertices.begin(), chart.vertices.end()), chart.vertices.end());
  const auto local = [&](std::uint32_t v) {
    return static_cast<std::uint32_t>(std::lower_bound(chart.vertices.begin(), chart.vertices.end(), v) -
                                      chart.vertices.begin());
  };
  chart.corners.push_back({local(f[0]), local(f[1]), local(f[2])});
  const double p = padding, leg = kFillChartLegTexels;
  const Eigen::Vector2d corner_uv[3] = {{p, p}, {p + leg, p}, {p, p + leg}};
  chart.texel_uv.assign(chart.vertices.size(), Eigen::Vector2d::Zero());
  // A face that names one vertex twice keeps the first corner's position for it.
  for (int k = 2; k >= 0; --k) chart.texel_uv[chart.corners[0][k]] = corner_uv[k];
  chart.width = chart.height = kFillChartLegTexels + 2 * padding;
  return chart;
}

std::size_t bake_fill_chart(const Chart& chart, const std::vector<Eigen::Vector3f>& vertex_colour, PageImage& page) {
  const auto& c = chart.corners[0];
  const Eigen::Vector3f colour[3] = {vertex_colour[chart.vertices[c[0]]], vertex_colour[chart.vertices[c[1]]],
                                     vertex_colour[chart.vertices[c[2]]]};
  const double p = chart.texel_uv[c[0]].x(), leg = kFillChartLegTexels;
  std::size_t inside = 0;
  for (int j = 0; j < chart.height; ++j) {
    const std::size_t row_start = static_cast<std::size_t>(chart.y + j) * page.width + chart.x;
    std::uint8_t* row = &page.srgb8[row_start * 3];
    if (!page.written.empty()) std::fill_n(page.written.begin() + static_cast<std::ptrdiff_t>(row_start), chart.width, 1);
    for (int i = 0; i < chart.width; ++i) {
      // Barycentric weights of corners 1 and 2 at the texel centre; outside the face they
      // extrapolate the same linear function.
      const auto a = static_cast<float>((i + 0.5 - p) / leg), b = static_cast<float>((j + 0.5 - p) / leg);
      if (a >= 0 && b >= 0 && a + b <= 1) ++inside;
      const Eigen::Vector3f value =
          ((1.0f - a - b) * colour[0] + a * colour[1] + b * colour[2]).cwiseMax(0.0f).cwiseMin(1.0f);
      for (int ch = 0; ch < 3; ++ch) row[3 * i + ch] = scene::srgb8_from_linear(value[ch]);
    }
  }
  return inside;
}

}  // namespace utx::nodes::bake
