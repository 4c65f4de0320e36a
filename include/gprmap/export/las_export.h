#pragma once
/// \file
/// The store's occupied cells as one ASPRS LAS 1.4 point cloud (R15), the point-cloud format of
/// GIS, CAD and survey software (QGIS through PDAL, ArcGIS, CloudCompare, LAStools): point data
/// record format 6, coordinates the cell centres in the store's CRS (in the LASF_Projection VLR
/// its OGC WKT 1 compounded with ellipsoidal heights), at the coarsest scale of {1, 0.5, 0.25} x
/// 10^-k that divides half a cell, so that every centre is an exact integer, offset to the
/// store's south-west tile corner.
///
/// Per point: classification `lasClassCode` (ASPRS's user-definable codes from 64 on, named in a
/// Classification Lookup VLR: 64 soil, 65 pipe, 66 cable, 67 stone, 68 board, 69 void), intensity
/// the cell's confidence scaled to 0..65535, return 1 of 1, and two Extra Bytes (described in the
/// LASF_Spec extra-bytes VLR): `confidence` and `depth_m` (below the ground surface), float32.
///
/// The file is streamed tile by tile (a tile's cells in memory at a time) and written atomically.

#include <cstddef>
#include <filesystem>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::exporting {

/// The LAS classification code of a gprmap class (schemas/classes.json): 64 + its id; ConfigError
/// for an id outside 0..191.
int lasClassCode(int class_id);

struct LasExportReport {
  std::size_t points = 0;
  std::size_t bytes = 0;
};

/// Writes `file` (named .las: ConfigError otherwise; an empty store gives a valid file of no
/// points). IoError naming the file when it cannot be written; ConfigError when the store spans
/// more than LAS's 32-bit coordinates hold at half a cell.
LasExportReport exportLas(const tiles::TileStore& store, const std::filesystem::path& file);

}  // namespace gprmap::exporting
