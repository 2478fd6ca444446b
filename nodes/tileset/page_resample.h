#pragma once
// Atlas pages of a coarser level: the finer level's PNG halved in each direction (OpenImageIO's
// resize, its default filter for shrinking), in memory. Texture coordinates stay valid, since
// they are relative to the page.

#include <cstdint>
#include <vector>

namespace utx::nodes::tileset {

struct PageSize {
  int width = 0, height = 0;
};

// Throws std::runtime_error when the bytes are not a PNG.
PageSize png_size(const std::vector<std::uint8_t>& png);

// The page at ceil(width / 2) x ceil(height / 2), never below `min_side` (nor above the input).
std::vector<std::uint8_t> halve_png(const std::vector<std::uint8_t>& png, int min_side);

}  // namespace utx::nodes::tileset
