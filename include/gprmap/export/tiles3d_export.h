#pragma once
/// \file
/// The store as OGC 3D Tiles 1.1 for web viewers (CesiumJS, deck.gl, iTwin and the like): a
/// `tileset.json` whose leaves are the store's non-empty tiles, each with a binary glTF 2.0
/// (`tiles/<x>_<y>.glb`) holding the tile's occupied cells as one POINTS primitive, under a
/// quadtree of the tile keys (inner nodes without content: a WGS84 region and a geometric error
/// of their side; refinement by addition), so that a viewer opens only what is in view. Quadrants
/// of 32 x 32 tiles below the root are external tilesets (`tilesets/<x>_<y>.json`, listed in the
/// index), so that a viewer reads only the parts of a big store's hierarchy it opens.
///
/// Placement: a child's `transform` is the east-north-up frame at its tile's middle (ECEF, WGS84;
/// the frame CesiumJS calls eastNorthUpToFixedFrame), and each point is its cell centre's exact
/// ECEF position expressed in that frame (so UTM's grid convergence and scale are in the points,
/// not approximated by one rotation). glTF is y-up: a point at (east, north, up) is stored as
/// (east, up, -north), which 3D Tiles turns back. Heights are ellipsoidal, as in the store.
///
/// Per point: POSITION (float32), COLOR_0 (RGBA8, the class's colour `classColour`, which is sRGB,
/// in glTF's linear colour space, so that a viewer shows it as given), and the
/// application attributes `_CLASS_ID` (uint8, schemas/classes.json), `_CONFIDENCE` and `_DEPTH`
/// (float32; metres below the ground surface). Materials are unlit (KHR_materials_unlit).
/// CesiumJS names an application attribute's shader variable by its name without the underscore,
/// lowercased: a name that is then a GLSL reserved word (`_CLASS` -> `class`) stops its rendering,
/// hence `_CLASS_ID`.
///
/// `exportTiles3d` writes the folder's files atomically each (the tiles, the external tilesets,
/// tileset.json) and `gprmap_3dtiles.json` last
/// (schemas/tiles3d_index.schema.json): the export's index, and the marker by which a later export
/// may replace the folder (never a tile store, whose manifest is also called tileset.json).

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gprmap/core/geodesy.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::exporting {

/// RGBA of a class's points: cables red (power, after the APWA uniform colour code; a cable's
/// utility is not known, power is the common one), pipes blue (water: likewise), stones brown,
/// boards violet, voids cyan, soil grey; unknown ids grey.
std::array<std::uint8_t, 4> classColour(int class_id);

/// One tile's content: the GLB bytes and where its frame lies.
struct GlbTile {
  tiles::TileKey key;
  std::size_t points = 0;
  std::array<double, 16> transform{};  ///< column-major ENU -> ECEF, the tile's `transform`
  std::array<double, 12> box{};        ///< the child's boundingVolume.box in its frame (z up) [m]
  /// The cells' WGS84 extent (their centres widened by half a cell's diagonal): its lowest
  /// south-west and highest north-east, longitudes within 180 degrees of the tile's.
  Geodetic cells_low_sw, cells_high_ne;
  std::string bytes;  ///< the .glb content
};

/// Encodes the cells of one tile (all of `cells` must belong to `key` and at least one be given:
/// ConfigError otherwise).
GlbTile encodeGlbTile(const std::vector<tiles::Cell>& cells, const tiles::TileKey& key,
                      const tiles::StoreOptions& store);

struct Tiles3dExportReport {
  std::size_t tiles = 0;
  std::size_t points = 0;
  std::size_t bytes = 0;  ///< of the .glb files
};

/// Writes `folder`/tileset.json, `folder`/tiles/*.glb and `folder`/gprmap_3dtiles.json. A store
/// without occupied cells is refused (ConfigError: a tileset needs a bounding volume); IoError
/// when a file cannot be written.
Tiles3dExportReport exportTiles3d(const tiles::TileStore& store,
                                  const std::filesystem::path& folder);

}  // namespace gprmap::exporting
