#include "nodes/tileset/level0_pages.h"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "nodes/common/page_background.h"
#include "nodes/common/triangle_raster.h"
#include "nodes/tileset/page_resample.h"

namespace utx::nodes::tileset {
namespace {

// Bake's default padding: the texels it samples around each chart, kept as they are.
constexpr int kKeptPadding = 2;

// One flag per texel of page `page`: covered by a face of a primitive on it, or within
// kKeptPadding texels of one.
std::vector<std::uint8_t> covered_texels(const LodMesh& mesh, int page, int width, int height) {
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(width) * height, 0);
  const auto mark = [&](int i, int j) {
    if (i >= 0 && j >= 0 && i < width && j < height) covered[static_cast<std::size_t>(j) * width + i] = 1;
  };
  for (const LodPrimitive& p : mesh.primitives) {
    if (p.page != page || p.texcoords.empty()) continue;
    for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
      // glTF texture coordinates: texel (i, j)'s centre is ((i + 0.5) / W, (j + 0.5) / H).
      const auto texel = [&](std::uint32_t v) {
        return Eigen::Vector2d(static_cast<double>(p.texcoords[v].x()) * width, static_cast<double>(p.texcoords[v].y()) * height);
      };
      const Eigen::Vector2d a = texel(p.indices[f]), b = texel(p.indices[f + 1]), c = texel(p.indices[f + 2]);
      rasterize_triangle(a, b, c, width, height, [&](int i, int j, double, double, double) { mark(i, j); });
      const Eigen::Vector2i centre = centroid_texel(a, b, c, width, height);
      mark(centre.x(), centre.y());
    }
  }
  // Dilated by kKeptPadding, rows then columns.
  std::vector<std::uint8_t> rows(covered.size(), 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      if (covered[static_cast<std::size_t>(j) * width + i])
        for (int d = std::max(0, i - kKeptPadding); d <= std::min(width - 1, i + kKeptPadding); ++d)
          rows[static_cast<std::size_t>(j) * width + d] = 1;
  std::fill(covered.begin(), covered.end(), 0);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      if (rows[static_cast<std::size_t>(j) * width + i])
        for (int d = std::max(0, j - kKeptPadding); d <= std::min(height - 1, j + kKeptPadding); ++d)
          covered[static_cast<std::size_t>(d) * width + i] = 1;
  return covered;
}

}  // namespace

void encode_level0_pages(LodMesh& mesh, int jpeg_quality, JpegChroma chroma, bool halve) {
  if (halve) mesh.halved_pages.assign(mesh.pages.size(), {});
  tbb::parallel_for(std::size_t{0}, mesh.pages.size(), [&](std::size_t i) {
    std::vector<std::uint8_t>& bytes = mesh.pages[i];
    const bool encode = jpeg_quality > 0 && page_mime_type(bytes) == "image/png";
    if (!encode && !halve) return;
    DecodedPage decoded = decode_page(bytes);
    if (encode) {
      PageImage page;
      page.width = decoded.width;
      page.height = decoded.height;
      page.written = covered_texels(mesh, static_cast<int>(i), page.width, page.height);
      page.srgb8 = decoded.srgb8;
      fill_unwritten_texels(page);
      bytes = encode_page(page.srgb8, page.width, page.height, jpeg_quality, chroma);
    }
    // The PNG's own pixels (not the JPEG's), so the coarser levels carry no coding loss of level 0.
    if (halve) mesh.halved_pages[i] = halved(decoded);
  });
}

}  // namespace utx::nodes::tileset
