#pragma once
// Pixel comparisons shared by truth and held-out scoring: a per-channel gain fit (absolute
// exposure is arbitrary), error statistics, and an error heat map.

#include <array>
#include <cstdint>
#include <vector>

namespace utx::eval {

// One image pair: `valid` marks pixels where both the result and the reference exist.
struct ImagePair {
  int width = 0, height = 0;
  std::vector<float> result, reference;  // linear RGB, width*height*3
  std::vector<std::uint8_t> valid;
  std::vector<std::uint8_t> reference_mask;  // pixels the reference covers (for coverage)
};

// Sums for the least-squares gain g_c minimising sum (g_c r_c - t_c)^2.
struct GainFit {
  std::array<double, 3> rr{0, 0, 0}, rt{0, 0, 0};
  void add(const ImagePair& pair);
  std::array<double, 3> gain() const;
};

struct ErrorStats {
  double squared = 0, absolute = 0;  // sums over valid pixels and channels
  std::size_t pixels = 0, gross = 0, reference_pixels = 0;
  void add(const ErrorStats& o) {
    squared += o.squared, absolute += o.absolute, pixels += o.pixels, gross += o.gross, reference_pixels += o.reference_pixels;
  }
  double psnr() const;
  double mae() const;
  double gross_rate() const;
  double coverage() const;
};

// Largest channel difference after the gain, per pixel (-1 where not valid).
std::vector<float> pixel_errors(const ImagePair& pair, const std::array<double, 3>& gain);
// Over the valid pixels, or only those of them also set in `only` when it is not empty.
ErrorStats error_stats(const ImagePair& pair, const std::array<double, 3>& gain, double gross_threshold,
                       const std::vector<std::uint8_t>& only = {});

// Black (no error) to red to yellow at `full_scale`; grey outside the reference, blue where the
// reference has content the result does not cover. RGB floats for write_image.
std::vector<float> heat_map(const ImagePair& pair, const std::vector<float>& errors, float full_scale);
// Result (after the gain) with uncovered pixels black.
std::vector<float> gained_result(const ImagePair& pair, const std::array<double, 3>& gain);

}  // namespace utx::eval
