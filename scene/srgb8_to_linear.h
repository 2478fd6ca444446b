#pragma once
// The linear value of each 8-bit sRGB code, computed once: 8-bit photos and atlas pages are
// decoded through this table rather than a pow per sample.

#include <array>

namespace utx::scene {

const std::array<float, 256>& srgb8_to_linear_table();

}  // namespace utx::scene
