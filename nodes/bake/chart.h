#pragma once
// Charts: the pieces of a tile's surface that each get one rectangle of an atlas page. A chart is
// laid out by the projection of its faces into their photo, so every texel maps to a photo pixel
// by a scale and an offset; a patch whose projection folds or wraps onto itself is split into
// several charts so that no two faces of a chart share texels.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"
#include "scene/scene.h"
#include "nodes/common/texture_patches.h"

namespace utx::nodes::bake {

struct Chart {
  std::int32_t view = -1;                      // -1: one face filled without a photo (fill_chart.h)
  std::uint32_t patch = 0;                     // index into TexturePatches::patches
  std::vector<std::uint32_t> faces;            // tile faces, ascending
  std::vector<std::uint32_t> vertices;         // tile vertices used, ascending
  std::vector<std::array<std::uint32_t, 3>> corners;  // per face: indices into `vertices`
  // Per chart vertex: position in chart texels (texel (i, j) covers [i, i+1) x [j, j+1)).
  std::vector<Eigen::Vector2d> texel_uv;
  int width = 0, height = 0;  // the chart's rectangle, padding included
  // A chart texel coordinate c corresponds to photo pixel (c + origin) / scale.
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double scale = 1;
  bool scaled_to_fit = false;
  // Placement, filled by the packer.
  int page = -1, x = 0, y = 0;
};

struct ChartOptions {
  double texel_density = 1.0;  // chart texels per photo pixel
  int padding = 2;             // texels of dilation around every chart
  int max_size = 8192;         // a chart never exceeds this, padding included
};

struct PatchCharts {
  std::vector<Chart> charts;
  std::vector<std::uint32_t> unprojectable_faces;  // behind the camera or not finite: left untextured
  std::size_t split_faces = 0;                     // faces that had to leave the patch's first chart
};

// Projects the patch into views[patch.view] and cuts it into overlap-free, connected charts.
PatchCharts make_patch_charts(const scene::TriangleMesh& mesh, const scene::View& view,
                              const TexturePatch& patch, std::uint32_t patch_index, const ChartOptions& options);

}  // namespace utx::nodes::bake
