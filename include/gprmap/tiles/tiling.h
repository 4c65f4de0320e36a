#pragma once
/// \file
/// The tiling scheme of a store: fixed square tiles in the project CRS, keyed by integers, and
/// cubic cells (voxels) inside them.
///
/// Tile (x, y) covers easting [x, x + 1) * tile_size_m and northing [y, y + 1) * tile_size_m; its
/// origin is the south-west corner (x * tile_size_m, y * tile_size_m, 0). Cell (i, j, k) of a tile
/// covers tile-local [i, i + 1) * voxel_size_m east, [j, j + 1) * voxel_size_m north and
/// ellipsoidal height [k, k + 1) * voxel_size_m, so 0 <= i, j < cellsPerSide(); its centre is at (i
/// + 0.5) * voxel_size_m from the origin (float32 offsets inside a tile are exact enough: 25.6 m in
/// float32 resolves 2 micrometres).

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace gprmap::tiles {

struct TileKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  bool operator==(const TileKey& o) const { return x == o.x && y == o.y; }
  bool operator!=(const TileKey& o) const { return !(*this == o); }
  bool operator<(const TileKey& o) const { return x != o.x ? x < o.x : y < o.y; }
  /// "x_y", e.g. "27231_224501" or "-3_12": the stem of the tile's files.
  std::string name() const;
};

/// A cell of a tile.
struct CellIndex {
  std::int32_t i = 0, j = 0, k = 0;
  bool operator==(const CellIndex& o) const { return i == o.i && j == o.j && k == o.k; }
  bool operator<(const CellIndex& o) const {
    return i != o.i ? i < o.i : (j != o.j ? j < o.j : k < o.k);
  }
};

struct TilingScheme {
  double tile_size_m = 25.6;   ///< side of a tile; a whole number of cells
  double voxel_size_m = 0.02;  ///< side of a cell: the 2 cm of utility-mapping accuracy classes
  double z_min_m = -500.0;     ///< vertical range of the store (ellipsoidal heights)
  double z_max_m = 9000.0;
  /// Throws ConfigError unless sizes are positive, the tile holds a whole number of cells (at
  /// most 65536 a side) and the vertical range is not empty.
  void validate() const;
  std::int32_t cellsPerSide() const;

  TileKey tileOf(const Eigen::Vector3d& position_P) const;
  Eigen::Vector3d origin(const TileKey& key) const;
  /// The cell of a position inside tile `key` (positions outside the tile give indices outside
  /// 0..cellsPerSide()-1).
  CellIndex cellOf(const TileKey& key, const Eigen::Vector3d& position_P) const;
  Eigen::Vector3d cellCentre(const TileKey& key, const CellIndex& cell) const;
  /// Whether a height lies inside the vertical range.
  bool inVerticalRange(double height_m) const { return height_m >= z_min_m && height_m < z_max_m; }
  bool operator==(const TilingScheme& o) const;
};

}  // namespace gprmap::tiles
