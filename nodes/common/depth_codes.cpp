#include "nodes/common/depth_codes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::nodes {

DepthCodes DepthCodes::spanning(float nearest, float farthest) {
  DepthCodes c;
  c.nearest = nearest;
  c.step = (double(farthest) - double(nearest)) / kLargestDepthCode;
  return c;
}

std::uint16_t DepthCodes::encode(float depth) const {
  if (!std::isfinite(depth)) return kNoSurface;
  if (!(step > 0)) return 0;
  const double code = std::round((double(depth) - nearest) / step);
  return static_cast<std::uint16_t>(std::clamp(code, 0.0, double(kLargestDepthCode)));
}

float DepthCodes::decode(std::uint16_t code) const {
  if (code == kNoSurface) return std::numeric_limits<float>::infinity();
  return static_cast<float>(nearest + step * code);
}

float DepthCodes::max_error() const {
  const double farthest = std::abs(nearest + step * kLargestDepthCode);
  // Half a step from the rounding to a code, half a float ulp (2^-24 relative) from the decoding;
  // the sum rounded up to a float.
  return std::nextafter(static_cast<float>(0.5 * step + farthest * 0x1p-24), std::numeric_limits<float>::infinity());
}

std::vector<std::uint16_t> encode_depths(const std::vector<float>& depth, const DepthCodes& codes) {
  std::vector<std::uint16_t> out(depth.size());
  std::transform(depth.begin(), depth.end(), out.begin(), [&](float d) { return codes.encode(d); });
  return out;
}

}  // namespace utx::nodes
