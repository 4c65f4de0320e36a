#pragma once
// A tile's OpenVDB file (tiles/README.md): the fused grids occupancy, class, confidence, depth_m
// and, per survey, its contribution (log-odds, per-class evidence, depth sum). Private to tiles.

#include <filesystem>

#include "tile_content.h"

namespace gprmap::tiles::detail {

/// Writes the tile atomically to `path` (OpenVDB's own compression); returns its occupied
/// (fused) cells. Throws IoError.
std::size_t writeTileVdb(const TileContent& tile, const StoreOptions& options,
                         const std::filesystem::path& path);
/// Reads the contributions back; throws FormatError naming the file when it is not a gprmap tile
/// of this store (wrong CRS, tiling or key) or OpenVDB cannot read it.
TileContent readTileVdb(const std::filesystem::path& path, const StoreOptions& options,
                        const TileKey& key);

}  // namespace gprmap::tiles::detail
