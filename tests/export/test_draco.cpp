// Draco tiles decoded by the reference decoder (npm's draco3d, run by Node.js): same point
// counts, classes and positions as the store holds. And the stream framing, parsed by hand.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/run_command.h"
#include "../support/temp_folder.h"
#include "../tiles/store_fixtures.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/export/draco_export.h"

namespace gprmap::exporting {
namespace {

namespace fs = std::filesystem;
// Positions: 16 bits over each tile's point extent (< 25.6 m) is < 0.4 mm.
constexpr double kPositionTolerance_m = 1e-3;

TEST(Draco, TilesDecodeWithTheDraco3dPackage) {
  const fs::path node_modules = fs::path(GPRMAP_SOURCE_DIR) / ".cache" / "node" / "node_modules";
  ASSERT_TRUE(fs::exists(node_modules / "draco3d")) << "tools/install_deps.sh installs draco3d";
  const auto dir = gprmap::testing::freshTempFolder("draco");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  const DracoExportReport r = exportDraco(store, dir / "drc", {});
  EXPECT_EQ(r.tiles, store.tiles().size());
  EXPECT_LT(r.bytes, r.raw_bytes);
  readValidatedJson((dir / "drc" / "draco_index.json").string(), "draco_index.schema.json");
  std::string files;
  for (const tiles::TileInfo& t : store.tiles())
    files += " " + (dir / "drc" / (t.key.name() + ".drc")).string();
  int status = -1;
  const std::string out =
      gprmap::testing::runCommand("NODE_PATH=" + node_modules.string() + " node " +
                                      GPRMAP_SOURCE_DIR + "/tests/export/decode_draco.js" + files,
                                  &status);
  ASSERT_EQ(status, 0) << out;
  const auto decoded = nlohmann::json::parse(out);
  ASSERT_EQ(decoded.size(), store.tiles().size());
  for (std::size_t k = 0; k < decoded.size(); ++k) {
    const tiles::TileInfo t = store.tiles()[k];
    const auto cells = store.cellsOfTile(t.key);
    const auto& d = decoded[k];
    EXPECT_EQ(d.at("points").get<std::size_t>(), cells.size());
    EXPECT_EQ(d.at("crs"), "EPSG:32631");
    EXPECT_EQ(d.at("tile_key"), t.key.name());
    std::map<std::string, int> classes;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
    float confidence_lo = 1e30f, confidence_hi = -1e30f, depth_lo = 1e30f, depth_hi = -1e30f;
    const Eigen::Vector3d origin = store.options().tiling.origin(t.key);
    for (const tiles::Cell& c : cells) {
      ++classes[std::to_string(c.class_id)];
      lo = lo.cwiseMin(c.centre_P - origin);
      hi = hi.cwiseMax(c.centre_P - origin);
      confidence_lo = std::min(confidence_lo, c.confidence);
      confidence_hi = std::max(confidence_hi, c.confidence);
      depth_lo = std::min(depth_lo, c.depth_m);
      depth_hi = std::max(depth_hi, c.depth_m);
    }
    const auto decoded_classes = d.at("classes").get<std::map<std::string, int>>();
    EXPECT_EQ(decoded_classes, classes);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(d.at("min")[a].get<double>(), lo[a], kPositionTolerance_m);
      EXPECT_NEAR(d.at("max")[a].get<double>(), hi[a], kPositionTolerance_m);
    }
    // The float attributes, quantized to 12 bits over each tile's range: within a step of it.
    const auto step = [](float a, float b) { return std::max(b - a, 1e-3f) / 4095.0 + 1e-6; };
    EXPECT_NEAR(d.at("confidence")[0].get<double>(), confidence_lo,
                step(confidence_lo, confidence_hi));
    EXPECT_NEAR(d.at("confidence")[1].get<double>(), confidence_hi,
                step(confidence_lo, confidence_hi));
    EXPECT_NEAR(d.at("depth_m")[0].get<double>(), depth_lo, step(depth_lo, depth_hi));
    EXPECT_NEAR(d.at("depth_m")[1].get<double>(), depth_hi, step(depth_lo, depth_hi));
    EXPECT_GT(confidence_lo, 0.0f);  // the fixture's cells carry evidence: not a zero attribute
  }
}

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

TEST(Draco, StreamFramesEveryTileThenAnEnd) {
  const auto dir = gprmap::testing::freshTempFolder("stream");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  std::ostringstream out;
  const DracoExportReport r = streamDraco(store, out, {});
  const std::string s = out.str();
  ASSERT_EQ(s.substr(0, 8), "GPRMDRC1");
  std::size_t at = 8, tiles_seen = 0;
  bool ended = false;
  while (at < s.size()) {
    const std::uint32_t header_size = u32(s, at);
    const auto header = nlohmann::json::parse(s.substr(at + 4, header_size));
    at += 4 + header_size;
    const std::uint32_t payload = u32(s, at);
    at += 4 + payload;
    if (header.value("end", false)) {
      ended = true;
      EXPECT_EQ(header.at("tiles"), r.tiles);
      break;
    }
    EXPECT_EQ(header.at("bytes").get<std::uint32_t>(), payload);
    EXPECT_EQ(std::string(s.data() + at - payload, 5), "DRACO");  // Draco's own magic
    ++tiles_seen;
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(at, s.size());
  EXPECT_EQ(tiles_seen, store.tiles().size());
  DracoOptions bad;
  bad.speed = 11;
  EXPECT_THROW(exportDraco(store, dir / "x", bad), ConfigError);
}

}  // namespace
}  // namespace gprmap::exporting
