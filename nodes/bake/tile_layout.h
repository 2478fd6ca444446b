#pragma once
// The textured tile as the writers see it: the mesh, its charts placed on pages, and the order
// in which faces are written (grouped by material: page 0, page 1, ..., then untextured). OBJ,
// glTF and the per-face sidecar all use that one order.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/common/atlas_packer.h"
#include "nodes/bake/chart.h"
#include "scene/mesh.h"

namespace utx::nodes::bake {

inline constexpr std::uint32_t kNoChart = UINT32_MAX;

// How atlas pages are stored: PNG (lossless) or JPEG (a sixth of the bytes or less, for viewers).
enum class PageFormat { Png, Jpeg };

// sRGB mid-grey: the colour of faces no photo textures.
inline constexpr float kUntexturedSrgb = 0.5f;

struct MaterialGroup {
  int page = -1;                      // -1: the untextured material
  std::vector<std::uint32_t> faces;   // tile faces, ascending
};

struct TileLayout {
  std::string tile_id;
  const scene::TriangleMesh* mesh = nullptr;  // in the scene's local frame
  // The local frame's origin in the user's frame (scene::Scene::origin): the writers add it back,
  // so every file is in the coordinates the user gave.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Chart> charts;                // placed
  std::vector<RectSize> pages;
  std::vector<std::uint32_t> face_chart;    // per tile face: chart index or kNoChart
  std::vector<std::uint32_t> face_slot;     // per tile face: its position in the chart's face list
  std::vector<MaterialGroup> groups;        // output order
  // Per face of `mesh`: the tile face it is, or a piece of (cell_delivery.h); empty: the tile's
  // own faces, each itself.
  std::vector<std::uint32_t> source_face;
  std::uint32_t tile_face(std::uint32_t f) const { return source_face.empty() ? f : source_face[f]; }

  PageFormat page_format = PageFormat::Png;

  std::string page_file(int page) const {
    return tile_id + "_page" + std::to_string(page) + (page_format == PageFormat::Jpeg ? ".jpg" : ".png");
  }
  const char* page_mime_type() const { return page_format == PageFormat::Jpeg ? "image/jpeg" : "image/png"; }
  // Texture coordinate of a chart vertex in page texels (continuous; texel i's centre at i + 0.5).
  Eigen::Vector2d page_texel(const Chart& chart, std::uint32_t chart_vertex) const {
    return chart.texel_uv[chart_vertex] + Eigen::Vector2d(chart.x, chart.y);
  }
};

// Fills face_chart, face_slot and groups from the placed charts.
void index_faces(TileLayout& layout);

}  // namespace utx::nodes::bake
