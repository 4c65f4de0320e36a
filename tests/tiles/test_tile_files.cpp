// Tile files as other tools see them: OpenVDB's vdb_print, OctoMap's library and tools, and the
// golden store of tiles/golden/ that keeps the format stable.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>

#include "../support/run_command.h"
#include "../support/temp_folder.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/tiles/octomap_export.h"
#include "store_fixtures.h"

namespace gprmap::tiles {
namespace {

namespace fs = std::filesystem;
const fs::path kGolden = fs::path(GPRMAP_SOURCE_DIR) / "tiles" / "golden" / "v1";

/// The golden store's content: two surveys, a short pipe, a stone and descriptors.
void fillGolden(TileStore& s) {
  auto obs = testing::pipeAndStone();
  obs.erase(obs.begin() + 100, obs.end() - 1);  // 1 m of pipe and the stone
  // (The golden files name this file as both surveys' source: written before one source under
  // two ids was refused; a store's reader does not check it.)
  s.ingest("golden-1", "tests/tiles/test_tile_files.cpp: golden-1", obs);
  s.ingest("golden-2", "tests/tiles/test_tile_files.cpp: golden-2", {obs.back()});
  DescriptorRecord r;
  r.position_P = obs.front().position_P;
  r.line = 1;
  r.trace = 7;
  r.vector = {0.25f, -1.0f, 4.0f, 0.0f};
  s.putDescriptors("golden-1", {r}, "test-vector/1");
}

TEST(TileFiles, VdbPrintListsTheGridsAndMetadata) {
  const auto dir = gprmap::testing::freshTempFolder("vdb");
  TileStore s = TileStore::create(dir / "s", testing::delftStore());
  s.ingest("s1", "test/s1", testing::pipeAndStone());
  for (const TileInfo& t : s.tiles()) {
    int status = -1;
    const std::string out = gprmap::testing::runCommand(
        "vdb_print -l " + s.tilePath(t.key).string() + " 2>&1", &status);
    ASSERT_EQ(status, 0) << out;
    for (const char* needle : {"Name: occupancy", "Name: class", "Name: confidence",
                               "Name: depth_m", "crs: EPSG:32631", "gprmap_tile_format: 1"}) {
      EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
    }
    EXPECT_NE(out.find("tile_key: " + t.key.name()), std::string::npos);
    std::smatch m;
    const std::regex active("Name: occupancy[\\s\\S]*?Number of active voxels:\\s+([\\d,]+)");
    ASSERT_TRUE(std::regex_search(out, m, active)) << out;
    std::string count = m[1];
    count.erase(std::remove(count.begin(), count.end(), ','), count.end());  // "1,280"
    EXPECT_EQ(std::stoul(count), t.cells);
  }
}

TEST(TileFiles, OctomapTreesReadBackInOctomap) {
  const auto dir = gprmap::testing::freshTempFolder("octomap");
  TileStore s = TileStore::create(dir / "s", testing::delftStore());
  s.ingest("s1", "test/s1", testing::pipeAndStone());
  const OctomapExportReport r = exportOctomap(s, dir / "bt", OctomapFormat::kBinary);
  EXPECT_EQ(r.tiles, s.tiles().size());
  std::size_t occupied = 0;
  for (const TileInfo& t : s.tiles()) {
    const fs::path bt = dir / "bt" / (t.key.name() + ".bt");
    octomap::OcTree tree(bt.string());
    EXPECT_DOUBLE_EQ(tree.getResolution(), 0.02);
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
      occupied += tree.isNodeOccupied(*it);
    int status = -1;
    const std::string out = gprmap::testing::runCommand(
        "convert_octree " + bt.string() + " " + (dir / "x.ot").string() + " 2>&1", &status);
    EXPECT_EQ(status, 0) << out;
  }
  EXPECT_EQ(occupied, r.cells);
  readValidatedJson((dir / "bt" / "octomap_index.json").string(), "octomap_index.schema.json");
  const OctomapExportReport full = exportOctomap(s, dir / "ot", OctomapFormat::kFull);
  EXPECT_EQ(full.cells, r.cells);
}

/// Every occupied leaf of the trees `exportOctomap` wrote into `folder`, put back in the store's
/// CRS with the index's origins; the number of leaves that are exactly (to 0.1 mm) a store cell.
std::size_t leavesOnStoreCells(const TileStore& s, const fs::path& folder, std::size_t* leaves) {
  const auto index =
      readValidatedJson((folder / "octomap_index.json").string(), "octomap_index.schema.json");
  const std::vector<Cell> cells = testing::allCells(s);
  std::size_t on_cells = 0;
  *leaves = 0;
  for (const auto& t : index.at("tiles")) {
    octomap::OcTree tree((folder / t.at("file").get<std::string>()).string());
    const Eigen::Vector3d origin(t.at("origin_m").at(0).get<double>(),
                                 t.at("origin_m").at(1).get<double>(),
                                 t.at("origin_m").at(2).get<double>());
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      ++*leaves;
      const Eigen::Vector3d p = origin + Eigen::Vector3d(it.getX(), it.getY(), it.getZ());
      on_cells += std::any_of(cells.begin(), cells.end(),
                              [&](const Cell& c) { return (c.centre_P - p).norm() < 1e-4; });
    }
  }
  return on_cells;
}

TEST(TileFiles, OctomapVoxelsAreTheStoresCellsForAnyTiling) {
  const auto dir = gprmap::testing::freshTempFolder("octomap_tilings");
  // The largest tiles (65536 cells of 2 cm: cells up to 1310 m from a tile's corner) and cells
  // that do not divide a metre (3 cm): every leaf must come back on its cell.
  for (const auto& [tile_m, voxel_m] : {std::pair{1310.72, 0.02}, std::pair{25.5, 0.03}}) {
    StoreOptions o = testing::delftStore();
    o.tiling.tile_size_m = tile_m;
    o.tiling.voxel_size_m = voxel_m;
    const fs::path store = dir / fmt::format("s{}", voxel_m);
    TileStore s = TileStore::create(store, o);
    s.ingest("s1", "test/s1", testing::pipeAndStone());
    const fs::path out = dir / fmt::format("bt{}", voxel_m);
    const OctomapExportReport r = exportOctomap(s, out, OctomapFormat::kBinary);
    std::size_t leaves = 0;
    EXPECT_EQ(leavesOnStoreCells(s, out, &leaves), r.cells) << tile_m;
    EXPECT_EQ(leaves, r.cells) << tile_m;
    EXPECT_GT(r.cells, 100u);
  }
}

TEST(TileFiles, GoldenStoreReadsBack) {
  if (std::getenv("GPRMAP_WRITE_GOLDEN")) {
    fs::remove_all(kGolden);
    TileStore s = TileStore::create(kGolden, testing::delftStore());
    fillGolden(s);
    fs::remove(kGolden / ".lock");
  }
  ASSERT_TRUE(fs::exists(kGolden / "tileset.json")) << "run with GPRMAP_WRITE_GOLDEN=1 once";
  // A copy: opening for reading never writes, but the test must not depend on that.
  const auto dir = gprmap::testing::freshTempFolder("golden");
  fs::copy(kGolden, dir / "g", fs::copy_options::recursive);
  const TileStore g = TileStore::open(dir / "g");
  EXPECT_EQ(g.options().crs.name(), "EPSG:32631");
  EXPECT_DOUBLE_EQ(g.options().tiling.tile_size_m, 25.6);
  EXPECT_DOUBLE_EQ(g.options().tiling.voxel_size_m, 0.02);
  ASSERT_EQ(g.surveys().size(), 2u);
  EXPECT_EQ(g.surveys()[0].id, "golden-1");
  const auto obs = testing::pipeAndStone();
  EXPECT_EQ(g.cellsOfClass(classId("pipe")).size(), 51u);  // 1 m in 1 cm steps, not cell-aligned
  const auto stone = g.cellsInRadius(obs.back().position_P, 0.03);
  ASSERT_EQ(stone.size(), 1u);
  EXPECT_EQ(stone[0].class_id, classId("stone"));
  // Seen by both surveys: twice the hit (0.85 * 0.6 each).
  EXPECT_NEAR(stone[0].log_odds, 2 * 0.85 * 0.6, 1e-6);
  const auto d = g.descriptorsNear(obs.front().position_P, 1.0);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].trace, 7);
  EXPECT_EQ(d[0].vector, std::vector<float>({0.25f, -1.0f, 4.0f, 0.0f}));
  // What this version writes today holds the same cells as the golden files.
  TileStore now = TileStore::create(dir / "now", testing::delftStore());
  fillGolden(now);
  ASSERT_EQ(now.tiles().size(), g.tiles().size());
  for (std::size_t k = 0; k < g.tiles().size(); ++k)
    EXPECT_EQ(now.tiles()[k].key, g.tiles()[k].key);
  testing::expectSameCells(testing::allCells(g), testing::allCells(now));
}

}  // namespace
}  // namespace gprmap::tiles
