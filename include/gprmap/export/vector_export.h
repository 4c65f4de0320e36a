#pragma once
/// \file
/// The store's objects (mapped_objects.h) as GIS vector data, written through GDAL/OGR: GeoJSON
/// (RFC 7946: WGS84 longitude, latitude and ellipsoidal height, one feature collection with the
/// utilities as LineStrings and the other objects as Points) or a GeoPackage in the store's own
/// CRS (two layers: `utility_lines`, LineString Z, and `objects`, Point Z; heights ellipsoidal).
/// Every feature has `object_id`, `class`, `cells`, `length_m`, `depth_min_m`, `depth_max_m`
/// (below the ground surface), `confidence` and its extents `extent_along_m`, `extent_across_m`,
/// `extent_vertical_m`. The file is written atomically.

#include <cstddef>
#include <filesystem>
#include <string>

#include "gprmap/export/mapped_objects.h"

namespace gprmap::exporting {

enum class VectorFormat { kGeoJson, kGeoPackage };

/// "geojson" or "gpkg"; ConfigError otherwise.
VectorFormat vectorFormatFromName(const std::string& name);

struct VectorExportReport {
  std::size_t lines = 0;   ///< utility polylines
  std::size_t points = 0;  ///< point objects
};

/// Writes the store's objects to `file` (.geojson / .json for GeoJSON, .gpkg for a GeoPackage:
/// ConfigError for another extension; IoError when GDAL cannot write it, naming the file).
VectorExportReport exportVector(const tiles::TileStore& store, const std::filesystem::path& file,
                                VectorFormat format, const MappedObjectOptions& options = {});

}  // namespace gprmap::exporting
