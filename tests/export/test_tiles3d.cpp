// 3D Tiles export against a store of known cells: every cell comes out once, where GeographicLib
// puts its centre on the globe (UTM reverse, then geocentric, both independent of gprmap's own
// geodesy), with its class, colour, confidence and depth; the boxes and the root region hold
// them; a tileset across the antimeridian gets a region whose west lies east of its east; the
// Khronos glTF-Validator finds nothing wrong in the tiles; bad input writes nothing.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "../support/file_bytes.h"
#include "../support/run_command.h"
#include "../support/temp_folder.h"
#include "../tiles/store_fixtures.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/export/tiles3d_export.h"

namespace gprmap::exporting {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// float32 positions within 13 m of the frame's origin: steps of 1 micrometre.
constexpr double kPositionTolerance_m = 1e-4;
constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

struct Glb {
  json gltf;
  std::string bin;
};

/// Parses the GLB container by the specification, failing the test on any departure from it.
Glb parseGlb(const std::string& b) {
  Glb g;
  EXPECT_GE(b.size(), 20u);
  EXPECT_EQ(u32(b, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(u32(b, 4), 2u);
  EXPECT_EQ(u32(b, 8), b.size());
  const std::uint32_t json_length = u32(b, 12);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(json_length % 4, 0u);
  g.gltf = json::parse(b.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(u32(b, bin_at + 4), 0x004E4942u);  // "BIN\0"
  g.bin = b.substr(bin_at + 8, u32(b, bin_at));
  return g;
}

template <typename T>
T valueAt(const Glb& g, int accessor, std::size_t i) {
  const json& a = g.gltf["accessors"][accessor];
  const json& view = g.gltf["bufferViews"][a["bufferView"].get<int>()];
  const std::size_t stride = view.value("byteStride", sizeof(T));
  const std::size_t at =
      view["byteOffset"].get<std::size_t>() + a.value("byteOffset", 0u) + i * stride;
  T v;
  std::memcpy(&v, g.bin.data() + at, sizeof(T));
  return v;
}

Eigen::Vector3d geographicLibEcef(const tiles::StoreOptions& o, const Eigen::Vector3d& p) {
  double lat = 0, lon = 0, x = 0, y = 0, z = 0;
  GeographicLib::UTMUPS::Reverse(o.crs.utmZone(), o.crs.north(), p.x(), p.y(), lat, lon);
  GeographicLib::Geocentric::WGS84().Forward(lat, lon, p.z(), x, y, z);
  return {x, y, z};
}

struct ExportedPoint {
  Eigen::Vector3d ecef;
  Eigen::Vector3d local;  ///< in the child's frame, z up
  int class_id = 0;
  float confidence = 0, depth = 0;
  std::array<std::uint8_t, 4> rgba{};
  std::size_t child = 0;
};

/// `node` with its external tilesets put in place: a node whose content is a tileset file becomes
/// that tileset's root (its asset checked), and every content URI is made relative to `dir`.
json inlineExternal(const fs::path& dir, json node, const fs::path& from = "") {
  if (node.contains("content")) {
    const fs::path uri = (from / node["content"]["uri"].get<std::string>()).lexically_normal();
    if (uri.extension() == ".json") {
      EXPECT_FALSE(node.contains("children")) << "a tile with external content has no children";
      const json external = json::parse(gprmap::testing::fileBytes(dir / uri));
      EXPECT_EQ(external["asset"]["version"], "1.1");
      EXPECT_EQ(external["geometricError"], node["geometricError"]);
      return inlineExternal(dir, external["root"], uri.parent_path());
    }
    node["content"]["uri"] = uri.string();
  }
  if (node.contains("children"))
    for (json& child : node["children"]) child = inlineExternal(dir, child, from);
  return node;
}

/// The tileset's leaves (nodes with content), depth first.
void collectLeaves(const json& node, std::vector<const json*>* leaves) {
  if (node.contains("content")) leaves->push_back(&node);
  if (!node.contains("children")) return;
  for (const json& child : node["children"]) collectLeaves(child, leaves);
}

std::vector<ExportedPoint> readExport(const fs::path& dir, json* tileset,
                                      std::vector<const json*>* leaves) {
  *tileset = json::parse(gprmap::testing::fileBytes(dir / "tileset.json"));
  (*tileset)["root"] = inlineExternal(dir, (*tileset)["root"]);
  std::vector<ExportedPoint> out;
  collectLeaves((*tileset)["root"], leaves);
  for (std::size_t c = 0; c < leaves->size(); ++c) {
    const json& child = *(*leaves)[c];
    const auto m = child["transform"].get<std::vector<double>>();
    const Eigen::Map<const Eigen::Matrix4d> transform(m.data());
    const Glb g =
        parseGlb(gprmap::testing::fileBytes(dir / child["content"]["uri"].get<std::string>()));
    const json& primitive = g.gltf["meshes"][0]["primitives"][0];
    EXPECT_EQ(primitive["mode"], 0);
    const json& att = primitive["attributes"];
    const std::size_t n = g.gltf["accessors"][att["POSITION"].get<int>()]["count"];
    for (std::size_t i = 0; i < n; ++i) {
      ExportedPoint p;
      const auto xyz = valueAt<std::array<float, 3>>(g, att["POSITION"], i);
      p.local = Eigen::Vector3d(xyz[0], -xyz[2], xyz[1]);  // glTF y-up -> 3D Tiles z-up
      p.ecef = (transform * p.local.homogeneous()).head<3>();
      p.class_id = valueAt<std::uint8_t>(g, att["_CLASS_ID"], i);
      p.confidence = valueAt<float>(g, att["_CONFIDENCE"], i);
      p.depth = valueAt<float>(g, att["_DEPTH"], i);
      p.rgba = valueAt<std::array<std::uint8_t, 4>>(g, att["COLOR_0"], i);
      p.child = c;
      out.push_back(p);
    }
  }
  return out;
}

/// sRGB to linear bytes (IEC 61966-2-1), as glTF's COLOR_0 holds them.
std::array<std::uint8_t, 4> linearised(std::array<std::uint8_t, 4> rgba) {
  for (int i = 0; i < 3; ++i) {
    const double c = rgba[i] / 255.0;
    rgba[i] = static_cast<std::uint8_t>(
        std::lround(255.0 * (c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4))));
  }
  return rgba;
}

tiles::Observation pipeCell(const Eigen::Vector3d& position_P) {
  tiles::Observation o;
  o.position_P = position_P;
  o.class_id = classId("pipe");
  return o;
}

bool insideBox(const json& box, const Eigen::Vector3d& local) {
  for (int a = 0; a < 3; ++a) {
    const double half = box[3 + 4 * a].get<double>();
    if (std::abs(local[a] - box[a].get<double>()) > half) return false;
  }
  return true;
}

TEST(Tiles3d, EveryCellIsWhereGeographicLibPutsIt) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  const Tiles3dExportReport r = exportTiles3d(store, dir / "3d");

  readValidatedJson((dir / "3d" / "gprmap_3dtiles.json").string(), "tiles3d_index.schema.json");
  json tileset;
  std::vector<const json*> leaves;
  const std::vector<ExportedPoint> points = readExport(dir / "3d", &tileset, &leaves);
  EXPECT_EQ(tileset["asset"]["version"], "1.1");
  EXPECT_EQ(tileset["root"]["refine"], "ADD");
  EXPECT_FALSE(tileset["root"].contains("content"));

  const auto& options = store.options();
  const std::vector<tiles::Cell> all = tiles::testing::allCells(store);
  const std::size_t cells_in_store = all.size();
  std::set<tiles::TileKey> keys;
  for (const tiles::Cell& c : all) keys.insert(c.tile);
  const std::size_t tiles_with_cells = keys.size();
  ASSERT_GE(tiles_with_cells, 2u) << "the fixture's pipe crosses a tile border";
  EXPECT_EQ(r.tiles, tiles_with_cells);
  EXPECT_EQ(r.points, cells_in_store);
  ASSERT_EQ(points.size(), cells_in_store);
  EXPECT_EQ(leaves.size(), tiles_with_cells);

  // Each cell matched by exactly one exported point at its centre, with its attributes.
  std::vector<Eigen::Vector3d> cell_ecef;
  for (const tiles::Cell& c : all) cell_ecef.push_back(geographicLibEcef(options, c.centre_P));
  std::vector<int> hits(all.size(), 0);
  for (const ExportedPoint& p : points) {
    std::size_t best = 0;
    double best_d = 1e9;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const double d = (cell_ecef[i] - p.ecef).norm();
      if (d < best_d) best_d = d, best = i;
    }
    ASSERT_LT(best_d, kPositionTolerance_m);
    ++hits[best];
    EXPECT_EQ(p.class_id, all[best].class_id);
    EXPECT_FLOAT_EQ(p.confidence, all[best].confidence);
    EXPECT_FLOAT_EQ(p.depth, all[best].depth_m);
    EXPECT_EQ(p.rgba, linearised(classColour(all[best].class_id)));
    EXPECT_TRUE(insideBox((*leaves[p.child])["boundingVolume"]["box"], p.local));
  }
  for (int h : hits) EXPECT_EQ(h, 1);
  EXPECT_NE(classColour(classId("pipe")), classColour(classId("stone")));

  // The root region (radians, ellipsoidal heights) holds every point.
  const auto region = tileset["root"]["boundingVolume"]["region"].get<std::vector<double>>();
  ASSERT_EQ(region.size(), 6u);
  EXPECT_LT(region[0], region[2]);
  for (const ExportedPoint& p : points) {
    double lat = 0, lon = 0, h = 0;
    GeographicLib::Geocentric::WGS84().Reverse(p.ecef.x(), p.ecef.y(), p.ecef.z(), lat, lon, h);
    EXPECT_GE(lon * kRadiansPerDegree, region[0]);
    EXPECT_LE(lon * kRadiansPerDegree, region[2]);
    EXPECT_GE(lat * kRadiansPerDegree, region[1]);
    EXPECT_LE(lat * kRadiansPerDegree, region[3]);
    EXPECT_GE(h, region[4]);
    EXPECT_LE(h, region[5]);
  }
  // The fixture's pipe lies at 44.6 m ellipsoidal height in Delft.
  EXPECT_NEAR(0.5 * (region[4] + region[5]), 44.6, 0.5);
}

// Fiji lies across the antimeridian; a store there in zone 60 has cells on both sides of it.
TEST(Tiles3d, ARegionAcrossTheAntimeridianRunsEastOverIt) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_am");
  tiles::StoreOptions o;
  o.crs = ProjectedCrs(60, false);
  tiles::TileStore store = tiles::TileStore::create(dir / "s", o);
  std::vector<tiles::Observation> obs;
  for (double lon : {179.9998, -179.9998})
    obs.push_back(pipeCell(o.crs.toProjected({-16.8, lon, 10.0})));
  store.ingest("fiji", "test/fiji", obs);
  exportTiles3d(store, dir / "3d");
  json tileset;
  std::vector<const json*> leaves;
  const std::vector<ExportedPoint> points = readExport(dir / "3d", &tileset, &leaves);
  ASSERT_EQ(points.size(), 2u);
  const auto region = tileset["root"]["boundingVolume"]["region"].get<std::vector<double>>();
  EXPECT_GT(region[0], region[2]) << "west of the antimeridian is east of its east";
  EXPECT_GT(region[0], 179.99 * kRadiansPerDegree);
  EXPECT_LT(region[2], -179.99 * kRadiansPerDegree);
}

/// A node's region [west, south, east, north, low, high] holds another's (no antimeridian here).
bool regionHolds(const json& outer, const json& inner) {
  const auto o = outer.get<std::vector<double>>(), i = inner.get<std::vector<double>>();
  constexpr double kSlack = 1e-10;  // radians: 0.6 mm
  return o[0] <= i[0] + kSlack && o[1] <= i[1] + kSlack && o[2] >= i[2] - kSlack &&
         o[3] >= i[3] - kSlack && o[4] <= i[4] + 1e-6 && o[5] >= i[5] - 1e-6;
}

/// Checks a node and everything below it: a child's error below its parent's, an inner node's
/// region holding its children's (a leaf's box corners, through its transform, inside it).
void checkNode(const json& node, int depth, int* max_depth, std::size_t* leaves) {
  *max_depth = std::max(*max_depth, depth);
  if (node.contains("content")) {
    ++*leaves;
    EXPECT_EQ(node["geometricError"], 0.0);
    return;
  }
  EXPECT_FALSE(node["children"].empty());
  for (const json& child : node["children"]) {
    EXPECT_LT(child["geometricError"].get<double>(), node["geometricError"].get<double>());
    if (child["boundingVolume"].contains("region")) {
      EXPECT_TRUE(regionHolds(node["boundingVolume"]["region"], child["boundingVolume"]["region"]));
    } else {
      const auto m = child["transform"].get<std::vector<double>>();
      const Eigen::Map<const Eigen::Matrix4d> transform(m.data());
      const auto b = child["boundingVolume"]["box"].get<std::vector<double>>();
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d local(b[0] + ((corner & 1) ? b[3] : -b[3]),
                                    b[1] + ((corner & 2) ? b[7] : -b[7]),
                                    b[2] + ((corner & 4) ? b[11] : -b[11]));
        const Eigen::Vector3d ecef = (transform * local.homogeneous()).head<3>();
        double lat = 0, lon = 0, h = 0;
        GeographicLib::Geocentric::WGS84().Reverse(ecef.x(), ecef.y(), ecef.z(), lat, lon, h);
        const json point = {lon * kRadiansPerDegree,
                            lat * kRadiansPerDegree,
                            lon * kRadiansPerDegree,
                            lat * kRadiansPerDegree,
                            h,
                            h};
        EXPECT_TRUE(regionHolds(node["boundingVolume"]["region"], point));
      }
    }
    checkNode(child, depth + 1, max_depth, leaves);
  }
}

/// 41 tiles: a cable's cells in 40 tiles in a row east, and a stone 300 m north.
void fillFortyOneTiles(tiles::TileStore& store) {
  const Eigen::Vector3d start = ProjectedCrs(31, true).toProjected({52.0116, 4.3571, 44.6});
  std::vector<tiles::Observation> obs;
  for (int i = 0; i < 40; ++i) {
    tiles::Observation o;
    o.position_P = start + Eigen::Vector3d(25.6 * i, 0.0, 0.0);
    o.class_id = classId("cable");
    obs.push_back(o);
  }
  tiles::Observation stone;
  stone.position_P = start + Eigen::Vector3d(100.0, 300.0, -0.5);
  stone.class_id = classId("stone");
  obs.push_back(stone);
  store.ingest("long", "test/long", obs);
}

// A quadtree of the 41 tiles: every leaf a tile, every inner node holding what lies below it.
TEST(Tiles3d, ManyTilesHangInAQuadtree) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_tree");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  fillFortyOneTiles(store);
  const Tiles3dExportReport r = exportTiles3d(store, dir / "3d");
  EXPECT_EQ(r.tiles, 41u);
  json tileset = json::parse(gprmap::testing::fileBytes(dir / "3d" / "tileset.json"));
  const json index = json::parse(gprmap::testing::fileBytes(dir / "3d" / "gprmap_3dtiles.json"));
  EXPECT_GE(index["external_tilesets"].size(), 2u)
      << "quadrants of 32 tiles are tilesets of their own";
  for (const json& file : index["external_tilesets"])
    EXPECT_TRUE(fs::exists(dir / "3d" / file.get<std::string>())) << file;
  tileset["root"] = inlineExternal(dir / "3d", tileset["root"]);
  int max_depth = 0;
  std::size_t leaves = 0;
  checkNode(tileset["root"], 0, &max_depth, &leaves);
  EXPECT_EQ(leaves, 41u);
  EXPECT_GE(max_depth, 4) << "64 tile keys a side halve at least 4 times before single tiles";
  EXPECT_LE(tileset["root"]["children"].size(), 4u);
  EXPECT_EQ(tileset["geometricError"], tileset["root"]["geometricError"]);
}

TEST(Tiles3d, TheKhronosValidatorFindsNoErrorOrWarning) {
  const fs::path node_modules = fs::path(GPRMAP_SOURCE_DIR) / ".cache" / "node" / "node_modules";
  ASSERT_TRUE(fs::exists(node_modules / "gltf-validator"))
      << "tools/install_deps.sh installs gltf-validator";
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_valid");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  exportTiles3d(store, dir / "3d");
  std::string files;
  for (const auto& e : fs::directory_iterator(dir / "3d" / "tiles"))
    files += " " + e.path().string();
  int status = 0;
  const std::string out =
      gprmap::testing::runCommand("NODE_PATH=" + node_modules.string() + " node " +
                                      GPRMAP_SOURCE_DIR + "/tests/export/validate_gltf.js" + files,
                                  &status);
  ASSERT_EQ(status, 0) << out;
  const json reports = json::parse(out);
  ASSERT_GE(reports.size(), 2u);
  for (const json& r : reports) {
    EXPECT_EQ(r["errors"], 0) << r.dump(1);
    EXPECT_EQ(r["warnings"], 0) << r.dump(1);
  }
}

// CesiumJS (headless Chromium) walks the quadtree and loads every leaf when told to refine down
// to its cells (maximum screen-space error 1 pixel): all 41 points, no error, no warning.
TEST(Tiles3d, CesiumLoadsEveryLeafOfTheQuadtree) {
  const fs::path node_modules = fs::path(GPRMAP_SOURCE_DIR) / ".cache" / "node" / "node_modules";
  ASSERT_TRUE(fs::exists(node_modules / "cesium") && fs::exists(node_modules / "playwright-core") &&
              fs::exists("/usr/bin/chromium"))
      << "tools/install_deps.sh installs cesium, playwright-core and chromium";
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_cesium");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  fillFortyOneTiles(store);
  exportTiles3d(store, dir / "3d");
  int status = 0;
  const fs::path log = dir / "cesium.log";
  const std::string out = gprmap::testing::runCommand(
      "MAX_SSE=1 node " + std::string(GPRMAP_SOURCE_DIR) +
          "/tests/export/cesium_check_tileset.js " + (dir / "3d").string() + " " +
          node_modules.string() + " 41 2>" + log.string(),
      &status);
  ASSERT_FALSE(out.empty()) << "no result; its log:\n" << gprmap::testing::fileBytes(log);
  const json r = json::parse(out);
  EXPECT_EQ(status, 0) << out;
  EXPECT_TRUE(r["ok"].get<bool>()) << r["errors"].dump();
  EXPECT_EQ(r["statistics"]["numberOfPointsLoaded"], 41);
  EXPECT_EQ(r["statistics"]["numberOfTilesWithContentReady"], 41);
  EXPECT_TRUE(r["warnings"].empty()) << r["warnings"].dump();
  EXPECT_NEAR(r["boundingSphere"]["lat"].get<double>(), 52.013, 0.01);
}

/// Every point of `leaf` inside each region on its way from the root.
void checkPointsInRegions(const json& node, std::vector<std::vector<double>>* ancestors,
                          const std::vector<ExportedPoint>& points,
                          const std::vector<const json*>& leaves) {
  if (node.contains("content")) {
    const auto at = std::find(leaves.begin(), leaves.end(), &node) - leaves.begin();
    for (const ExportedPoint& p : points) {
      if (p.child != static_cast<std::size_t>(at)) continue;
      double lat = 0, lon = 0, h = 0;
      GeographicLib::Geocentric::WGS84().Reverse(p.ecef.x(), p.ecef.y(), p.ecef.z(), lat, lon, h);
      for (const auto& r : *ancestors) {
        EXPECT_GE(lon * kRadiansPerDegree, r[0]);
        EXPECT_LE(lon * kRadiansPerDegree, r[2]);
        EXPECT_GE(lat * kRadiansPerDegree, r[1]);
        EXPECT_LE(lat * kRadiansPerDegree, r[3]);
        EXPECT_GE(h, r[4]) << "a cell below its ancestor's region";
        EXPECT_LE(h, r[5]);
      }
    }
    return;
  }
  ancestors->push_back(node["boundingVolume"]["region"].get<std::vector<double>>());
  for (const json& child : node["children"]) checkPointsInRegions(child, ancestors, points, leaves);
  ancestors->pop_back();
}

// The biggest tiles (1310.72 m of 2 cm cells) far north: a tangent-plane box's corners are not
// its lowest or northernmost points, the regions must hold the cells themselves.
TEST(Tiles3d, RegionsHoldTheCellsOfBigTilesFarNorth) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_big");
  tiles::StoreOptions o;
  o.crs = ProjectedCrs(33, true);
  o.tiling.tile_size_m = 1310.72;
  tiles::TileStore store = tiles::TileStore::create(dir / "s", o);
  const Eigen::Vector3d corner =
      o.tiling.origin(o.tiling.tileOf(o.crs.toProjected({70.0, 15.0, 10.0})));
  std::vector<tiles::Observation> obs;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      obs.push_back(pipeCell(corner + Eigen::Vector3d(1.0 + 327.17 * i, 1.0 + 327.17 * j, 10.0)));
  store.ingest("north", "test/north", obs);
  exportTiles3d(store, dir / "3d");
  json tileset;
  std::vector<const json*> leaves;
  const std::vector<ExportedPoint> points = readExport(dir / "3d", &tileset, &leaves);
  ASSERT_EQ(points.size(), 25u);
  std::vector<std::vector<double>> ancestors;
  checkPointsInRegions(tileset["root"], &ancestors, points, leaves);
}

// An interrupted export throws, and leaves no tileset (run in a child process: the interruption
// is process-wide).
TEST(Tiles3d, AnInterruptedExportStopsAndWritesNoTileset) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_stop");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  // Threadsafe: the child runs this test anew rather than a fork of a process with threads.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        requestInterrupt(2);
        try {
          exportTiles3d(store, dir / "3d");
        } catch (const CancelledError&) {
          std::exit(fs::exists(dir / "3d" / "tileset.json") ? 3 : 0);
        }
        std::exit(2);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(Tiles3d, ATileStoresFolderIsNeverWrittenInto) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_store");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  EXPECT_THROW(exportTiles3d(store, dir / "s"), IoError);
  EXPECT_EQ(tiles::TileStore::open(dir / "s").tiles().size(), store.tiles().size());
  EXPECT_FALSE(fs::exists(dir / "s" / "gprmap_3dtiles.json"));
  for (const auto& e : fs::recursive_directory_iterator(dir / "s"))
    EXPECT_NE(e.path().extension(), ".glb") << e.path();
}

TEST(Tiles3d, AnEmptyStoreOrAStrayCellIsRefused) {
  const auto dir = gprmap::testing::freshTempFolder("tiles3d_bad");
  tiles::TileStore store = tiles::TileStore::create(dir / "s", tiles::testing::delftStore());
  try {
    exportTiles3d(store, dir / "3d");
    ADD_FAILURE() << "an empty store was exported";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "s").string() + ": the store has no occupied"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "3d"));  // refused before anything is made
  store.ingest("s1", "test/s1", tiles::testing::pipeAndStone());
  const auto tiles = store.tiles();
  std::vector<tiles::Cell> cells = store.cellsOfTile(tiles.front().key);
  EXPECT_THROW(encodeGlbTile({}, tiles.front().key, store.options()), ConfigError);
  EXPECT_THROW(encodeGlbTile(cells, tiles::TileKey{tiles.front().key.x + 7, 0}, store.options()),
               ConfigError);
}

}  // namespace
}  // namespace gprmap::exporting
