#include "gdal_support.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <fmt/format.h>

#include <algorithm>

#include "gprmap/core/error.h"

namespace gprmap::exporting {

QuietGdal::QuietGdal() {
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
}

QuietGdal::~QuietGdal() { CPLPopErrorHandler(); }

void gdalFail(const std::filesystem::path& file, const std::string& what) {
  // GDAL's message, its first line and at most 200 characters (SQLite's can be pages of SQL).
  std::string gdal = CPLGetLastErrorMsg();
  gdal = gdal.substr(0, std::min(gdal.find('\n'), std::size_t{200}));
  throw IoError(fmt::format("{}: {}{}", file.string(), what, gdal.empty() ? "" : ": " + gdal));
}

SpatialReference::SpatialReference(int epsg, const std::filesystem::path& shown)
    : h_(OSRNewSpatialReference(nullptr)) {
  if (OSRImportFromEPSG(h_, epsg) != OGRERR_NONE) {
    OSRRelease(h_);
    gdalFail(shown, fmt::format("GDAL does not know EPSG:{}", epsg));
  }
  OSRSetAxisMappingStrategy(h_, OAMS_TRADITIONAL_GIS_ORDER);
}

SpatialReference::~SpatialReference() { OSRRelease(h_); }

std::string SpatialReference::wkt1WithEllipsoidalHeights(const std::filesystem::path& shown) const {
  OGRSpatialReferenceH three_d = OSRClone(h_);
  char* text = nullptr;
  const char* const options[] = {"FORMAT=WKT1_GDAL", "ALLOW_ELLIPSOIDAL_HEIGHT_AS_VERTICAL_CRS=YES",
                                 nullptr};
  const bool ok = OSRPromoteTo3D(three_d, nullptr) == OGRERR_NONE &&
                  OSRExportToWktEx(three_d, &text, options) == OGRERR_NONE && text != nullptr;
  OSRRelease(three_d);
  if (!ok) {
    CPLFree(text);
    gdalFail(shown, "GDAL cannot write the CRS as WKT");
  }
  std::string wkt(text);
  CPLFree(text);
  return wkt;
}

}  // namespace gprmap::exporting
