#pragma once
// Charts for a coarser level's own atlas (rebake_level.h). A coarser level has no photo to lay
// its charts out by, so each face goes to the axis its normal is closest to (±x, ±y, ±z), the
// faces of one axis that share edges form a chart, and the chart is the orthographic projection
// of its faces along that axis: every face keeps at least 1/√3 of its area and all keep one
// orientation. Faces whose texels another, non-adjacent face of the chart already holds (an
// overhang over the ground below it) leave for a chart of their own, so no two faces share
// texels. A chart longer than `max_side` is scaled down to fit.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace utx::nodes::tileset {

struct AxisChartOptions {
  double texel_size = 1;  // metres per texel
  int padding = 2;        // texels around the faces that texture filtering may reach
  int max_side = 4096;    // a chart never exceeds this, padding included
};

struct AxisChart {
  std::vector<std::uint32_t> faces;                   // surface faces, ascending
  std::vector<std::uint32_t> vertices;                // surface vertices used, in first use
  std::vector<std::array<std::uint32_t, 3>> corners;  // per face: indices into `vertices`
  std::vector<Eigen::Vector2d> texel_uv;              // per chart vertex, in chart texels
  int width = 0, height = 0;                          // padding included
  // width * height, row-major: for the texels whose centre lies inside a face, and the texel
  // under the centroid of a face too small to hold a centre (where no other face has it), which
  // face that is (index into `faces`); -1 elsewhere.
  std::vector<std::int32_t> texel_face;
  double texel_size = 1;  // metres per texel of this chart (larger when scaled to fit)
  int axis = 0;           // 2k for +k, 2k + 1 for -k (k: 0 x, 1 y, 2 z)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();

  // 1 where texel_face holds a face, 0 elsewhere: the texels the faces cover.
  std::vector<std::uint8_t> covered() const;
  // Where a point projects onto the chart, in its texels.
  Eigen::Vector2d texel_of(const Eigen::Vector3f& p) const;
  // How far a point lies along the chart's axis (larger: further out of the surface).
  double depth_of(const Eigen::Vector3f& p) const { return axis % 2 == 0 ? p[axis / 2] : -p[axis / 2]; }
  Eigen::Vector3f direction() const {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    d[axis / 2] = axis % 2 == 0 ? 1.0f : -1.0f;
    return d;
  }
};

// Throws std::invalid_argument for options that cannot make a chart (texel size not positive,
// max_side not above twice the padding).
std::vector<AxisChart> make_axis_charts(const std::vector<Eigen::Vector3f>& positions,
                                        const std::vector<std::uint32_t>& indices, const AxisChartOptions& options);

}  // namespace utx::nodes::tileset
