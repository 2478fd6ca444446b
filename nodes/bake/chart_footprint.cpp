#include "nodes/bake/chart_footprint.h"

#include <algorithm>

namespace utx::nodes::bake {

ColumnProfile dilated_column_profile(const std::vector<std::uint8_t>& covered, int width, int height, int padding) {
  // Per column the first and last covered row; the dilation reaches `padding` columns and rows
  // further, so each column's span is the extreme rows of its neighbourhood, widened.
  std::vector<int> first(static_cast<std::size_t>(width), height), last(static_cast<std::size_t>(width), -1);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      if (covered[static_cast<std::size_t>(j) * width + i]) {
        const std::size_t c = static_cast<std::size_t>(i);
        first[c] = std::min(first[c], j);
        last[c] = std::max(last[c], j);
      }
  ColumnProfile profile;
  profile.width = width;
  profile.height = height;
  profile.top.assign(static_cast<std::size_t>(width), 0);
  profile.bottom.assign(static_cast<std::size_t>(width), 0);
  for (int i = 0; i < width; ++i) {
    int lo = height, hi = -1;
    for (int c = std::max(0, i - padding); c <= std::min(width - 1, i + padding); ++c) {
      lo = std::min(lo, first[static_cast<std::size_t>(c)]);
      hi = std::max(hi, last[static_cast<std::size_t>(c)]);
    }
    if (hi < 0) continue;  // nothing within reach: the column stays empty
    profile.top[static_cast<std::size_t>(i)] = std::max(0, lo - padding);
    profile.bottom[static_cast<std::size_t>(i)] = std::min(height, hi + padding + 1);
  }
  return profile;
}

ColumnProfile photo_chart_profile(const Chart& chart, int padding) {
  const std::vector<std::uint8_t> covered = visit_covered_texels(chart, [](int, int, std::size_t, double, double, double) {});
  return dilated_column_profile(covered, chart.width, chart.height, padding);
}

}  // namespace utx::nodes::bake
