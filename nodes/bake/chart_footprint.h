#pragma once
// The texels Bake writes for a photo chart: those whose centre lies inside one of its faces, the
// texel under the centroid of each face too small to hold a centre, and every texel within
// `padding` 8-neighbour steps of those (the dilation). The sampler fills exactly these texels and
// nothing else of the chart's rectangle, so the packer may put other charts into the rest.

#include <cstdint>
#include <vector>

#include "nodes/common/atlas_packer.h"
#include "nodes/bake/chart.h"
#include "nodes/common/triangle_raster.h"

namespace utx::nodes::bake {

// Calls fn(i, j, face_slot, wa, wb, wc) for every covered texel of the chart (barycentric weights
// of the face's corners at the texel centre; a sliver's centroid texel gets 1/3 each) and returns
// the covered mask, width * height, row-major.
template <class Fn>
std::vector<std::uint8_t> visit_covered_texels(const Chart& chart, Fn&& fn) {
  const int w = chart.width, h = chart.height;
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(w) * h, 0);
  std::vector<std::uint32_t> faces_without_texels;
  for (std::size_t k = 0; k < chart.faces.size(); ++k) {
    const auto& c = chart.corners[k];
    const long n = rasterize_triangle(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]], w, h,
                                      [&](int i, int j, double wa, double wb, double wc) {
                                        covered[static_cast<std::size_t>(j) * w + i] = 1;
                                        fn(i, j, k, wa, wb, wc);
                                      });
    if (n == 0) faces_without_texels.push_back(static_cast<std::uint32_t>(k));
  }
  // A face smaller than a texel still gets the texel under its centroid, so a chart made only of
  // slivers (grazing views) is not left empty.
  for (const std::uint32_t k : faces_without_texels) {
    const auto& c = chart.corners[k];
    const Eigen::Vector2i texel = centroid_texel(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]], w, h);
    const int i = texel.x(), j = texel.y();
    std::uint8_t& cell = covered[static_cast<std::size_t>(j) * w + i];
    if (cell) continue;
    cell = 1;
    fn(i, j, static_cast<std::size_t>(k), 1.0 / 3, 1.0 / 3, 1.0 / 3);
  }
  return covered;
}

// A photo chart's profile (rasterises its faces).
ColumnProfile photo_chart_profile(const Chart& chart, int padding);

}  // namespace utx::nodes::bake
