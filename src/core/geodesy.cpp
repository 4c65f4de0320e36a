#include "gprmap/core/geodesy.h"

#include <Eigen/Geometry>
#include <cmath>

namespace gprmap {
namespace {

constexpr double kA = 6378137.0;            // WGS84 semi-major axis [m]
constexpr double kF = 1.0 / 298.257223563;  // flattening
constexpr double kE2 = kF * (2.0 - kF);     // first eccentricity squared
constexpr double kB = kA * (1.0 - kF);
constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

Eigen::Matrix3d ecefToEnuRotation(const Geodetic& o) {
  const double lat = o.latitude_deg * kDeg, lon = o.longitude_deg * kDeg;
  Eigen::Matrix3d r;
  r << -std::sin(lon), std::cos(lon), 0.0,                                            //
      -std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat),  //
      std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat);
  return r;
}

Eigen::Vector3d geodeticToEcef(const Geodetic& g) {
  const double lat = g.latitude_deg * kDeg, lon = g.longitude_deg * kDeg;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  return {(n + g.height_m) * std::cos(lat) * std::cos(lon),
          (n + g.height_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kE2) + g.height_m) * std::sin(lat)};
}

Geodetic ecefToGeodetic(const Eigen::Vector3d& p) {
  const double lon = std::atan2(p.y(), p.x());
  const double r = std::hypot(p.x(), p.y());
  // Bowring's parametric-latitude iteration: converges to sub-millimetre in 2-3 steps.
  double beta = std::atan2(p.z(), (1.0 - kF) * r);
  double lat = 0.0;
  const double ep2 = (kA * kA - kB * kB) / (kB * kB);
  for (int k = 0; k < 5; ++k) {
    lat = std::atan2(p.z() + ep2 * kB * std::pow(std::sin(beta), 3),
                     r - kE2 * kA * std::pow(std::cos(beta), 3));
    beta = std::atan2((1.0 - kF) * std::sin(lat), std::cos(lat));
  }
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  const double h = std::fabs(std::cos(lat)) > 1e-9 ? r / std::cos(lat) - n : std::fabs(p.z()) - kB;
  return {lat / kDeg, lon / kDeg, h};
}

Eigen::Vector3d geodeticToEnu(const Geodetic& origin, const Geodetic& point) {
  return ecefToEnuRotation(origin) * (geodeticToEcef(point) - geodeticToEcef(origin));
}

Geodetic enuToGeodetic(const Geodetic& origin, const Eigen::Vector3d& enu) {
  return ecefToGeodetic(geodeticToEcef(origin) + ecefToEnuRotation(origin).transpose() * enu);
}

}  // namespace gprmap
