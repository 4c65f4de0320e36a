#include "gprmap/core/crs.h"

#include <fmt/format.h>

#include <GeographicLib/UTMUPS.hpp>
#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap {
namespace {

// Forcing one zone for a whole store is fine for a city; beyond this the scale error of the
// transverse Mercator grows past a part in a thousand and the store should use another zone.
constexpr double kMaxDegreesOutsideZone = 3.0;

double zoneCentralMeridian_deg(int zone) { return -183.0 + 6.0 * zone; }

}  // namespace

ProjectedCrs::ProjectedCrs(int utm_zone, bool north) : zone_(utm_zone), north_(north) {
  if (utm_zone < 1 || utm_zone > 60) {
    throw ConfigError(fmt::format("UTM zone must be 1..60, got {}", utm_zone));
  }
}

ProjectedCrs ProjectedCrs::fromEpsg(const std::string& text) {
  std::string digits = text;
  if (digits.rfind("EPSG:", 0) == 0) digits = digits.substr(5);
  int code = 0;
  try {
    std::size_t used = 0;
    code = std::stoi(digits, &used);
    if (used != digits.size()) code = 0;
  } catch (const std::exception&) {
    code = 0;
  }
  if (code > 32600 && code <= 32660) return ProjectedCrs(code - 32600, true);
  if (code > 32700 && code <= 32760) return ProjectedCrs(code - 32700, false);
  throw ConfigError(fmt::format(
      "CRS '{}' is not a WGS84 / UTM code (EPSG:32601..32660 north, EPSG:32701..32760 south)",
      text));
}

ProjectedCrs ProjectedCrs::utmFor(const Geodetic& position) {
  if (!(position.latitude_deg >= -80.0 && position.latitude_deg <= 84.0)) {
    throw ConfigError(
        fmt::format("latitude {} deg is outside UTM's -80..84", position.latitude_deg));
  }
  const int zone =
      GeographicLib::UTMUPS::StandardZone(position.latitude_deg, position.longitude_deg);
  return ProjectedCrs(zone, position.latitude_deg >= 0.0);
}

double ProjectedCrs::hemisphereShift_m(bool position_north) const {
  // UTM's false northing is 0 in the north and 10 000 km in the south: a position across the
  // equator from the store's hemisphere keeps the store's (a negative northing in a north store,
  // one beyond 10 000 km in a south one), so that every position of a store lies on one grid.
  constexpr double kFalseNorthingSouth_m = 10'000'000.0;
  if (position_north == north_) return 0.0;
  return north_ ? -kFalseNorthingSouth_m : kFalseNorthingSouth_m;
}

std::string ProjectedCrs::name() const { return fmt::format("EPSG:{}", epsg()); }

Eigen::Vector3d ProjectedCrs::toProjected(const Geodetic& position) const {
  if (!(position.latitude_deg >= -80.0 && position.latitude_deg <= 84.0) ||
      !std::isfinite(position.longitude_deg)) {
    throw ConfigError(
        fmt::format("{}: latitude {} deg is outside UTM's -80..84", name(), position.latitude_deg));
  }
  double lon_offset =
      std::remainder(position.longitude_deg - zoneCentralMeridian_deg(zone_), 360.0);
  if (std::abs(lon_offset) > 3.0 + kMaxDegreesOutsideZone) {
    throw ConfigError(fmt::format("{}: longitude {} deg is more than {} deg outside UTM zone {}",
                                  name(), position.longitude_deg, kMaxDegreesOutsideZone, zone_));
  }
  int zone = 0;
  bool north = false;
  double x = 0, y = 0, gamma = 0, k = 0;
  try {
    GeographicLib::UTMUPS::Forward(position.latitude_deg, position.longitude_deg, zone, north, x, y,
                                   gamma, k, zone_);
  } catch (const GeographicLib::GeographicErr&) {
    throw ConfigError(fmt::format("{}: latitude {} deg, longitude {} deg lie outside the zone",
                                  name(), position.latitude_deg, position.longitude_deg));
  }
  return {x, y + hemisphereShift_m(north), position.height_m};
}

Geodetic ProjectedCrs::toGeodetic(const Eigen::Vector3d& projected_m) const {
  Geodetic g;
  try {
    GeographicLib::UTMUPS::Reverse(zone_, north_, projected_m.x(), projected_m.y(), g.latitude_deg,
                                   g.longitude_deg);
  } catch (const GeographicLib::GeographicErr&) {
    throw ConfigError(fmt::format("{}: position ({:.3f}, {:.3f}) m lies outside the zone's range",
                                  name(), projected_m.x(), projected_m.y()));
  }
  g.height_m = projected_m.z();
  return g;
}

double ProjectedCrs::convergence_deg(const Geodetic& position) const {
  int zone = 0;
  bool north = false;
  double x = 0, y = 0, gamma = 0, k = 0;
  try {
    GeographicLib::UTMUPS::Forward(position.latitude_deg, position.longitude_deg, zone, north, x, y,
                                   gamma, k, zone_);
  } catch (const GeographicLib::GeographicErr&) {
    throw ConfigError(fmt::format("{}: latitude {} deg, longitude {} deg lie outside the zone",
                                  name(), position.latitude_deg, position.longitude_deg));
  }
  return gamma;
}

}  // namespace gprmap
