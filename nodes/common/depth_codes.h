#pragma once
// How a depth map is stored: 16-bit codes spread evenly over the depth range of that map. The
// error is then bounded in scene units, the units of the depth test's zone of uncertainty, and is
// far below it; half floats would err by a fixed fraction of the depth itself, which on an aerial
// survey (depths much larger than their range) is of the order of the whole zone.

#include <cstdint>
#include <vector>

namespace utx::nodes {

struct DepthCodes {
  static constexpr std::uint16_t kNoSurface = 65535;  // +inf in the map: nothing rendered there
  static constexpr std::uint16_t kLargestDepthCode = 65534;

  double nearest = 0;  // the depth of code 0
  double step = 0;     // depth between two consecutive codes (0 when the map holds one depth)

  // Codes for depths in [nearest, farthest] (finite, nearest <= farthest).
  static DepthCodes spanning(float nearest, float farthest);

  // The code nearest to `depth` (clamped to the range); kNoSurface for +inf (or NaN).
  std::uint16_t encode(float depth) const;
  float decode(std::uint16_t code) const;  // +inf for kNoSurface
  // Bound of |decode(encode(d)) - d| for every d in the range: half a step, and the float
  // rounding of the decoded depth.
  float max_error() const;
};

// The codes of a whole buffer of depths (+inf where empty), as written to disk.
std::vector<std::uint16_t> encode_depths(const std::vector<float>& depth, const DepthCodes& codes);

}  // namespace utx::nodes
