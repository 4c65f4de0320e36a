#pragma once
/// \file
/// Tiles as OctoMap octrees, readable by OctoMap's own tools (octovis, convert_octree, bt2vrml).
/// One tree per tile at the store's voxel size, holding the fused occupancy as log-odds, each
/// OctoMap voxel one of the store's cells. OctoMap keys span +-32768 cells around the tree's
/// origin (+-655 m at 2 cm): too little for ellipsoidal heights or for a tile's corner as origin
/// with the largest tiles, so each tree's origin is the cell boundary nearest its tile's middle,
/// raised to `z_reference_m` (the lowest occupied cell's floor). A tile whose cells reach more
/// than 32768 cells above its lowest is refused (ConfigError), never cut. `octomap_index.json` lists the
/// tiles with their CRS, origin and reference height so a reader can put them back in place.

#include <filesystem>
#include <string>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::tiles {

enum class OctomapFormat {
  kBinary,  ///< .bt: occupancy only, maximum-likelihood (free / occupied), compact
  kFull,    ///< .ot: the full tree with each node's log-odds
};

struct OctomapExportReport {
  std::size_t tiles = 0;
  std::size_t cells = 0;
};

/// Writes one file per tile of the store into `folder` (created if missing), each atomically,
/// then `octomap_index.json`. Throws IoError, or ConfigError for a tile OctoMap cannot hold.
OctomapExportReport exportOctomap(const TileStore& store, const std::filesystem::path& folder,
                                  OctomapFormat format);

}  // namespace gprmap::tiles
