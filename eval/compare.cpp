#include "eval/compare.h"

#include <algorithm>
#include <cmath>

namespace utx::eval {

void GainFit::add(const ImagePair& pair) {
  for (std::size_t p = 0; p < pair.valid.size(); ++p) {
    if (!pair.valid[p]) continue;
    for (int c = 0; c < 3; ++c) {
      const double r = pair.result[p * 3 + c], t = pair.reference[p * 3 + c];
      rr[c] += r * r;
      rt[c] += r * t;
    }
  }
}

std::array<double, 3> GainFit::gain() const {
  std::array<double, 3> g{1, 1, 1};
  for (int c = 0; c < 3; ++c)
    if (rr[c] > 0) g[c] = rt[c] / rr[c];
  return g;
}

double ErrorStats::psnr() const {
  if (pixels == 0) return 0;
  const double mse = squared / (3.0 * pixels);
  return mse > 0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
}
double ErrorStats::mae() const { return pixels ? absolute / (3.0 * pixels) : 0; }
double ErrorStats::gross_rate() const { return pixels ? static_cast<double>(gross) / pixels : 0; }
double ErrorStats::coverage() const { return reference_pixels ? static_cast<double>(pixels) / reference_pixels : 0; }

std::vector<float> pixel_errors(const ImagePair& pair, const std::array<double, 3>& gain) {
  std::vector<float> errors(pair.valid.size(), -1.0f);
  for (std::size_t p = 0; p < pair.valid.size(); ++p) {
    if (!pair.valid[p]) continue;
    double worst = 0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::fabs(gain[c] * pair.result[p * 3 + c] - pair.reference[p * 3 + c]));
    errors[p] = static_cast<float>(worst);
  }
  return errors;
}

ErrorStats error_stats(const ImagePair& pair, const std::array<double, 3>& gain, double gross_threshold,
                       const std::vector<std::uint8_t>& only) {
  ErrorStats s;
  for (std::size_t p = 0; p < pair.valid.size(); ++p) {
    if (pair.reference_mask[p]) ++s.reference_pixels;
    if (!pair.valid[p] || (!only.empty() && !only[p])) continue;
    ++s.pixels;
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = std::fabs(gain[c] * pair.result[p * 3 + c] - pair.reference[p * 3 + c]);
      s.squared += d * d;
      s.absolute += d;
      worst = std::max(worst, d);
    }
    if (worst > gross_threshold) ++s.gross;
  }
  return s;
}

std::vector<float> heat_map(const ImagePair& pair, const std::vector<float>& errors, float full_scale) {
  std::vector<float> rgb(errors.size() * 3, 0.0f);
  for (std::size_t p = 0; p < errors.size(); ++p) {
    float* out = &rgb[p * 3];
    if (!pair.reference_mask[p]) {
      out[0] = out[1] = out[2] = 0.2f;
    } else if (!pair.valid[p]) {
      out[0] = 0.0f, out[1] = 0.1f, out[2] = 0.6f;
    } else {
      const float e = std::clamp(errors[p] / full_scale, 0.0f, 1.0f);
      out[0] = std::min(1.0f, 2.0f * e);
      out[1] = std::max(0.0f, 2.0f * e - 1.0f);
      out[2] = 0.0f;
    }
  }
  return rgb;
}

std::vector<float> gained_result(const ImagePair& pair, const std::array<double, 3>& gain) {
  std::vector<float> rgb(pair.result.size(), 0.0f);
  for (std::size_t p = 0; p < pair.valid.size(); ++p) {
    if (pair.valid[p])
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = static_cast<float>(std::clamp(gain[c] * pair.result[p * 3 + c], 0.0, 1.0));
  }
  return rgb;
}

}  // namespace utx::eval
