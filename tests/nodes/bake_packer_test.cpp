// The atlas packer: rectangles never overlap, stay inside their page and the page size limit,
// and many small charts fill their pages well.

#include <random>

#include <gtest/gtest.h>

#include "nodes/bake/atlas_packer.h"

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

}  // namespace
}  // namespace utx::nodes::bake
