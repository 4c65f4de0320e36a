#include "gprmap/tiles/tiling.h"

#include <fmt/format.h>

#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap::tiles {
namespace {
// Sizes that agree to a nanometre are the same (they come from JSON as decimals).
constexpr double kSizeTolerance_m = 1e-9;
}  // namespace

std::string TileKey::name() const { return fmt::format("{}_{}", x, y); }

void TilingScheme::validate() const {
  if (!(tile_size_m > 0.0 && std::isfinite(tile_size_m))) {
    throw ConfigError(fmt::format("tile size must be > 0 m, got {}", tile_size_m));
  }
  if (!(voxel_size_m > 0.0 && voxel_size_m <= tile_size_m)) {
    throw ConfigError(fmt::format("voxel size must be in (0, tile size], got {}", voxel_size_m));
  }
  const double cells = tile_size_m / voxel_size_m;
  if (std::abs(cells - std::round(cells)) > 1e-6 || std::round(cells) > 65536.0) {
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

TileKey TilingScheme::tileOf(const Eigen::Vector3d& p) const {
  return {static_cast<std::int32_t>(std::floor(p.x() / tile_size_m)),
          static_cast<std::int32_t>(std::floor(p.y() / tile_size_m))};
}

Eigen::Vector3d TilingScheme::origin(const TileKey& key) const {
  return {key.x * tile_size_m, key.y * tile_size_m, 0.0};
}

CellIndex TilingScheme::cellOf(const TileKey& key, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d local = (p - origin(key)) / voxel_size_m;
  return {static_cast<std::int32_t>(std::floor(local.x())),
          static_cast<std::int32_t>(std::floor(local.y())),
          static_cast<std::int32_t>(std::floor(local.z()))};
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
