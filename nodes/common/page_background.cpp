#include "nodes/common/page_background.h"

#include <algorithm>
#include <cstring>

namespace utx::nodes {

void fill_unwritten_texels(PageImage& page) {
  const int w = page.width, h = page.height;
  std::vector<std::uint8_t> row_has(static_cast<std::size_t>(h), 0);
  for (int j = 0; j < h; ++j) {
    const std::uint8_t* written = &page.written[static_cast<std::size_t>(j) * w];
    std::uint8_t* rgb = &page.srgb8[static_cast<std::size_t>(j) * w * 3];
    int previous = -1;  // last written texel to the left
    for (int i = 0; i <= w; ++i) {
      if (i < w && !written[i]) continue;
      // Texels (previous, i) are unwritten: each half takes its nearer written end.
      const int first = previous + 1, end = i;
      for (int k = first; k < end; ++k) {
        const int source = previous < 0 ? i : (i == w || k - previous <= i - k) ? previous : i;
        if (source < 0 || source >= w) break;  // the row has no written texel
        std::memcpy(rgb + 3 * k, rgb + 3 * source, 3);
      }
      previous = i;
    }
    row_has[static_cast<std::size_t>(j)] =
        std::find(written, written + w, std::uint8_t{1}) != written + w ? 1 : 0;
  }
  // Whole rows without a written texel copy the nearest row that has one (above on ties).
  int above = -1;
  for (int j = 0; j < h; ++j) {
    if (row_has[static_cast<std::size_t>(j)]) {
      above = j;
      continue;
    }
    int below = j + 1;
    while (below < h && !row_has[static_cast<std::size_t>(below)]) ++below;
    const int source = above < 0 ? (below < h ? below : -1) : (below >= h || j - above <= below - j) ? above : below;
    if (source < 0) return;  // nothing written on the page
    std::memcpy(&page.srgb8[static_cast<std::size_t>(j) * w * 3], &page.srgb8[static_cast<std::size_t>(source) * w * 3],
                static_cast<std::size_t>(w) * 3);
  }
}

}  // namespace utx::nodes
