#pragma once
// Charts for the faces filled from their surroundings (nodes/bake/unseen_fill.h): each such face
// gets a small square chart of its own in which the face is a right triangle, and every texel of
// the square holds the face's vertex colours interpolated (and extrapolated) linearly at the
// texel's centre. A linear function is reproduced exactly by bilinear filtering, so the face
// shows its interpolated vertex colours whatever the texel size, and the square's margin doubles
// as the padding that keeps filtering from reaching another chart.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/bake/chart.h"
#include "nodes/bake/chart_sampler.h"
#include "scene/mesh.h"

namespace utx::nodes::bake {

// The side of the triangle's legs in texels.
inline constexpr int kFillChartLegTexels = 2;

// A chart with view -1 holding one face; vertices, corners and texel_uv as for photo charts.
Chart make_fill_chart(const scene::TriangleMesh& mesh, std::uint32_t face, int padding);

// Fills the chart's rectangle at (chart.x, chart.y) of `page`. `vertex_colour` is indexed by tile
// vertex, linear RGB. Returns the texels whose centre lies inside the face.
std::size_t bake_fill_chart(const Chart& chart, const std::vector<Eigen::Vector3f>& vertex_colour, PageImage& page);

}  // namespace utx::nodes::bake
