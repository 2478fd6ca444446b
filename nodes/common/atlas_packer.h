#pragma once
// Packs chart shapes into atlas pages. Each chart is described, column by column, by the rows its
// texels span, and goes, tallest first, to the lowest position (ties: leftmost) where none of its
// column spans meets a span already on the page, under overhangs too; so charts interlock and the
// empty corners of irregular charts hold others. Pages are at most max_size on each side; each is
// shrunk to what it holds.

#include <cstdint>
#include <vector>

namespace utx::nodes {

struct RectSize {
  int width = 0, height = 0;
};

// A shape inside a width x height rectangle: per column i, the rows [top[i], bottom[i]) it may
// write (top == bottom: none). Texels of the rectangle outside those spans may hold other charts.
struct ColumnProfile {
  int width = 0, height = 0;
  std::vector<int> top, bottom;
  std::uint64_t texels() const;
  static ColumnProfile rectangle(int width, int height);
};

// The column spans of the texels marked in `covered` (width * height, row-major) dilated by
// `padding` 8-neighbour steps: what the packer keeps apart.
ColumnProfile dilated_column_profile(const std::vector<std::uint8_t>& covered, int width, int height, int padding);

struct Placement {
  int page = -1, x = 0, y = 0;
};

struct PackedAtlas {
  std::vector<Placement> placements;  // one per input shape, same order
  std::vector<RectSize> pages;
  std::uint64_t used_texels = 0;  // sum of the shapes' column spans
  std::uint64_t page_texels = 0;  // sum of the pages' areas
  double fill() const { return page_texels == 0 ? 0.0 : static_cast<double>(used_texels) / page_texels; }
};

// Throws std::invalid_argument naming the shape when one is larger than max_size or malformed.
PackedAtlas pack_profiles(const std::vector<ColumnProfile>& shapes, int max_size);

// Rectangles as full shapes.
PackedAtlas pack_rectangles(const std::vector<RectSize>& rects, int max_size);

}  // namespace utx::nodes
