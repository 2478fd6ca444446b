// The atlas packer: shapes never overlap, stay inside their page and the page size limit, fill
// their pages well (also shapes whose rectangles are mostly empty), and the padding around packed
// charts keeps a gutter between any two.

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "nodes/common/atlas_packer.h"
#include "nodes/bake/chart_footprint.h"

namespace utx::nodes::bake {
namespace {

void expect_valid_packing(const std::vector<RectSize>& rects, const PackedAtlas& atlas, int max_size) {
  ASSERT_EQ(atlas.placements.size(), rects.size());
  for (const RectSize& page : atlas.pages) {
    EXPECT_LE(page.width, max_size);
    EXPECT_LE(page.height, max_size);
  }
  std::vector<std::vector<std::uint8_t>> used(atlas.pages.size());
  for (std::size_t p = 0; p < atlas.pages.size(); ++p)
    used[p].assign(static_cast<std::size_t>(atlas.pages[p].width) * atlas.pages[p].height, 0);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const Placement& at = atlas.placements[i];
    ASSERT_GE(at.page, 0);
    ASSERT_LT(static_cast<std::size_t>(at.page), atlas.pages.size());
    const RectSize& page = atlas.pages[static_cast<std::size_t>(at.page)];
    ASSERT_GE(at.x, 0);
    ASSERT_GE(at.y, 0);
    ASSERT_LE(at.x + rects[i].width, page.width) << "rect " << i;
    ASSERT_LE(at.y + rects[i].height, page.height) << "rect " << i;
    for (int y = at.y; y < at.y + rects[i].height; ++y)
      for (int x = at.x; x < at.x + rects[i].width; ++x) {
        auto& cell = used[static_cast<std::size_t>(at.page)][static_cast<std::size_t>(y) * page.width + x];
        ASSERT_EQ(cell, 0) << "rect " << i << " overlaps another at " << x << "," << y;
        cell = 1;
      }
  }
}

TEST(AtlasPacker, ManySmallChartsPackDenselyWithoutOverlap) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> side(3, 40);
  std::vector<RectSize> rects(3000);
  for (auto& r : rects) r = {side(rng), side(rng)};
  const PackedAtlas atlas = pack_rectangles(rects, 2048);  // ~1.4M texels
  expect_valid_packing(rects, atlas, 2048);
  EXPECT_EQ(atlas.pages.size(), 1u);
  EXPECT_GT(atlas.fill(), 0.85);
}

TEST(AtlasPacker, OverflowOpensMorePagesWithinTheLimit) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> side(10, 120);
  std::vector<RectSize> rects(800);
  for (auto& r : rects) r = {side(rng), side(rng)};
  const PackedAtlas atlas = pack_rectangles(rects, 512);  // ~3.4M texels: at least 13 pages
  expect_valid_packing(rects, atlas, 512);
  EXPECT_GE(atlas.pages.size(), 13u);
  EXPECT_GT(atlas.fill(), 0.75);
}

TEST(AtlasPacker, FewLargeChartsStillFit) {
  const std::vector<RectSize> rects = {{500, 300}, {500, 300}, {120, 600}, {1, 1}, {600, 600}};
  const PackedAtlas atlas = pack_rectangles(rects, 1000);
  expect_valid_packing(rects, atlas, 1000);
}

TEST(AtlasPacker, ChartLargerThanThePageIsRejectedNamingIt) {
  try {
    pack_rectangles({{10, 10}, {70, 20}}, 64);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chart 1"), std::string::npos) << e.what();
  }
}

// Paints every shape's column spans onto its page; fails on a texel painted twice or outside.
void expect_disjoint_shapes(const std::vector<ColumnProfile>& shapes, const PackedAtlas& atlas, int max_size) {
  ASSERT_EQ(atlas.placements.size(), shapes.size());
  std::vector<std::vector<std::int32_t>> owner(atlas.pages.size());
  for (std::size_t p = 0; p < atlas.pages.size(); ++p) {
    EXPECT_LE(atlas.pages[p].width, max_size);
    EXPECT_LE(atlas.pages[p].height, max_size);
    owner[p].assign(static_cast<std::size_t>(atlas.pages[p].width) * atlas.pages[p].height, -1);
  }
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Placement& at = atlas.placements[i];
    ASSERT_GE(at.page, 0);
    ASSERT_LT(static_cast<std::size_t>(at.page), atlas.pages.size());
    const RectSize& page = atlas.pages[static_cast<std::size_t>(at.page)];
    for (int c = 0; c < shapes[i].width; ++c)
      for (int r = shapes[i].top[static_cast<std::size_t>(c)]; r < shapes[i].bottom[static_cast<std::size_t>(c)]; ++r) {
        const int x = at.x + c, y = at.y + r;
        ASSERT_TRUE(x >= 0 && y >= 0 && x < page.width && y < page.height) << "shape " << i << " leaves its page";
        auto& cell = owner[static_cast<std::size_t>(at.page)][static_cast<std::size_t>(y) * page.width + x];
        ASSERT_EQ(cell, -1) << "shape " << i << " overlaps shape " << cell << " at " << x << "," << y;
        cell = static_cast<std::int32_t>(i);
      }
  }
}

// Right triangles (both diagonals) and discs: half their rectangles or more is empty, so packing
// rectangles cannot fill a page beyond about 60 %.
std::vector<ColumnProfile> irregular_shapes(std::mt19937& rng, int count) {
  std::uniform_int_distribution<int> side(8, 90), kind(0, 2);
  std::vector<ColumnProfile> shapes;
  for (int n = 0; n < count; ++n) {
    const int w = side(rng), h = side(rng), k = kind(rng);
    ColumnProfile s = ColumnProfile::rectangle(w, h);
    for (int c = 0; c < w; ++c) {
      const double t = (c + 0.5) / w;
      auto& top = s.top[static_cast<std::size_t>(c)];
      auto& bottom = s.bottom[static_cast<std::size_t>(c)];
      if (k == 0) top = static_cast<int>(t * (h - 1));             // empty above the diagonal
      else if (k == 1) bottom = 1 + static_cast<int>(t * (h - 1));  // empty below it
      else {
        const double half = std::sqrt(std::max(0.0, 1.0 - (2 * t - 1) * (2 * t - 1))) * h / 2;
        top = std::clamp(static_cast<int>(std::floor(h / 2.0 - half)), 0, h - 1);
        bottom = std::clamp(static_cast<int>(std::ceil(h / 2.0 + half)), top + 1, h);
      }
    }
    shapes.push_back(std::move(s));
  }
  return shapes;
}

TEST(AtlasPacker, ShapesWithMostlyEmptyRectanglesInterlock) {
  std::mt19937 rng(3);
  const std::vector<ColumnProfile> shapes = irregular_shapes(rng, 300);
  std::uint64_t rectangles = 0;
  for (const auto& s : shapes) rectangles += static_cast<std::uint64_t>(s.width) * s.height;
  const PackedAtlas atlas = pack_profiles(shapes, 4096);
  expect_disjoint_shapes(shapes, atlas, 4096);
  ASSERT_EQ(atlas.pages.size(), 1u);
  EXPECT_GT(atlas.fill(), 0.8);
  // Smaller than the rectangles alone, which no rectangle packer could do.
  EXPECT_LT(atlas.page_texels, rectangles * 0.85);
}

TEST(AtlasPacker, OneSpreadOutShapeAmongSmallOnesKeepsThePageFull) {
  // A ring-like shape (two tall columns joined at the bottom) as large as the rest together: the
  // small shapes must go inside it.
  ColumnProfile u = ColumnProfile::rectangle(400, 400);
  for (int c = 40; c < 360; ++c) u.top[static_cast<std::size_t>(c)] = 360;
  std::mt19937 rng(5);
  std::vector<ColumnProfile> shapes = irregular_shapes(rng, 150);
  shapes.insert(shapes.begin(), u);
  const PackedAtlas atlas = pack_profiles(shapes, 2048);
  expect_disjoint_shapes(shapes, atlas, 2048);
  EXPECT_GT(atlas.fill(), 0.75);
}

TEST(AtlasPacker, ThousandsOfEqualSquaresFillTheGapsAndThePage) {
  // Bake's charts for faces without a photo: thousands of equal squares after a few large shapes.
  std::mt19937 rng(9);
  std::vector<ColumnProfile> shapes = irregular_shapes(rng, 40);
  for (int n = 0; n < 6000; ++n) shapes.push_back(ColumnProfile::rectangle(6, 6));
  const PackedAtlas atlas = pack_profiles(shapes, 4096);
  expect_disjoint_shapes(shapes, atlas, 4096);
  EXPECT_EQ(atlas.pages.size(), 1u);
  EXPECT_GT(atlas.fill(), 0.9);
}

TEST(AtlasPacker, MalformedSpansAreRejectedNamingTheChart) {
  ColumnProfile bad = ColumnProfile::rectangle(4, 4);
  bad.bottom[2] = 5;
  try {
    pack_profiles({ColumnProfile::rectangle(3, 3), bad}, 64);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chart 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column 2"), std::string::npos) << e.what();
  }
}

// Random blobs of covered texels, as a chart's faces cover them.
std::vector<std::uint8_t> random_blob(std::mt19937& rng, int w, int h) {
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(w) * h, 0);
  std::uniform_real_distribution<double> unit(0, 1);
  const int discs = 1 + static_cast<int>(unit(rng) * 4);
  for (int d = 0; d < discs; ++d) {
    const double cx = unit(rng) * w, cy = unit(rng) * h, r = 1 + unit(rng) * std::min(w, h) / 2.5;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if ((i + 0.5 - cx) * (i + 0.5 - cx) + (j + 0.5 - cy) * (j + 0.5 - cy) <= r * r)
          covered[static_cast<std::size_t>(j) * w + i] = 1;
  }
  covered[static_cast<std::size_t>(h / 2) * w + w / 2] = 1;  // never empty
  return covered;
}

TEST(AtlasPacker, PaddedChartsKeepAGutterOfTwiceThePaddingBetweenTheirTexels) {
  // What Bake relies on: each chart's covered texels dilated by the padding (the texels it
  // writes) lie inside its profile, so after packing no two charts' dilated texels meet, and
  // texels of different charts are more than 2 x padding apart.
  constexpr int kPadding = 2;
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> side(3, 60);
  std::vector<std::vector<std::uint8_t>> masks;
  std::vector<ColumnProfile> shapes;
  for (int n = 0; n < 300; ++n) {
    const int w = side(rng) + 2 * kPadding, h = side(rng) + 2 * kPadding;
    masks.push_back(random_blob(rng, w, h));
    shapes.push_back(dilated_column_profile(masks.back(), w, h, kPadding));
  }
  const PackedAtlas atlas = pack_profiles(shapes, 2048);
  expect_disjoint_shapes(shapes, atlas, 2048);
  std::vector<std::vector<std::int32_t>> owner(atlas.pages.size());
  for (std::size_t p = 0; p < atlas.pages.size(); ++p)
    owner[p].assign(static_cast<std::size_t>(atlas.pages[p].width) * atlas.pages[p].height, -1);
  for (std::size_t n = 0; n < shapes.size(); ++n) {
    const int w = shapes[n].width, h = shapes[n].height;
    const Placement& at = atlas.placements[n];
    const RectSize& page = atlas.pages[static_cast<std::size_t>(at.page)];
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        bool near = false;  // within kPadding 8-neighbour steps of a covered texel
        for (int y = std::max(0, j - kPadding); y <= std::min(h - 1, j + kPadding) && !near; ++y)
          for (int x = std::max(0, i - kPadding); x <= std::min(w - 1, i + kPadding) && !near; ++x)
            near = masks[n][static_cast<std::size_t>(y) * w + x] != 0;
        if (!near) continue;
        ASSERT_GE(j, shapes[n].top[static_cast<std::size_t>(i)]) << "chart " << n << " writes above its profile";
        ASSERT_LT(j, shapes[n].bottom[static_cast<std::size_t>(i)]) << "chart " << n << " writes below its profile";
        auto& cell = owner[static_cast<std::size_t>(at.page)][static_cast<std::size_t>(at.y + j) * page.width + at.x + i];
        ASSERT_EQ(cell, -1) << "the padding of charts " << cell << " and " << n << " meet";
        cell = static_cast<std::int32_t>(n);
      }
  }
}

}  // namespace
}  // namespace utx::nodes::bake
