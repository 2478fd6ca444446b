#pragma once
// Fills a chart's rectangle of an atlas page: every texel inside a face gets the photo's colour
// (bilinear, linear RGB) plus the colour adjustment interpolated barycentrically from the face's
// vertices; over `padding` texels around the faces, the adjustment is dilated and the photo
// sampled under each texel where the surface goes on beyond the chart's edge (padding_edges.h), so
// that texture filtering never reaches another chart and reads the photo's own continuation there;
// beyond an open edge of the surface the padding repeats the edge colour. Nothing else of the
// chart's rectangle is written: the packer may have put other charts there (chart_footprint.h).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/bake/chart.h"
#include "nodes/common/page_background.h"
#include "nodes/common/texture_patches.h"
#include "scene/image_store.h"

namespace utx::nodes::bake {

// The photo rectangle a chart samples from (clamped to the image; never empty).
scene::PixelRect chart_photo_rect(const Chart& chart, int image_width, int image_height);

// Writes only the chart's footprint (chart_footprint.h) at (chart.x, chart.y), which no other
// chart's footprint overlaps, so charts of one page can be baked concurrently. `adjustment` holds
// one adjustment per chart vertex, in `model`; `photo_edges` is photo_padding_edges() of the tile
// mesh. Returns the texels covered by faces.
std::size_t bake_chart(const Chart& chart, const scene::ImageRegion& photo, const std::vector<Eigen::Vector3f>& adjustment,
                       AdjustmentModel model, int padding, const std::vector<std::uint8_t>& photo_edges, PageImage& page);

}  // namespace utx::nodes::bake
