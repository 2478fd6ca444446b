#pragma once
// The texels of a page that no chart writes, filled from the written texels nearest to them in
// their row (rows without any from the nearest row that has some), for JPEG pages: a chart's edge
// against black rings across the 8 x 8 blocks of the encoder and into the chart, and the smooth
// fill also compresses better. Written texels are not changed.

#include "nodes/bake/chart_sampler.h"

namespace utx::nodes::bake {

// page.written must hold one flag per texel; nothing happens on a page without written texels.
void fill_unwritten_texels(PageImage& page);

}  // namespace utx::nodes::bake
