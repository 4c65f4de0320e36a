#pragma once
/// \file
/// Draco-compressed point tiles for viewers and servers. Each tile's occupied cells become one
/// Draco point cloud: POSITION (float32, metres from the tile's origin, heights ellipsoidal) and
/// three GENERIC attributes named by attribute metadata "name": "class" (uint8,
/// schemas/classes.json), "confidence" (float32) and "depth_m" (float32, below the ground
/// surface). The k-d tree coder reorders points; the attributes travel inside the same cloud, so
/// they stay with their points. Geometry metadata names the CRS ("crs"), the tile ("tile_key") and
/// its origin ("origin_m", 3 doubles).
///
/// `exportDraco` writes DIR/<x>_<y>.drc and DIR/draco_index.json (schemas/draco_index.schema.json).
/// `streamDraco` writes the same tiles to a byte stream, in the framing of tiles/README.md
/// ("Draco stream"): the magic "GPRMDRC1", then per tile a little-endian uint32 header length, a
/// JSON header, a uint32 payload length and the .drc bytes, closed by a header {"end": true}.

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "gprmap/tiles/tile_store.h"

namespace gprmap::exporting {

struct DracoOptions {
  int position_quantization_bits = 16;   ///< 16 bits over a 25.6 m tile: 0.4 mm steps
  int attribute_quantization_bits = 12;  ///< for confidence and depth (float attributes)
  /// Draco's encoding speed, 0 (smallest) .. 10 (fastest). Up to 4 the k-d tree coder compresses
  /// gprmap's tiles 12x against raw float32, from 5 on only 3x (BENCHMARKS.md), hence 4.
  int speed = 4;
  void validate() const;  ///< throws ConfigError
};

/// One encoded tile.
struct DracoTile {
  tiles::TileKey key;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  std::size_t points = 0;
  std::string bytes;  ///< the .drc content
};

/// Encodes cells of one tile (all of `cells` must belong to `key`). Throws Error if Draco fails.
DracoTile encodeDracoTile(const std::vector<tiles::Cell>& cells, const tiles::TileKey& key,
                          const Eigen::Vector3d& origin_m, const tiles::StoreOptions& store,
                          const DracoOptions& options);

struct DracoExportReport {
  std::size_t tiles = 0;
  std::size_t points = 0;
  std::size_t bytes = 0;      ///< encoded
  std::size_t raw_bytes = 0;  ///< the same points as raw float32 xyz + uint8 + 2 float32
};

/// Writes every non-empty tile of the store, each file atomically, the index last.
DracoExportReport exportDraco(const tiles::TileStore& store, const std::filesystem::path& folder,
                              const DracoOptions& options);
/// Streams every non-empty tile as it is encoded; throws IoError when the stream fails.
DracoExportReport streamDraco(const tiles::TileStore& store, std::ostream& out,
                              const DracoOptions& options);

}  // namespace gprmap::exporting
