#include "report/palette.h"

#include <cmath>

namespace utx::report {

Eigen::Vector3f label_colour(std::int64_t label) {
  if (label < 0) return {1.f, 0.f, 1.f};
  const double golden = 0.6180339887498949;
  const double hue = std::fmod(0.13 + golden * static_cast<double>(label), 1.0) * 6.0;
  const double value = (label % 3 == 0) ? 0.95 : (label % 3 == 1 ? 0.75 : 0.55);
  const double saturation = 0.65;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double p = value * (1 - saturation), q = value * (1 - saturation * f), t = value * (1 - saturation * (1 - f));
  double r = value, g = t, b = p;
  switch (sector) {
    case 0: r = value; g = t; b = p; break;
    case 1: r = q; g = value; b = p; break;
    case 2: r = p; g = value; b = t; break;
    case 3: r = p; g = q; b = value; break;
    case 4: r = t; g = p; b = value; break;
    default: r = value; g = p; b = q; break;
  }
  return {static_cast<float>(r * r), static_cast<float>(g * g), static_cast<float>(b * b)};  // ~sRGB -> linear
}

}  // namespace utx::report
