// Axis charts of a coarser level's own atlas: every face in exactly one chart, and no texel of a
// chart inside two faces that are not neighbours, on a surface whose projection overlaps itself
// (a spiral ramp, which faces up everywhere and passes over itself).

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "nodes/common/triangle_raster.h"
#include "nodes/tileset/axis_charts.h"

namespace utx::nodes::tileset {
namespace {

struct Surface {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::uint32_t> indices;
};

// Two and a half turns of a ramp between radius 1 and 2, rising 0.5 per turn (glTF +y up), as
// a grid of `steps` x 4 quads.
Surface spiral_ramp(int steps) {
  Surface s;
  const int rings = 4;
  for (int a = 0; a <= steps; ++a)
    for (int r = 0; r <= rings; ++r) {
      const double angle = 2.5 * 2 * M_PI * a / steps, radius = 1.0 + static_cast<double>(r) / rings;
      s.positions.emplace_back(static_cast<float>(radius * std::cos(angle)), static_cast<float>(0.5 * angle / (2 * M_PI)),
                               static_cast<float>(-radius * std::sin(angle)));
    }
  const auto at = [&](int a, int r) { return static_cast<std::uint32_t>(a * (rings + 1) + r); };
  for (int a = 0; a < steps; ++a)
    for (int r = 0; r < rings; ++r)
      for (auto v : {at(a, r), at(a + 1, r), at(a + 1, r + 1), at(a, r), at(a + 1, r + 1), at(a, r + 1)}) s.indices.push_back(v);
  return s;
}

bool share_vertex(const Surface& s, std::uint32_t f, std::uint32_t g) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (s.indices[3 * f + a] == s.indices[3 * g + b]) return true;
  return false;
}

TEST(AxisCharts, EveryFaceOnceAndNoTexelInsideTwoFacesThatAreNotNeighbours) {
  const Surface ramp = spiral_ramp(120);
  const std::size_t faces = ramp.indices.size() / 3;
  AxisChartOptions options;
  options.texel_size = 0.02;
  const std::vector<AxisChart> charts = make_axis_charts(ramp.positions, ramp.indices, options);
  std::vector<int> seen(faces, 0);
  std::size_t up_charts = 0;
  for (const AxisChart& chart : charts) {
    if (chart.axis / 2 == 1) ++up_charts;  // along y, up or down by the winding
    ASSERT_EQ(chart.corners.size(), chart.faces.size());
    ASSERT_EQ(chart.texel_face.size(), static_cast<std::size_t>(chart.width) * chart.height);
    for (const std::int32_t k : chart.texel_face) EXPECT_LT(k, static_cast<std::int32_t>(chart.faces.size()));
    std::vector<std::int64_t> owner(chart.texel_face.size(), -1);
    for (std::size_t k = 0; k < chart.faces.size(); ++k) {
      const std::uint32_t f = chart.faces[k];
      ++seen[f];
      const auto& c = chart.corners[k];
      for (int i = 0; i < 3; ++i) {
        // The chart's texel positions are its projection of the surface's vertices.
        EXPECT_EQ(chart.vertices[c[i]], ramp.indices[3 * f + i]);
        EXPECT_EQ(chart.texel_uv[c[i]], chart.texel_of(ramp.positions[ramp.indices[3 * f + i]]));
      }
      rasterize_triangle(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]], chart.width, chart.height,
                         [&](int i, int j, double, double, double) {
                           const std::size_t t = static_cast<std::size_t>(j) * chart.width + i;
                           EXPECT_GE(chart.texel_face[t], 0);
                           if (owner[t] >= 0) {
                             EXPECT_TRUE(share_vertex(ramp, static_cast<std::uint32_t>(owner[t]), f))
                                 << "faces " << owner[t] << " and " << f << " share texel " << i << ", " << j;
                           }
                           owner[t] = f;
                         });
    }
  }
  for (std::size_t f = 0; f < faces; ++f) EXPECT_EQ(seen[f], 1) << "face " << f;
  // The ramp is level enough to face along y everywhere and passes over itself twice: at least
  // three charts of that axis.
  EXPECT_GE(up_charts, 3u);
}

TEST(AxisCharts, ChartsNeverExceedTheirLargestSide) {
  const Surface ramp = spiral_ramp(40);
  AxisChartOptions options;
  options.texel_size = 0.0001;  // 40,000 texels across the ramp: every chart is scaled to fit
  options.max_side = 256;
  for (const AxisChart& chart : make_axis_charts(ramp.positions, ramp.indices, options)) {
    EXPECT_LE(chart.width, options.max_side);
    EXPECT_LE(chart.height, options.max_side);
    EXPECT_GT(chart.texel_size, options.texel_size);
  }
}

TEST(AxisCharts, OptionsThatCannotMakeAChartAreRejected) {
  const Surface ramp = spiral_ramp(4);
  AxisChartOptions options;
  options.texel_size = 0;
  EXPECT_THROW(make_axis_charts(ramp.positions, ramp.indices, options), std::invalid_argument);
  options.texel_size = 0.1;
  options.max_side = 4;
  EXPECT_THROW(make_axis_charts(ramp.positions, ramp.indices, options), std::invalid_argument);
}

}  // namespace
}  // namespace utx::nodes::tileset
