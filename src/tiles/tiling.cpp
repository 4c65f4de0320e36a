#include "gprmap/tiles/tiling.h"

#include <fmt/format.h>

#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap::tiles {
namespace {
// Sizes that agree to a nanometre are the same (they come from JSON as decimals).
constexpr double kSizeTolerance_m = 1e-9;
// Tile keys are 32-bit: over UTM's coordinates (northings up to about 1e7 m, more across the
// equator) tiles must be at least this big.
constexpr double kMinTileSize_m = 0.01;
// Cell indices are 32-bit too (heights up to 9 km), and the boundary snap must stay above an ulp.
constexpr double kMinVoxelSize_m = 1e-3;

// A coordinate within this many cells below a cell boundary is on it: k * tile_size_m, a tile's
// own origin, computed in binary from decimal sizes, can lie an ulp below the boundary it means
// (UTM coordinates are up to 5e8 cells of 2 cm, so doubles resolve about 1e-7 cells).
constexpr double kBoundarySnap_cells = 1e-6;

/// Index of the cell holding coordinate `v` along one axis, counted from 0 m.
std::int64_t globalCell(double v, double voxel_size_m) {
  return static_cast<std::int64_t>(std::floor(v / voxel_size_m + kBoundarySnap_cells));
}

/// floor(a / b) for b > 0.
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}
}  // namespace

std::string TileKey::name() const { return fmt::format("{}_{}", x, y); }

void TilingScheme::validate() const {
  if (!(tile_size_m >= kMinTileSize_m && std::isfinite(tile_size_m))) {
    throw ConfigError(
        fmt::format("tile size must be at least {} m (32-bit tile keys over UTM's "
                    "range), got {}",
                    kMinTileSize_m, tile_size_m));
  }
  if (!(voxel_size_m >= kMinVoxelSize_m && voxel_size_m <= tile_size_m)) {
    throw ConfigError(fmt::format("voxel size must be in [{} m, tile size], got {}",
                                  kMinVoxelSize_m, voxel_size_m));
  }
  // Whole to a part in 1e9: cells are placed on the grid of n voxels a tile, origins at
  // key * tile_size_m, and the two must agree to far less than a cell over UTM's range.
  const double cells = tile_size_m / voxel_size_m;
  if (std::abs(cells - std::round(cells)) > 1e-9 * cells || std::round(cells) > 65536.0) {
    throw ConfigError(
        fmt::format("tile size {} m must be a whole number (at most 65536) of voxels of {} m",
                    tile_size_m, voxel_size_m));
  }
  if (!(z_max_m > z_min_m)) {
    throw ConfigError(fmt::format("vertical range [{}, {}] m is empty", z_min_m, z_max_m));
  }
}

std::int32_t TilingScheme::cellsPerSide() const {
  return static_cast<std::int32_t>(std::lround(tile_size_m / voxel_size_m));
}

// A position's tile and cell both come from its global cell index (cells counted from 0 m), so
// that they agree at a tile's edge: rounding (p - origin) / voxel and p / tile separately can put a
// position a few ulp from the edge in one tile with the other tile's cell index (-1 or n).
TileKey TilingScheme::tileOf(const Eigen::Vector3d& p) const {
  const std::int64_t n = cellsPerSide();
  return {static_cast<std::int32_t>(floorDiv(globalCell(p.x(), voxel_size_m), n)),
          static_cast<std::int32_t>(floorDiv(globalCell(p.y(), voxel_size_m), n))};
}

Eigen::Vector3d TilingScheme::origin(const TileKey& key) const {
  return {key.x * tile_size_m, key.y * tile_size_m, 0.0};
}

CellIndex TilingScheme::cellOf(const TileKey& key, const Eigen::Vector3d& p) const {
  const std::int64_t n = cellsPerSide();
  return {static_cast<std::int32_t>(globalCell(p.x(), voxel_size_m) - key.x * n),
          static_cast<std::int32_t>(globalCell(p.y(), voxel_size_m) - key.y * n),
          static_cast<std::int32_t>(globalCell(p.z(), voxel_size_m))};
}

Eigen::Vector3d TilingScheme::cellCentre(const TileKey& key, const CellIndex& c) const {
  return origin(key) + voxel_size_m * Eigen::Vector3d(c.i + 0.5, c.j + 0.5, c.k + 0.5);
}

bool TilingScheme::operator==(const TilingScheme& o) const {
  return std::abs(tile_size_m - o.tile_size_m) < kSizeTolerance_m &&
         std::abs(voxel_size_m - o.voxel_size_m) < kSizeTolerance_m &&
         std::abs(z_min_m - o.z_min_m) < kSizeTolerance_m &&
         std::abs(z_max_m - o.z_max_m) < kSizeTolerance_m;
}

}  // namespace gprmap::tiles
