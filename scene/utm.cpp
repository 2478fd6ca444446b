#include "scene/utm.h"

#include <cmath>
#include <numbers>

namespace utx::scene {

GeodeticPosition utm_to_geodetic(const UtmPosition& utm) {
  constexpr double a = 6378137.0;
  constexpr double f = 1 / 298.257223563;
  constexpr double k0 = 0.9996;
  constexpr double n = f / (2 - f);
  constexpr double n2 = n * n, n3 = n2 * n;
  constexpr double A = a / (1 + n) * (1 + n2 / 4 + n2 * n2 / 64);
  constexpr double beta[3] = {n / 2 - 2 * n2 / 3 + 37 * n3 / 96, n2 / 48 + n3 / 15, 17 * n3 / 480};
  constexpr double delta[3] = {2 * n - 2 * n2 / 3 - 2 * n3, 7 * n2 / 3 - 8 * n3 / 5, 56 * n3 / 15};
  constexpr double degrees = 180 / std::numbers::pi;

  const double xi = (utm.northing - (utm.north ? 0.0 : 10000000.0)) / (k0 * A);
  const double eta = (utm.easting - 500000.0) / (k0 * A);
  double xi_prime = xi, eta_prime = eta;
  for (int j = 1; j <= 3; ++j) {
    xi_prime -= beta[j - 1] * std::sin(2 * j * xi) * std::cosh(2 * j * eta);
    eta_prime -= beta[j - 1] * std::cos(2 * j * xi) * std::sinh(2 * j * eta);
  }
  const double chi = std::asin(std::sin(xi_prime) / std::cosh(eta_prime));
  double phi = chi;
  for (int j = 1; j <= 3; ++j) phi += delta[j - 1] * std::sin(2 * j * chi);
  const double central_meridian = utm.zone * 6.0 - 183.0;

  GeodeticPosition out;
  out.lat = phi * degrees;
  out.lon = central_meridian + std::atan2(std::sinh(eta_prime), std::cos(xi_prime)) * degrees;
  if (out.lon > 180) out.lon -= 360;
  if (out.lon < -180) out.lon += 360;
  // Spherical approximations, for telling the user how far the grid is from east-north-up; they
  // are not used to place anything.
  const double dlon = out.lon - central_meridian;
  const double dlon_rad = std::remainder(dlon, 360.0) / degrees;
  out.convergence = std::atan(std::tan(dlon_rad) * std::sin(phi)) * degrees;
  const double b = std::cos(phi) * std::sin(dlon_rad);
  out.scale = k0 / std::sqrt(1 - b * b);
  return out;
}

}  // namespace utx::scene
