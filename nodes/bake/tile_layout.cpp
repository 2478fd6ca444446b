#include "nodes/bake/tile_layout.h"

namespace utx::nodes::bake {

void index_faces(TileLayout& layout) {
  const std::size_t num_faces = layout.mesh->num_faces();
  layout.face_chart.assign(num_faces, kNoChart);
  layout.face_slot.assign(num_faces, 0);
  for (std::size_t c = 0; c < layout.charts.size(); ++c) {
    const Chart& chart = layout.charts[c];
    for (std::size_t k = 0; k < chart.faces.size(); ++k) {
      layout.face_chart[chart.faces[k]] = static_cast<std::uint32_t>(c);
      layout.face_slot[chart.faces[k]] = static_cast<std::uint32_t>(k);
    }
  }
  layout.groups.assign(layout.pages.size() + 1, MaterialGroup{});
  for (std::size_t p = 0; p < layout.pages.size(); ++p) layout.groups[p].page = static_cast<int>(p);
  for (std::uint32_t f = 0; f < num_faces; ++f) {
    const std::uint32_t c = layout.face_chart[f];
    layout.groups[c == kNoChart ? layout.pages.size() : static_cast<std::size_t>(layout.charts[c].page)].faces.push_back(f);
  }
  if (layout.groups.back().faces.empty()) layout.groups.pop_back();
}

}  // namespace utx::nodes::bake
