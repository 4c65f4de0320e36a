#pragma once
/// \file
/// The projected CRS of a project (a tile store): WGS84 / UTM with a forced zone, named by its
/// EPSG code (326zz north, 327zz south). Eastings and northings in metres, heights ellipsoidal and
/// unchanged by the projection. The projection is GeographicLib's (Krueger series, accurate to
/// nanometres within the zone and usable a few degrees beyond it, which is what forcing the zone
/// for a whole store needs). Kept in core so that every georeferenced thing can carry its CRS;
/// GeographicLib stays a private dependency of core.

#include <Eigen/Core>
#include <string>

#include "gprmap/core/geodesy.h"

namespace gprmap {

class ProjectedCrs {
 public:
  /// UTM zone 1..60, north or south hemisphere; throws ConfigError otherwise.
  ProjectedCrs(int utm_zone, bool north);
  /// "EPSG:32617" or "EPSG:32733" (also without the "EPSG:" prefix); throws ConfigError naming
  /// the text for anything else.
  static ProjectedCrs fromEpsg(const std::string& text);
  /// The standard UTM zone of a position (Norway and Svalbard exceptions included).
  static ProjectedCrs utmFor(const Geodetic& position);

  int utmZone() const { return zone_; }
  bool north() const { return north_; }
  int epsg() const { return (north_ ? 32600 : 32700) + zone_; }
  std::string name() const;  ///< "EPSG:32617"
  /// Longitude of the zone's central meridian [deg east].
  double centralMeridian_deg() const { return 6.0 * zone_ - 183.0; }

  /// (easting, northing, ellipsoidal height) [m] of a WGS84 position, in this CRS's zone and
  /// hemisphere (a position across the equator gets a negative northing in a north store, one
  /// above 10 000 km in a south one; toGeodetic takes either back). Throws ConfigError for a
  /// latitude outside [-80, 84] or a position too far from the zone.
  Eigen::Vector3d toProjected(const Geodetic& position) const;
  Geodetic toGeodetic(const Eigen::Vector3d& projected_m) const;
  /// Meridian convergence at a position [deg]: grid north's azimuth from true north, clockwise
  /// positive. A heading (azimuth from true north) is `heading - convergence` in grid terms.
  double convergence_deg(const Geodetic& position) const;

  bool operator==(const ProjectedCrs& other) const {
    return zone_ == other.zone_ && north_ == other.north_;
  }
  bool operator!=(const ProjectedCrs& other) const { return !(*this == other); }

 private:
  /// The store's false northing: 0 in the north, 10 000 km in the south, whichever side of the
  /// equator a position lies.
  double falseNorthing_m() const { return north_ ? 0.0 : 10'000'000.0; }

  int zone_;
  bool north_;
};

}  // namespace gprmap
