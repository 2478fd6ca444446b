#include "scene/georeference.h"

#include <cmath>
#include <numbers>

namespace utx::scene {
namespace {

constexpr double kSemiMajor = 6378137.0;              // WGS84 a, metres
constexpr double kFlattening = 1.0 / 298.257223563;   // WGS84 f
constexpr double kEccentricity2 = kFlattening * (2.0 - kFlattening);

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

Eigen::Vector3d geodetic_to_ecef(const Georeference& g) {
  const double lat = radians(g.lat), lon = radians(g.lon);
  const double n = kSemiMajor / std::sqrt(1.0 - kEccentricity2 * std::sin(lat) * std::sin(lat));
  return {(n + g.height) * std::cos(lat) * std::cos(lon), (n + g.height) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kEccentricity2) + g.height) * std::sin(lat)};
}

Eigen::Matrix4d enu_to_ecef(const Georeference& g) {
  const double lat = radians(g.lat), lon = radians(g.lon);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = Eigen::Vector3d(-std::sin(lon), std::cos(lon), 0.0);
  m.block<3, 1>(0, 1) = Eigen::Vector3d(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  m.block<3, 1>(0, 2) = Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  m.block<3, 1>(0, 3) = geodetic_to_ecef(g);
  return m;
}

}  // namespace utx::scene
