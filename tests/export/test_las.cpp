// LAS export against a store of known cells, read back field by field as LAS 1.4 R15 lays them out:
// the header's counts, scales, offsets and bounds, the CRS's WKT, the class names, the extra-bytes
// descriptors, and every cell once at its exact centre with its class, intensity, confidence and
// depth; vis.gl's LAS reader (npm @loaders.gl/las) decodes the same points; bad
// names and folders write nothing.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "../support/file_bytes.h"
#include "../support/run_command.h"
#include "../support/temp_folder.h"
#include "../tiles/store_fixtures.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/export/las_export.h"

namespace gprmap::exporting {
namespace {

namespace fs = std::filesystem;

template <typename T>
T at(const std::string& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));
  return v;
}

std::string textAt(const std::string& b, std::size_t offset, std::size_t n) {
  std::string s = b.substr(offset, n);
  return s.substr(0, s.find('\0'));
}

struct Vlr {
  std::string user;
  std::uint16_t record = 0;
  std::string payload;
};

struct LasFile {
  std::string bytes;
  std::vector<Vlr> vlrs;
  std::uint32_t point_offset = 0;
  std::uint16_t record_length = 0;
  std::uint64_t points = 0;
  Eigen::Vector3d scale, offset, max, min;
};

LasFile readLas(const fs::path& file) {
  LasFile f;
  f.bytes = gprmap::testing::fileBytes(file);
  const std::string& b = f.bytes;
  EXPECT_EQ(b.substr(0, 4), "LASF");
  EXPECT_EQ(at<std::uint16_t>(b, 6), 16) << "global encoding: WKT only (GPS week time)";
  EXPECT_EQ(at<std::uint8_t>(b, 24), 1);
  EXPECT_EQ(at<std::uint8_t>(b, 25), 4);
  EXPECT_EQ(at<std::uint16_t>(b, 94), 375);
  f.point_offset = at<std::uint32_t>(b, 96);
  const std::uint32_t vlr_count = at<std::uint32_t>(b, 100);
  EXPECT_EQ(at<std::uint8_t>(b, 104), 6);
  f.record_length = at<std::uint16_t>(b, 105);
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(at<std::uint32_t>(b, 107 + 4 * i), 0u) << "legacy counts are zero for format 6";
  EXPECT_EQ(at<std::uint64_t>(b, 227), 0u) << "no waveforms";
  EXPECT_EQ(at<std::uint64_t>(b, 235), 0u) << "no EVLRs";
  EXPECT_EQ(at<std::uint32_t>(b, 243), 0u) << "EVLR count";
  for (int a = 0; a < 3; ++a) {
    f.scale[a] = at<double>(b, 131 + 8 * a);
    f.offset[a] = at<double>(b, 155 + 8 * a);
    f.max[a] = at<double>(b, 179 + 16 * a);
    f.min[a] = at<double>(b, 187 + 16 * a);
  }
  f.points = at<std::uint64_t>(b, 247);
  EXPECT_EQ(at<std::uint64_t>(b, 255), f.points) << "points of return 1";
  for (int r = 1; r < 15; ++r)
    EXPECT_EQ(at<std::uint64_t>(b, 255 + 8 * r), 0u) << "return " << r + 1;
  std::size_t pos = 375;
  for (std::uint32_t i = 0; i < vlr_count; ++i) {
    Vlr v;
    EXPECT_EQ(at<std::uint16_t>(b, pos), 0) << "VLR reserved";
    v.user = textAt(b, pos + 2, 16);
    v.record = at<std::uint16_t>(b, pos + 18);
    const std::uint16_t length = at<std::uint16_t>(b, pos + 20);
    v.payload = b.substr(pos + 54, length);
    pos += 54 + length;
    f.vlrs.push_back(v);
  }
  EXPECT_EQ(pos, f.point_offset);
  EXPECT_EQ(b.size(), f.point_offset + f.points * f.record_length);
  return f;
}

const Vlr* findVlr(const LasFile& f, const std::string& user, std::uint16_t record) {
  for (const Vlr& v : f.vlrs)
    if (v.user == user && v.record == record) return &v;
  return nullptr;
}

TEST(LasExport, EveryCellAtItsCentreWithItsClassAndAttributes) {
  const auto dir = gprmap::testing::freshTempFolder("las");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  const LasExportReport r = exportLas(store, dir / "cells.las");
  const LasFile f = readLas(dir / "cells.las");

  const std::vector<tiles::Cell> cells = tiles::testing::allCells(store);
  ASSERT_GT(cells.size(), 1000u);
  EXPECT_EQ(r.points, cells.size());
  EXPECT_EQ(f.points, cells.size());
  EXPECT_EQ(r.bytes, f.bytes.size());
  EXPECT_EQ(f.record_length, 38);
  EXPECT_DOUBLE_EQ(f.scale.x(), 0.01);  // half of the 2 cm cell

  const Vlr* wkt = findVlr(f, "LASF_Projection", 2112);
  ASSERT_NE(wkt, nullptr);
  EXPECT_NE(wkt->payload.find("UTM zone 31N"), std::string::npos) << wkt->payload;
  EXPECT_EQ(wkt->payload.rfind("COMPD_CS[", 0), 0u) << "heights declared: " << wkt->payload;
  EXPECT_NE(wkt->payload.find("VERT_DATUM[\"Ellipsoid\",2002"), std::string::npos) << wkt->payload;
  EXPECT_EQ(wkt->payload.back(), '\0');
  const Vlr* lookup = findVlr(f, "LASF_Spec", 0);
  ASSERT_NE(lookup, nullptr);
  ASSERT_EQ(lookup->payload.size(), 256u * 16u);
  for (int code = 0; code < 256; ++code) {
    EXPECT_EQ(at<std::uint8_t>(lookup->payload, 16 * code), code);
    const int id = code - 64;
    EXPECT_EQ(textAt(lookup->payload, 16 * code + 1, 15),
              id >= 0 && id < static_cast<int>(classList().size()) ? className(id) : "");
  }
  EXPECT_EQ(textAt(lookup->payload, 16 * 65 + 1, 15), "pipe");
  const Vlr* extra = findVlr(f, "LASF_Spec", 4);
  ASSERT_NE(extra, nullptr);
  ASSERT_EQ(extra->payload.size(), 2u * 192u);
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(at<std::uint16_t>(extra->payload, 192 * d), 0) << "reserved";
    EXPECT_EQ(at<std::uint8_t>(extra->payload, 192 * d + 2), 9) << "float";
    EXPECT_EQ(at<std::uint8_t>(extra->payload, 192 * d + 3), 0)
        << "no no_data, min, max, scale, offset";
  }
  EXPECT_EQ(textAt(extra->payload, 4, 32), "confidence");
  EXPECT_EQ(textAt(extra->payload, 192 + 4, 32), "depth_m");

  // Every point is a cell centre, exactly, once.
  std::map<std::tuple<long long, long long, long long>, const tiles::Cell*> by_position;
  auto key = [](const Eigen::Vector3d& p) {
    return std::make_tuple(std::llround(p.x() * 1000), std::llround(p.y() * 1000),
                           std::llround(p.z() * 1000));
  };
  for (const tiles::Cell& c : cells) by_position[key(c.centre_P)] = &c;
  ASSERT_EQ(by_position.size(), cells.size());
  std::map<int, int> classes;
  Eigen::Vector3d lowest = Eigen::Vector3d::Constant(1e300), highest = -lowest;
  for (std::uint64_t i = 0; i < f.points; ++i) {
    const std::size_t p = f.point_offset + i * f.record_length;
    Eigen::Vector3d xyz;
    for (int a = 0; a < 3; ++a)
      xyz[a] = at<std::int32_t>(f.bytes, p + 4 * a) * f.scale[a] + f.offset[a];
    const auto found = by_position.find(key(xyz));
    ASSERT_NE(found, by_position.end()) << "point " << i << " is no cell centre";
    const tiles::Cell& c = *found->second;
    EXPECT_LT((xyz - c.centre_P).norm(), 1e-6);
    EXPECT_TRUE((xyz.array() >= f.min.array() - 1e-9).all() &&
                (xyz.array() <= f.max.array() + 1e-9).all());
    EXPECT_EQ(at<std::uint8_t>(f.bytes, p + 14), 0x11) << "return 1 of 1";
    EXPECT_EQ(at<std::uint8_t>(f.bytes, p + 15), 0)
        << "no flags (synthetic, key-point, withheld, overlap)";
    for (std::size_t z = 17; z < 30; ++z)
      EXPECT_EQ(at<std::uint8_t>(f.bytes, p + z), 0) << "byte " << z;
    lowest = lowest.cwiseMin(xyz);
    highest = highest.cwiseMax(xyz);
    EXPECT_EQ(at<std::uint8_t>(f.bytes, p + 16), lasClassCode(c.class_id));
    EXPECT_EQ(at<std::uint16_t>(f.bytes, p + 12), std::lround(c.confidence * 65535.0f));
    EXPECT_FLOAT_EQ(at<float>(f.bytes, p + 30), c.confidence);
    EXPECT_FLOAT_EQ(at<float>(f.bytes, p + 34), c.depth_m);
    ++classes[at<std::uint8_t>(f.bytes, p + 16)];
    by_position.erase(found);
  }
  EXPECT_TRUE(by_position.empty());
  EXPECT_EQ(classes[lasClassCode(classId("stone"))], 1);
  EXPECT_LT((lowest - f.min).norm(), 1e-9) << "the header's bounds are the points' extent";
  EXPECT_LT((highest - f.max).norm(), 1e-9);
}

// 3 cm cells: half a cell, 0.015 m, is no step LAS software expects; 0.005 m divides it.
TEST(LasExport, CoarseCellsGetACommonScaleThatKeepsCentresExact) {
  const auto dir = gprmap::testing::freshTempFolder("las_coarse");
  tiles::StoreOptions o = tiles::testing::delftStore();
  o.tiling.voxel_size_m = 0.03;
  o.tiling.tile_size_m = 25.8;
  tiles::TileStore store = tiles::TileStore::create(dir / "s", o);
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  exportLas(store, dir / "coarse.las");
  const LasFile f = readLas(dir / "coarse.las");
  EXPECT_DOUBLE_EQ(f.scale.x(), 0.005);
  const std::vector<tiles::Cell> cells = tiles::testing::allCells(store);
  ASSERT_EQ(f.points, cells.size());
  for (std::uint64_t i = 0; i < f.points; ++i) {
    const std::size_t p = f.point_offset + i * f.record_length;
    Eigen::Vector3d xyz;
    for (int a = 0; a < 3; ++a)
      xyz[a] = at<std::int32_t>(f.bytes, p + 4 * a) * f.scale[a] + f.offset[a];
    double nearest = 1e9;
    for (const tiles::Cell& c : cells) nearest = std::min(nearest, (c.centre_P - xyz).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  EXPECT_THROW(lasClassCode(192), ConfigError);
  EXPECT_EQ(lasClassCode(191), 255);
}

TEST(LasExport, VisGlsReaderReadsTheSamePoints) {
  const fs::path node_modules = fs::path(GPRMAP_SOURCE_DIR) / ".cache" / "node" / "node_modules";
  ASSERT_TRUE(fs::exists(node_modules / "@loaders.gl" / "las"))
      << "tools/install_deps.sh installs @loaders.gl/las";
  const auto dir = gprmap::testing::freshTempFolder("las_read");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  const LasExportReport r = exportLas(store, dir / "cells.las");
  int status = 0;
  const std::string out = gprmap::testing::runCommand(
      "node " + std::string(GPRMAP_SOURCE_DIR) + "/tests/export/read_las.mjs " +
          node_modules.string() + " " + (dir / "cells.las").string(),
      &status);
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["points"], r.points);
  EXPECT_EQ(j["decoded"], r.points);
  EXPECT_EQ(j["version"], "1.4");
  EXPECT_EQ(j["format"], 6);
  EXPECT_EQ(j["classes"][std::to_string(lasClassCode(classId("pipe")))], r.points - 1);
  EXPECT_EQ(j["classes"][std::to_string(lasClassCode(classId("stone")))], 1);
  const Eigen::Vector3d start = ProjectedCrs(31, true).toProjected({52.0116, 4.3571, 44.6});
  EXPECT_NEAR(j["min"][0].get<double>(), start.x() - 0.01, 0.02);
  EXPECT_NEAR(j["min"][1].get<double>(), start.y() - 0.01, 0.02);
  EXPECT_NEAR(j["max"][1].get<double>(), start.y() + 29.99, 0.02);
}

TEST(LasExport, BadNamesAndFoldersWriteNothing) {
  const auto dir = gprmap::testing::freshTempFolder("las_bad");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  EXPECT_THROW(exportLas(store, dir / "cells.laz"), ConfigError);
  EXPECT_THROW(exportLas(store, dir / "missing" / "cells.las"), IoError);
  EXPECT_FALSE(fs::exists(dir / "cells.laz"));
  EXPECT_FALSE(fs::exists(dir / "missing"));
  tiles::TileStore empty = tiles::TileStore::create(dir / "e", tiles::testing::delftStore());
  EXPECT_EQ(exportLas(empty, dir / "empty.las").points, 0u);
  EXPECT_EQ(readLas(dir / "empty.las").points, 0u);
}

}  // namespace
}  // namespace gprmap::exporting
