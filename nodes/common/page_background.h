#pragma once
// An atlas page being drawn, and its background: the texels that no chart writes, filled from the
// written texels nearest to them in their row (rows without any from the nearest row that has
// some), for JPEG pages: a chart's edge against black rings across the 8 x 8 blocks of the encoder
// and into the chart, and the smooth fill also compresses better. Written texels are not changed.

#include <cstdint>
#include <vector>

namespace utx::nodes {

struct PageImage {
  int width = 0, height = 0;
  // width * height * 3 sRGB-encoded bytes, row-major, top row first: a 4096² page is 48 MiB
  // this way against 192 MiB as linear floats, and the PNG holds these bytes anyway.
  std::vector<std::uint8_t> srgb8;
  // Empty, or one flag per texel that the chart bakes set where they write (for pages whose
  // unwritten texels are filled afterwards, fill_unwritten_texels).
  std::vector<std::uint8_t> written;
};

// page.written must hold one flag per texel; nothing happens on a page without written texels.
void fill_unwritten_texels(PageImage& page);

}  // namespace utx::nodes
