#include "gprmap/tiles/octomap_export.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/version.h"

namespace gprmap::tiles {
namespace {

/// Points file descriptor 2 at /dev/null while alive: Debian's OctoMap is built with its debug
/// messages on (fprintf to stderr), and a library must not print. Process-wide, hence only around
/// the short OctoMap writes.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(2)) {
    std::fflush(stderr);
    const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null_fd >= 0) ::dup2(null_fd, 2);
    if (null_fd >= 0) ::close(null_fd);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_;
};

}  // namespace

OctomapExportReport exportOctomap(const TileStore& store, const std::filesystem::path& folder,
                                  OctomapFormat format) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  const TilingScheme& tiling = store.options().tiling;
  const char* ext = format == OctomapFormat::kBinary ? "bt" : "ot";
  OctomapExportReport report;
  nlohmann::json tiles = nlohmann::json::array();
  for (const TileInfo& info : store.tiles()) {
    throwIfInterrupted("export octomap");
    const std::vector<Cell> cells = store.cellsOfTile(info.key);
    if (cells.empty()) continue;
    // The tree's origin on a cell boundary (so that OctoMap's voxels are the store's cells): the
    // tile's middle horizontally (keys reach +-32768 cells, as many as a tile's widest side
    // holds), the cell boundary at or below the lowest cell's floor vertically.
    double z_min = cells.front().centre_P.z();
    for (const Cell& c : cells) z_min = std::min(z_min, c.centre_P.z());
    const double voxel = tiling.voxel_size_m;
    const double z_reference_m = std::floor(z_min / voxel) * voxel;
    const double half_tile = static_cast<double>(tiling.cellsPerSide() / 2) * voxel;
    const Eigen::Vector3d origin =
        tiling.origin(info.key) + Eigen::Vector3d(half_tile, half_tile, z_reference_m);
    octomap::OcTree tree(voxel);
    for (const Cell& c : cells) {
      const Eigen::Vector3d local = c.centre_P - origin;
      if (tree.setNodeValue(
              octomap::point3d(static_cast<float>(local.x()), static_cast<float>(local.y()),
                               static_cast<float>(local.z())),
              c.log_odds, true) == nullptr) {
        throw ConfigError(fmt::format(
            "tile {}: its cells span more than OctoMap's 32768 cells ({:.1f} m) above the "
            "lowest vertically; cell at height {:.3f} m, the lowest at {:.3f} m",
            info.key.name(), 32768 * voxel, c.centre_P.z(), z_min));
      }
    }
    tree.updateInnerOccupancy();
    const std::string name = fmt::format("{}.{}", info.key.name(), ext);
    AtomicFile out(folder / name);
    bool ok = false;
    {
      const QuietStderr quiet;  // OctoMap's debug build prints " done." while writing
      ok = format == OctomapFormat::kBinary ? tree.writeBinary(out.tempPath().string())
                                            : tree.write(out.tempPath().string());
    }
    if (!ok)
      throw IoError(fmt::format("{}: OctoMap could not write the tree", (folder / name).string()));
    out.commit();
    tiles.push_back({{"key", {info.key.x, info.key.y}},
                     {"file", name},
                     {"origin_m", {origin.x(), origin.y(), origin.z()}},
                     {"z_reference_m", z_reference_m},
                     {"cells", cells.size()}});
    ++report.tiles;
    report.cells += cells.size();
  }
  const nlohmann::json index = {{"format", "gprmap octomap export"},
                                {"writer", std::string("gprmap ") + versionString()},
                                {"crs", store.options().crs.name()},
                                {"resolution_m", tiling.voxel_size_m},
                                {"octree_format", ext},
                                {"coordinates", "metres from each tile's origin_m (store CRS)"},
                                {"tiles", tiles}};
  writeFileAtomically(folder / "octomap_index.json", index.dump(1) + "\n");
  return report;
}

}  // namespace gprmap::tiles
