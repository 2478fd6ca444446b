#include "nodes/bake/faces_sidecar.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"

namespace utx::nodes::bake {

void write_faces_sidecar(const TileLayout& layout, const std::vector<scene::View>& views, const BakedTile& stats,
                         const FaceAdjustments& adjustments, const std::filesystem::path& path) {
  // Delivered faces name their tile face (the adjustments are per tile face); the tile's own faces
  // are themselves. (A delivery of no face names none.)
  if (layout.source_face.empty() && layout.mesh->num_faces() != 0 &&
      adjustments.per_tile_face.size() != layout.mesh->num_faces())
    throw std::invalid_argument(path.string() + ": " + std::to_string(adjustments.per_tile_face.size()) +
                                " face adjustments for " + std::to_string(layout.mesh->num_faces()) + " faces");
  for (std::uint32_t f : layout.source_face)
    if (f >= adjustments.per_tile_face.size())
      throw std::invalid_argument(path.string() + ": delivered face of tile face " + std::to_string(f) + " beyond the " +
                                  std::to_string(adjustments.per_tile_face.size()) + " face adjustments");
  // Only the views that texture something, in scene order.
  std::map<std::int32_t, int> view_slot;
  for (const Chart& chart : layout.charts)
    if (chart.view >= 0) view_slot.emplace(chart.view, 0);
  nlohmann::json names = nlohmann::json::array();
  for (auto& [view, slot] : view_slot) {
    slot = static_cast<int>(names.size());
    names.push_back(views[static_cast<std::size_t>(view)].name);
  }
  std::vector<int> face_view;
  std::vector<std::uint32_t> tile_face;
  std::vector<std::uint32_t> filled_faces;  // output positions of the faces filled without a photo
  std::vector<int> face_adjustment;  // in thousandths: integers keep the JSON of a large tile small
  face_view.reserve(layout.mesh->num_faces());
  tile_face.reserve(layout.mesh->num_faces());
  for (const MaterialGroup& group : layout.groups)
    for (auto f : group.faces) {
      const std::uint32_t c = layout.face_chart[f];
      const bool photo = c != kNoChart && layout.charts[c].view >= 0;
      if (c != kNoChart && !photo) filled_faces.push_back(static_cast<std::uint32_t>(face_view.size()));
      face_view.push_back(photo ? view_slot.at(layout.charts[c].view) : -1);
      tile_face.push_back(layout.tile_face(f));
      const Eigen::Vector3f& a = adjustments.per_tile_face[layout.tile_face(f)];
      for (int channel = 0; channel < 3; ++channel)
        face_adjustment.push_back(static_cast<int>(std::lround(1000.0f * a[channel])));
    }
  nlohmann::json pages = nlohmann::json::array();
  for (const RectSize& page : layout.pages) pages.push_back({page.width, page.height});
  const nlohmann::json doc = {
      {"tile", layout.tile_id},
      {"views", names},
      {"face_view", face_view},
      {"tile_face", tile_face},
      {"filled_faces", filled_faces},
      {"adjustment_model", adjustments.model == AdjustmentModel::LogGain ? "gain" : "offset"},
      {"face_adjustment", face_adjustment},
      {"stats",
       {{"faces", stats.faces},
        {"delivered_faces", stats.delivered_faces},
        {"dropped_faces", stats.dropped_faces},
        {"cut_faces", stats.cut_faces},
        {"textured_faces", stats.textured_faces},
        {"filled_faces", stats.filled_faces},
        {"untextured_faces", stats.untextured_faces},
        {"charts", stats.charts},
        {"split_faces", stats.split_faces},
        {"scaled_charts", stats.scaled_charts},
        {"pages", stats.pages},
        {"page_sizes", pages},
        {"page_texels", stats.page_texels},
        {"atlas_fill", stats.atlas_fill},
        {"covered_fill", stats.covered_fill},
        {"texel_ground_m", stats.texel_ground_m}}}};
  core::write_file_atomically(path, [&](std::ostream& out) { out << doc.dump() << '\n'; });
}

}  // namespace utx::nodes::bake
