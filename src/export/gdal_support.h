#pragma once
// What the GDAL-based exports share: GDAL's messages kept off stderr and folded into our errors,
// and spatial references by EPSG code.

#include <ogr_srs_api.h>

#include <filesystem>
#include <string>

namespace gprmap::exporting {

/// GDAL reports through a global handler that prints to stderr: quiet while we write, its last
/// message folded into our own error.
class QuietGdal {
 public:
  QuietGdal();
  ~QuietGdal();
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

/// Throws IoError("<file>: <what>: <GDAL's last message, first line, at most 200 characters>").
[[noreturn]] void gdalFail(const std::filesystem::path& file, const std::string& what);

/// A spatial reference in longitude-latitude (easting-northing) order.
class SpatialReference {
 public:
  /// IoError naming `shown` if GDAL does not know the code.
  SpatialReference(int epsg, const std::filesystem::path& shown);
  ~SpatialReference();
  SpatialReference(const SpatialReference&) = delete;
  SpatialReference& operator=(const SpatialReference&) = delete;
  OGRSpatialReferenceH get() const { return h_; }
  /// OGC WKT 1 (OGC 01-009), as LAS 1.4 asks, of this CRS with ellipsoidal heights: a COMPD_CS of
  /// it and a vertical CRS on the ellipsoid (vertical datum type 2002), as GDAL writes it.
  std::string wkt1WithEllipsoidalHeights(const std::filesystem::path& shown) const;

 private:
  OGRSpatialReferenceH h_;
};

}  // namespace gprmap::exporting
