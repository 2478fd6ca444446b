#pragma once
// A PNG encoder for 8-bit pages written many times a run (Bake's atlas pages): every row stored
// with the "up" filter (each row minus the one above), compressed by libdeflate, and an sRGB chunk.
// libdeflate at a low level is both faster and smaller than zlib through libpng at its own.

#include <cstdint>
#include <vector>

namespace utx::scene {

// `pixels`: width*height*channels bytes (1 to 4 channels: grey, grey + alpha, RGB, RGBA), top row
// first; `level`: libdeflate's 0 (stored) to 12. Throws std::invalid_argument on a size or
// channel count PNG cannot hold or that does not match `pixels`.
std::vector<std::uint8_t> encode_png8(int width, int height, int channels, const std::vector<std::uint8_t>& pixels, int level);

}  // namespace utx::scene
