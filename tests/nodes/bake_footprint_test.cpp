// A chart's bake writes exactly its footprint: the texels its faces cover and those within the
// padding of them, nothing else of its rectangle (which the packer may have given to other
// charts), and its column profile holds every texel written.

#include <gtest/gtest.h>

#include "nodes/bake/chart_footprint.h"
#include "nodes/bake/chart_sampler.h"
#include "nodes/common/page_background.h"

namespace utx::nodes::bake {
namespace {

// Two triangles far apart in one 40 x 30 rectangle (an L-shaped patch's two arms, say).
Chart two_triangle_chart() {
  Chart chart;
  chart.view = 0;
  chart.faces = {0, 1};
  chart.vertices = {0, 1, 2, 3, 4, 5};
  chart.corners = {{0, 1, 2}, {3, 4, 5}};
  chart.texel_uv = {{2.2, 2.4}, {14.5, 3.1}, {3.0, 12.7}, {36.5, 26.5}, {24.2, 27.3}, {37.1, 17.9}};
  chart.width = 40;
  chart.height = 30;
  chart.origin = Eigen::Vector2d(10, 10);
  chart.scale = 1;
  chart.x = 5;
  chart.y = 3;
  return chart;
}

// Both faces: the surface goes on beyond every edge (padding_edges.h).
const std::vector<std::uint8_t> kSurfaceGoesOn = {7, 7};

// Red grows by 0.01 per photo column, green by 0.01 per row; blue is flat.
scene::ImageRegion ramp_photo() {
  std::vector<float> rgb(64 * 64 * 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      float* p = &rgb[(static_cast<std::size_t>(y) * 64 + x) * 3];
      p[0] = 0.01f * static_cast<float>(x);
      p[1] = 0.01f * static_cast<float>(y);
      p[2] = 0.5f;
    }
  return scene::ImageRegion(scene::PixelRect{0, 0, 64, 64}, 3, std::move(rgb));
}

TEST(ChartFootprint, BakeWritesTheCoveredTexelsAndThePaddingAndNothingElse) {
  constexpr int kPadding = 2;
  constexpr std::uint8_t kUntouched = 77;
  const Chart chart = two_triangle_chart();
  scene::PixelRect rect{0, 0, 64, 64};
  const scene::ImageRegion photo(rect, 3, std::vector<float>(64 * 64 * 3, 0.8f));
  PageImage page;
  page.width = 50;
  page.height = 40;
  page.srgb8.assign(static_cast<std::size_t>(page.width) * page.height * 3, kUntouched);
  const std::vector<Eigen::Vector3f> adjustment(chart.vertices.size(), Eigen::Vector3f::Zero());
  const std::size_t covered_count =
      bake_chart(chart, photo, adjustment, AdjustmentModel::Offset, kPadding, kSurfaceGoesOn, page);

  const std::vector<std::uint8_t> covered =
      visit_covered_texels(chart, [](int, int, std::size_t, double, double, double) {});
  std::size_t expected_covered = 0;
  for (auto c : covered) expected_covered += c;
  EXPECT_EQ(covered_count, expected_covered);
  const ColumnProfile profile = dilated_column_profile(covered, chart.width, chart.height, kPadding);
  std::size_t written = 0, gap = 0;
  for (int y = 0; y < page.height; ++y)
    for (int x = 0; x < page.width; ++x) {
      const int i = x - chart.x, j = y - chart.y;
      bool near = false;
      if (i >= 0 && j >= 0 && i < chart.width && j < chart.height)
        for (int v = std::max(0, j - kPadding); v <= std::min(chart.height - 1, j + kPadding) && !near; ++v)
          for (int u = std::max(0, i - kPadding); u <= std::min(chart.width - 1, i + kPadding) && !near; ++u)
            near = covered[static_cast<std::size_t>(v) * chart.width + u] != 0;
      const std::uint8_t* texel = &page.srgb8[(static_cast<std::size_t>(y) * page.width + x) * 3];
      const bool touched = texel[0] != kUntouched || texel[1] != kUntouched || texel[2] != kUntouched;
      EXPECT_EQ(touched, near) << "texel " << x << "," << y;
      if (near) {
        ++written;
        EXPECT_EQ(texel[0], scene::srgb8_from_linear(0.8f));  // a flat photo: the padding repeats it
        EXPECT_GE(j, profile.top[static_cast<std::size_t>(i)]);
        EXPECT_LT(j, profile.bottom[static_cast<std::size_t>(i)]);
      } else if (i >= 0 && j >= 0 && i < chart.width && j < chart.height) {
        ++gap;
      }
    }
  EXPECT_GT(written, expected_covered);
  EXPECT_GT(gap, 0u);  // the rectangle between the two arms is left to other charts
}

// The padding shows what the photo shows under it, with the colour adjustment of the texels it
// borders: a chart cut out of a patch then continues into its neighbour's texels across the cut.
TEST(ChartFootprint, PaddingTexelsTakeThePhotoUnderThemWithTheAdjacentAdjustment) {
  constexpr int kPadding = 2;
  const Chart chart = two_triangle_chart();
  const scene::ImageRegion photo = ramp_photo();
  PageImage page;
  page.width = 50;
  page.height = 40;
  page.srgb8.assign(static_cast<std::size_t>(page.width) * page.height * 3, 0);
  const Eigen::Vector3f offset(0.0f, 0.0f, 0.1f);  // every vertex: +0.1 blue
  const std::vector<Eigen::Vector3f> adjustment(chart.vertices.size(), offset);
  bake_chart(chart, photo, adjustment, AdjustmentModel::Offset, kPadding, kSurfaceGoesOn, page);

  const std::vector<std::uint8_t> covered =
      visit_covered_texels(chart, [](int, int, std::size_t, double, double, double) {});
  std::size_t padding_checked = 0;
  for (int j = 0; j < chart.height; ++j)
    for (int i = 0; i < chart.width; ++i) {
      if (covered[static_cast<std::size_t>(j) * chart.width + i]) continue;
      bool near = false;
      for (int v = std::max(0, j - kPadding); v <= std::min(chart.height - 1, j + kPadding) && !near; ++v)
        for (int u = std::max(0, i - kPadding); u <= std::min(chart.width - 1, i + kPadding) && !near; ++u)
          near = covered[static_cast<std::size_t>(v) * chart.width + u] != 0;
      if (!near) continue;
      // Texel (i, j) lies over photo pixel (i + 10, j + 10): its centre, so bilinear gives the value there.
      const std::uint8_t* texel = &page.srgb8[(static_cast<std::size_t>(chart.y + j) * page.width + chart.x + i) * 3];
      EXPECT_EQ(texel[0], scene::srgb8_from_linear(0.01f * static_cast<float>(i + 10))) << "texel " << i << "," << j;
      EXPECT_EQ(texel[1], scene::srgb8_from_linear(0.01f * static_cast<float>(j + 10))) << "texel " << i << "," << j;
      EXPECT_EQ(texel[2], scene::srgb8_from_linear(0.6f)) << "texel " << i << "," << j;
      ++padding_checked;
    }
  EXPECT_GT(padding_checked, 40u);
}

// Beyond an open edge of the surface (a roof's rim, say) the photo shows another surface: the
// padding there repeats the chart's edge colour, while beyond the other edges it still continues
// the photo.
TEST(ChartFootprint, PaddingBeyondAnOpenEdgeRepeatsTheEdgeColourInsteadOfThePhoto) {
  constexpr int kPadding = 2;
  Chart chart;
  chart.view = 0;
  chart.faces = {0};
  chart.vertices = {0, 1, 2};
  chart.corners = {{0, 1, 2}};
  // Edge 0 (corner 0 to 1) along the top row y = 3, edge 2 (corner 2 to 0) down the column x = 3.
  chart.texel_uv = {{3.0, 3.0}, {30.0, 3.0}, {3.0, 26.0}};
  chart.width = 34;
  chart.height = 30;
  chart.origin = Eigen::Vector2d(10, 10);
  chart.scale = 1;
  const scene::ImageRegion photo = ramp_photo();
  PageImage page;
  page.width = chart.width;
  page.height = chart.height;
  page.srgb8.assign(static_cast<std::size_t>(page.width) * page.height * 3, 0);
  const std::vector<Eigen::Vector3f> adjustment(3, Eigen::Vector3f::Zero());
  const std::vector<std::uint8_t> edges = {0b011};  // edge 2 is open
  bake_chart(chart, photo, adjustment, AdjustmentModel::Offset, kPadding, edges, page);

  const auto texel = [&](int i, int j) { return &page.srgb8[(static_cast<std::size_t>(j) * page.width + i) * 3]; };
  for (int j = 8; j <= 16; ++j) {
    // Column 3 is the face's first (centres at x = 3.5); left of it the photo's red falls by 0.01
    // per column.
    const std::uint8_t edge_red = texel(3, j)[0];
    EXPECT_EQ(edge_red, scene::srgb8_from_linear(0.13f)) << j;
    for (const int i : {1, 2}) {
      EXPECT_EQ(texel(i, j)[0], edge_red) << "texel " << i << "," << j;
      EXPECT_NE(texel(i, j)[0], scene::srgb8_from_linear(0.01f * static_cast<float>(i + 10))) << "texel " << i << "," << j;
    }
  }
  for (int i = 8; i <= 16; ++i)
    for (const int j : {1, 2})  // above edge 0 the photo goes on: green of rows 11 and 12
      EXPECT_EQ(texel(i, j)[1], scene::srgb8_from_linear(0.01f * static_cast<float>(j + 10))) << "texel " << i << "," << j;
}

TEST(PageBackground, UnwrittenTexelsTakeTheNearestWrittenOneOfTheirRowAndEmptyRowsTheNearestRow) {
  PageImage page;
  page.width = 7;
  page.height = 4;
  page.srgb8.assign(7 * 4 * 3, 0);
  page.written.assign(7 * 4, 0);
  const auto set = [&](int x, int y, std::uint8_t v) {
    page.written[static_cast<std::size_t>(y) * 7 + x] = 1;
    for (int c = 0; c < 3; ++c) page.srgb8[(static_cast<std::size_t>(y) * 7 + x) * 3 + c] = v;
  };
  set(1, 1, 10);
  set(5, 1, 50);
  set(3, 3, 30);
  fill_unwritten_texels(page);
  const auto at = [&](int x, int y) { return page.srgb8[(static_cast<std::size_t>(y) * 7 + x) * 3 + 1]; };
  const std::uint8_t row1[7] = {10, 10, 10, 10, 50, 50, 50};  // ties go left
  for (int x = 0; x < 7; ++x) EXPECT_EQ(at(x, 1), row1[x]) << x;
  for (int x = 0; x < 7; ++x) EXPECT_EQ(at(x, 3), 30) << x;
  for (int x = 0; x < 7; ++x) EXPECT_EQ(at(x, 0), row1[x]) << x;  // row 0: only row 1 is near
  for (int x = 0; x < 7; ++x) EXPECT_EQ(at(x, 2), row1[x]) << x;  // row 2: rows 1 and 3 tie, above wins
}

}  // namespace
}  // namespace utx::nodes::bake
