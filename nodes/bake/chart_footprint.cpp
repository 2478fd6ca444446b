#include "nodes/bake/chart_footprint.h"

namespace utx::nodes::bake {

ColumnProfile photo_chart_profile(const Chart& chart, int padding) {
  const std::vector<std::uint8_t> covered = visit_covered_texels(chart, [](int, int, std::size_t, double, double, double) {});
  return dilated_column_profile(covered, chart.width, chart.height, padding);
}

}  // namespace utx::nodes::bake
