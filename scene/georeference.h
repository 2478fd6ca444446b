#pragma once
// Where a scene's local frame lies on the Earth: scene.json's optional
//   "georeference": {"lat": degrees, "lon": degrees, "height": metres}
// names the origin of a local east-north-up frame (x east, y north, z up, metres) on the WGS84
// ellipsoid. Outputs that place the scene on a globe (the 3D Tiles tileset's root transform) use
// enu_to_ecef; without a georeference they use the identity.

#include <Eigen/Core>

namespace utx::scene {

struct Georeference {
  double lat = 0;     // geodetic latitude, degrees, [-90, 90]
  double lon = 0;     // longitude, degrees, [-180, 180]
  double height = 0;  // above the WGS84 ellipsoid, metres
};

// Earth-centred, Earth-fixed (WGS84) position of a geodetic point.
Eigen::Vector3d geodetic_to_ecef(const Georeference& g);
// The rigid transform from the local ENU frame at `g` to ECEF (columns: east, north, up, origin).
Eigen::Matrix4d enu_to_ecef(const Georeference& g);

}  // namespace utx::scene
