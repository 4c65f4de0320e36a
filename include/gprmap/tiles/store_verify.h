#pragma once
/// \file
/// Checking a tile store's files against its manifest (`gprmap verify`; opening the store has
/// checked the manifest itself, its file names among it): every tile and descriptor file is read
/// (which checks its CRC-32 and its format), one at a time, its counts compared with the
/// manifest's; every cell must lie in the tile that holds it and in the store's vertical range,
/// every descriptor record in its tile; the surveys whose cells a tile's file holds must be the
/// ones its entry lists, and each must be in the manifest.
/// Files under tiles/ that the manifest does not name (superseded versions within their grace
/// period, leftovers of a writer that died) are counted, not reported as problems: a write
/// removes those past the grace period. Not told apart: since cells and records are kept
/// relative to their tile, and the manifest's entry carries the file's checksum, two tiles'
/// entries swapped by hand read as valid tiles in the wrong places.

#include <cstdint>
#include <string>
#include <vector>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::tiles {

struct StoreProblem {
  std::string file;     ///< relative to the store ("tileset.json", "tiles/...")
  std::string problem;  ///< one line, naming the file (its path through the store's folder)
};

struct StoreVerification {
  /// Of the files read without a problem.
  std::size_t tiles = 0, cells = 0, descriptors = 0;
  std::vector<StoreProblem> problems;
  std::size_t unnamed_files = 0;  ///< under tiles/, not in the manifest
  std::uintmax_t unnamed_bytes = 0;
  bool ok() const { return problems.empty(); }
};

/// Reads every file of `store` (see above); a problem of a file is reported, not thrown. Drops
/// the store's caches as it goes (TileStore::dropCaches).
StoreVerification verifyStore(const TileStore& store);

}  // namespace gprmap::tiles
