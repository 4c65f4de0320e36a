#include "gprmap/core/crs.h"

#include <fmt/format.h>

#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap {
namespace {

// Forcing one zone for a whole store is fine for a city; beyond this the scale error of the
// transverse Mercator grows past a part in a thousand and the store should use another zone.
constexpr double kMaxDegreesOutsideZone = 3.0;

// UTM's false easting (its false northing: ProjectedCrs::falseNorthing_m).
constexpr double kFalseEasting_m = 500'000.0;
// Beyond this from a zone's origin (in either grid direction) a position is not in the zone.
constexpr double kMaxOffset_m = 12'000'000.0;

/// GeographicLib's transverse Mercator with UTM's scale (the Krueger series UTMUPS uses, without
/// UTMUPS's easting limits of 0..1000 km, which near the equator allow only about 1.5 degrees
/// beyond a zone's edge).
const GeographicLib::TransverseMercator& utm() { return GeographicLib::TransverseMercator::UTM(); }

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

std::string ProjectedCrs::name() const { return fmt::format("EPSG:{}", epsg()); }

Eigen::Vector3d ProjectedCrs::toProjected(const Geodetic& position) const {
  if (!(position.latitude_deg >= -80.0 && position.latitude_deg <= 84.0) ||
      !std::isfinite(position.longitude_deg)) {
    throw ConfigError(
        fmt::format("{}: latitude {} deg is outside UTM's -80..84", name(), position.latitude_deg));
  }
  const double lon_offset = std::remainder(position.longitude_deg - centralMeridian_deg(), 360.0);
  if (std::abs(lon_offset) > 3.0 + kMaxDegreesOutsideZone) {
    throw ConfigError(fmt::format("{}: longitude {} deg is more than {} deg outside UTM zone {}",
                                  name(), position.longitude_deg, kMaxDegreesOutsideZone, zone_));
  }
  double x = 0, y = 0, gamma = 0, k = 0;
  utm().Forward(centralMeridian_deg(), position.latitude_deg, position.longitude_deg, x, y, gamma,
                k);
  return {x + kFalseEasting_m, y + falseNorthing_m(), position.height_m};
}

Geodetic ProjectedCrs::toGeodetic(const Eigen::Vector3d& projected_m) const {
  const double x = projected_m.x() - kFalseEasting_m, y = projected_m.y() - falseNorthing_m();
  Geodetic g;
  double gamma = 0, k = 0;
  // The series is accurate to nanometres a few degrees beyond a zone; far outside (an easting
  // thousands of km off) its result means nothing.
  if (std::isfinite(x) && std::isfinite(y) && std::abs(x) < kMaxOffset_m &&
      std::abs(y) < kMaxOffset_m)
    utm().Reverse(centralMeridian_deg(), x, y, g.latitude_deg, g.longitude_deg, gamma, k);
  const double lon_offset = std::remainder(g.longitude_deg - centralMeridian_deg(), 360.0);
  if (!(std::abs(x) < kMaxOffset_m && std::abs(y) < kMaxOffset_m) ||
      !(std::abs(g.latitude_deg) <= 90.0) ||
      !(std::abs(lon_offset) <= 3.0 + kMaxDegreesOutsideZone + 1e-6)) {
    throw ConfigError(fmt::format("{}: position ({:.3f}, {:.3f}) m lies outside the zone's range",
                                  name(), projected_m.x(), projected_m.y()));
  }
  g.height_m = projected_m.z();
  return g;
}

double ProjectedCrs::convergence_deg(const Geodetic& position) const {
  toProjected(position);  // the same range checks
  double x = 0, y = 0, gamma = 0, k = 0;
  utm().Forward(centralMeridian_deg(), position.latitude_deg, position.longitude_deg, x, y, gamma,
                k);
  return gamma;
}

}  // namespace gprmap
