#pragma once
// Universal Transverse Mercator coordinates on WGS84 back to latitude and longitude: what a
// georeference given as "UTM zone + easting/northing" (OpenDroneMap's coords.txt) needs to become
// scene.json's {"lat", "lon"}. Krüger's series to the third order in the third flattening: about
// a millimetre within the zone.

namespace utx::scene {

struct UtmPosition {
  int zone = 0;          // 1..60
  bool north = true;     // hemisphere
  double easting = 0;    // metres, false easting 500 km included
  double northing = 0;   // metres, false northing 10,000 km included in the south
};

struct GeodeticPosition {
  double lat = 0;  // degrees
  double lon = 0;  // degrees, [-180, 180]
  // At this point, the angle between true north and grid north (degrees) and the grid's scale
  // factor, approximately: what taking the UTM grid as an east-north-up frame gets wrong.
  double convergence = 0;
  double scale = 1;
};

GeodeticPosition utm_to_geodetic(const UtmPosition& utm);

}  // namespace utx::scene
