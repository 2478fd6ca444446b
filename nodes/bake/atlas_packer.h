#pragma once
// Packs chart rectangles into atlas pages with a skyline packer (bottom-left, best fit), largest
// first. Pages are at most max_size on each side; the last page is shrunk to what it holds.

#include <array>
#include <cstdint>
#include <vector>

namespace utx::nodes::bake {

struct RectSize {
  int width = 0, height = 0;
};

struct Placement {
  int page = -1, x = 0, y = 0;
};

struct PackedAtlas {
  std::vector<Placement> placements;  // one per input rectangle, same order
  std::vector<RectSize> pages;
  std::uint64_t used_texels = 0;  // sum of the rectangles' areas
  std::uint64_t page_texels = 0;  // sum of the pages' areas
  double fill() const { return page_texels == 0 ? 0.0 : static_cast<double>(used_texels) / page_texels; }
};

// Throws std::invalid_argument when a rectangle is larger than max_size.
PackedAtlas pack_rectangles(const std::vector<RectSize>& rects, int max_size);

}  // namespace utx::nodes::bake
