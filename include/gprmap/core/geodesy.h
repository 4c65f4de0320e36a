#pragma once
/// \file
/// WGS84 geodetic <-> ECEF <-> local ENU conversions (closed-form forward, Bowring's iteration
/// inverse), for positions inside one survey or tile. City-wide work goes through the projected
/// CRS of the tile store instead (ARCHITECTURE.md, "Coordinates and tiles").

#include <Eigen/Core>

namespace gprmap {

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< ellipsoidal
};

Eigen::Vector3d geodeticToEcef(const Geodetic& g);
Geodetic ecefToGeodetic(const Eigen::Vector3d& ecef);
/// The rotation from ECEF to the east-north-up tangent frame at `origin`: its rows are the east,
/// north and up unit vectors in ECEF.
Eigen::Matrix3d ecefToEnuRotation(const Geodetic& origin);
/// East, north, up of `point` in the tangent frame at `origin` [m].
Eigen::Vector3d geodeticToEnu(const Geodetic& origin, const Geodetic& point);
Geodetic enuToGeodetic(const Geodetic& origin, const Eigen::Vector3d& enu);

}  // namespace gprmap
