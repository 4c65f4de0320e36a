// GIS vector export against a store of known objects: two parallel pipes 30 cm apart, a cable with
// a gap, a stone. The objects must come out as drawn (lines where they run, in the right place
// and length, the parallel pipes apart), and GeoJSON / GeoPackage files read back through GDAL
// with those coordinates (WGS84 from GeographicLib for the GeoJSON, the store's CRS for the
// GeoPackage).

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/temp_folder.h"
#include "../tiles/store_fixtures.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/export/vector_export.h"

namespace gprmap::exporting {
namespace {
namespace fs = std::filesystem;

constexpr double kCell_m = 0.02;
// A line's ends and vertices are cell centres of a 2 cm grid, its ends moved onto the run's
// extreme cells: within a cell and a half of the drawn axis.
constexpr double kPositionTolerance_m = 0.03;
// One degree of latitude is 111.25 km at 52 N; of longitude 68.5 km.
constexpr double kLatitudeDegreesPerMetre = 1.0 / 111250.0;
constexpr double kLongitudeDegreesPerMetre = 1.0 / 68500.0;

struct Scene {
  Eigen::Vector3d origin_P;  ///< the first pipe's western end, on its axis
  Eigen::Vector3d pipe_direction = Eigen::Vector3d(3.0, 0.4, 0.0);
  std::vector<tiles::Observation> observations;
};

void addTube(Scene& s, const Eigen::Vector3d& start, const Eigen::Vector3d& run, double radius,
             const char* cls, double depth_m, double gap_from = -1, double gap_to = -1) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d side = run.normalized().cross(up);
  const int steps = static_cast<int>(run.norm() / 0.01);
  for (int i = 0; i <= steps; ++i) {
    const double f = double(i) / steps;
    if (f * run.norm() > gap_from && f * run.norm() < gap_to) continue;
    for (double a = -radius; a <= radius + 1e-9; a += kCell_m)
      for (double b = -radius; b <= radius + 1e-9; b += kCell_m) {
        if (a * a + b * b > radius * radius + 1e-9) continue;
        tiles::Observation o;
        o.position_P = start + f * run + a * side + b * up;
        o.class_id = classId(cls);
        o.depth_m = static_cast<float>(depth_m - b);
        s.observations.push_back(o);
      }
  }
}

constexpr double kPipeRadius_m = 0.08;
constexpr double kTileSize_m = 25.6;  // tiles::testing::delftStore()'s

/// The first pipe's start 1.5 m west of a tile's edge, so that both pipes cross it.
Eigen::Vector3d originBesideATileEdge() {
  Eigen::Vector3d p = ProjectedCrs(31, true).toProjected({52.0116, 4.3571, 44.5});
  p.x() = (std::floor(p.x() / kTileSize_m) + 1.0) * kTileSize_m - 1.5;
  return p;
}

/// A cable 2 m long running due north with a 6 cm gap in its middle: still one cable.
void addCable(Scene& s) {
  addTube(s, s.origin_P + Eigen::Vector3d(-1.0, -2.5, 0.1), Eigen::Vector3d(0.0, 2.0, 0.0), 0.0,
          "cable", 0.5, 0.97, 1.03);
}

Scene knownScene() {
  Scene s;
  s.origin_P = originBesideATileEdge();
  addTube(s, s.origin_P, s.pipe_direction, kPipeRadius_m, "pipe", 0.6);
  // A second pipe 30 cm beside the first, axis to axis (14 cm between their surfaces).
  const Eigen::Vector3d across = s.pipe_direction.normalized().cross(Eigen::Vector3d::UnitZ());
  addTube(s, s.origin_P - 0.30 * across, s.pipe_direction, kPipeRadius_m, "pipe", 0.6);
  addCable(s);
  // A stone 1.5 m south-east.
  for (double x = -0.08; x <= 0.081; x += kCell_m)
    for (double y = -0.08; y <= 0.081; y += kCell_m)
      for (double z = -0.08; z <= 0.081; z += kCell_m) {
        if (x * x + y * y + z * z > 0.0065) continue;
        tiles::Observation o;
        o.position_P = s.origin_P + Eigen::Vector3d(1.5 + x, -1.0 + y, -0.3 + z);
        o.class_id = classId("stone");
        o.depth_m = static_cast<float>(0.9 - z);
        s.observations.push_back(o);
      }
  return s;
}

class VectorExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = gprmap::testing::freshTempFolder("vector_export");
    scene_ = knownScene();
    store_.emplace(tiles::TileStore::create(dir_ / "store", tiles::testing::delftStore()));
    store_->ingest("s1", "test/s1", scene_.observations);
  }
  fs::path dir_;
  Scene scene_;
  std::optional<tiles::TileStore> store_;
};

TEST_F(VectorExport, ObjectsComeOutAsDrawn) {
  const std::vector<MappedObject> objects = mappedObjects(*store_);
  ASSERT_EQ(objects.size(), 4u);  // the parallel pipes stay two; the cable's gap is bridged
  EXPECT_EQ(objects[0].class_id, classId("pipe"));
  EXPECT_EQ(objects[1].class_id, classId("pipe"));
  EXPECT_EQ(objects[2].class_id, classId("cable"));
  EXPECT_EQ(objects[3].class_id, classId("stone"));
  // Both pipes run the drawn direction and length, across the tile edge, their tops a radius
  // above the axis.
  for (int k = 0; k < 2; ++k) {
    const MappedObject& pipe = objects[static_cast<std::size_t>(k)];
    ASSERT_TRUE(pipe.line);
    ASSERT_GE(pipe.vertices_P.size(), 10u);
    EXPECT_NEAR(pipe.length_m, scene_.pipe_direction.norm(), 2 * kPositionTolerance_m);
    const Eigen::Vector3d run = pipe.vertices_P.back() - pipe.vertices_P.front();
    EXPECT_NEAR(std::atan2(run.y(), run.x()),
                std::atan2(scene_.pipe_direction.y(), scene_.pipe_direction.x()), 0.01);
    for (const Eigen::Vector3d& v : pipe.vertices_P)
      EXPECT_NEAR(v.z(), scene_.origin_P.z() + kPipeRadius_m, kPositionTolerance_m);
    EXPECT_NEAR(pipe.depth_min_m, 0.6 - kPipeRadius_m, kPositionTolerance_m);
    EXPECT_LT(pipe.vertices_P.front().x(), scene_.origin_P.x() + 1.5);  // west of the edge
    EXPECT_GT(pipe.vertices_P.back().x(), scene_.origin_P.x() + 1.5);   // and east of it
  }
  // The pipe on the drawn axis starts where it was drawn; the other 30 cm across.
  const Eigen::Vector3d across = scene_.pipe_direction.normalized().cross(Eigen::Vector3d::UnitZ());
  const double d0 = (objects[0].vertices_P.front() - scene_.origin_P).head<2>().norm();
  const double d1 = (objects[1].vertices_P.front() - scene_.origin_P).head<2>().norm();
  const MappedObject& on_axis = d0 < d1 ? objects[0] : objects[1];
  const MappedObject& beside = d0 < d1 ? objects[1] : objects[0];
  EXPECT_LT((on_axis.vertices_P.front() - scene_.origin_P).head<2>().norm(), kPositionTolerance_m);
  EXPECT_LT((beside.vertices_P.front() - (scene_.origin_P - 0.30 * across)).head<2>().norm(),
            kPositionTolerance_m);
  // The cable runs due north, from its southern end.
  const MappedObject& cable = objects[2];
  EXPECT_NEAR(cable.length_m, 2.0, 2 * kPositionTolerance_m);
  EXPECT_LT((cable.vertices_P.front() - (scene_.origin_P + Eigen::Vector3d(-1.0, -2.5, 0.1)))
                .head<2>()
                .norm(),
            kPositionTolerance_m);
  EXPECT_NEAR(cable.vertices_P.back().y() - cable.vertices_P.front().y(), 2.0,
              2 * kPositionTolerance_m);
  const MappedObject& stone = objects[3];
  ASSERT_FALSE(stone.line);
  EXPECT_LT((stone.vertices_P.front() - (scene_.origin_P + Eigen::Vector3d(1.5, -1.0, -0.3)))
                .head<2>()
                .norm(),
            kPositionTolerance_m);
  EXPECT_NEAR(stone.extent_along_m, 0.18, 2 * kCell_m);
  // The link distance decides both: at 4 cm the cable falls into two, at 16 cm the pipes merge.
  MappedObjectOptions tight;
  tight.link_distance_m = 0.04;
  EXPECT_EQ(mappedObjects(*store_, tight).size(), 5u);
  MappedObjectOptions loose;
  loose.link_distance_m = 0.16;
  EXPECT_EQ(mappedObjects(*store_, loose).size(), 3u);
}

TEST(VectorExportCoarseCells, NeighbouringCellsAreAlwaysOneObject) {
  // In a store of 10 cm cells the default 0.1 m is one cell: neighbours, diagonal ones too, are
  // linked whatever the distance says.
  const auto dir = gprmap::testing::freshTempFolder("vector_coarse");
  tiles::StoreOptions o = tiles::testing::delftStore();
  o.tiling.voxel_size_m = 0.1;
  Scene s;
  s.origin_P = originBesideATileEdge();
  addTube(s, s.origin_P, Eigen::Vector3d(1.5, 1.5, 0.0), 0.0, "cable", 0.5);  // diagonal cells
  addCable(s);
  tiles::TileStore store = tiles::TileStore::create(dir / "s", o);
  store.ingest("s1", "test/s1", s.observations);
  const std::vector<MappedObject> objects = mappedObjects(store);
  ASSERT_EQ(objects.size(), 2u);
  for (const MappedObject& m : objects) EXPECT_TRUE(m.line);
}

TEST_F(VectorExport, GeoJsonIsRfc7946InWgs84) {
  const fs::path file = dir_ / "objects.geojson";
  const VectorExportReport r = exportVector(*store_, file, VectorFormat::kGeoJson);
  EXPECT_EQ(r.lines, 3u);
  EXPECT_EQ(r.points, 1u);
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  ASSERT_EQ(doc.at("features").size(), 4u);
  const Geodetic start = ProjectedCrs(31, true).toGeodetic(scene_.origin_P);
  bool found_start = false;
  for (const auto& f : doc.at("features")) {
    const auto& g = f.at("geometry");
    const std::string cls = f.at("properties").at("class");
    EXPECT_EQ(g.at("type"), cls == "stone" ? "Point" : "LineString") << cls;
    if (cls != "pipe") continue;
    const auto& first = g.at("coordinates").at(0);  // [lon, lat, height]
    ASSERT_EQ(first.size(), 3u);
    found_start |= std::abs(first.at(0).get<double>() - start.longitude_deg) <
                       kPositionTolerance_m * kLongitudeDegreesPerMetre &&
                   std::abs(first.at(1).get<double>() - start.latitude_deg) <
                       kPositionTolerance_m * kLatitudeDegreesPerMetre;
    EXPECT_NEAR(first.at(2).get<double>(), start.height_m + kPipeRadius_m, kPositionTolerance_m);
    EXPECT_GT(f.at("properties").at("length_m").get<double>(), 2.9);
  }
  EXPECT_TRUE(found_start);
}

// Fiji lies across the antimeridian. A cable laid due east over it, in a store in zone 60, is one
// line in the store's CRS and two parts in the GeoJSON (RFC 7946 3.1.9): one ending at 180, one
// beginning at -180, at the same latitude and height there. Every vertex keeps the cable's
// height (GDAL 3.6, left to cut the line itself, gave the cut vertices their latitude as height).
TEST(VectorExportAntimeridian, ALineOverItIsCutThereAndKeepsItsHeights) {
  const auto dir = gprmap::testing::freshTempFolder("vector_antimeridian");
  tiles::StoreOptions o;
  o.crs = ProjectedCrs(60, false);
  constexpr double kHeight_m = 10.0, kLatitude_deg = -16.8;
  const Eigen::Vector3d west = o.crs.toProjected({kLatitude_deg, 179.99998, kHeight_m});
  const Eigen::Vector3d east = o.crs.toProjected({kLatitude_deg, -179.99998, kHeight_m});
  Scene s;
  addTube(s, west, east - west, 0.0, "cable", 0.5);
  tiles::TileStore store = tiles::TileStore::create(dir / "s", o);
  store.ingest("fiji", "test/fiji", s.observations);
  ASSERT_EQ(mappedObjects(store).size(), 1u);
  ASSERT_TRUE(mappedObjects(store).front().line);

  const fs::path file = dir / "objects.geojson";
  exportVector(store, file, VectorFormat::kGeoJson);
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc.at("features").size(), 1u);
  const auto& g = doc.at("features").at(0).at("geometry");
  ASSERT_EQ(g.at("type"), "MultiLineString");
  const auto& parts = g.at("coordinates");
  ASSERT_EQ(parts.size(), 2u);
  const auto& west_end = parts.at(0).back();
  const auto& east_start = parts.at(1).front();
  EXPECT_EQ(west_end.at(0).get<double>(), 180.0);
  EXPECT_EQ(east_start.at(0).get<double>(), -180.0);
  EXPECT_NEAR(west_end.at(1).get<double>(), east_start.at(1).get<double>(), 1e-12);
  EXPECT_NEAR(west_end.at(2).get<double>(), east_start.at(2).get<double>(), 1e-9);
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (const auto& v : parts.at(k)) {
      const double lon = v.at(0).get<double>();
      EXPECT_TRUE(k == 0 ? lon > 179.9999 : lon < -179.9999) << lon;
      EXPECT_NEAR(v.at(1).get<double>(), kLatitude_deg, kPositionTolerance_m * 1e-5);
      EXPECT_NEAR(v.at(2).get<double>(), kHeight_m, kPositionTolerance_m) << "part " << k;
    }

  // The GeoPackage, in zone 60's metres, has no antimeridian: one line.
  const fs::path gpkg = dir / "objects.gpkg";
  exportVector(store, gpkg, VectorFormat::kGeoPackage);
  GDALAllRegister();
  GDALDatasetH ds =
      GDALOpenEx(gpkg.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRLayerH lines = GDALDatasetGetLayerByName(ds, "utility_lines");
  ASSERT_NE(lines, nullptr);
  OGR_L_ResetReading(lines);
  OGRFeatureH f = OGR_L_GetNextFeature(lines);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(wkbFlatten(OGR_G_GetGeometryType(OGR_F_GetGeometryRef(f))), wkbLineString);
  OGR_F_Destroy(f);
  GDALClose(ds);
}

TEST_F(VectorExport, GeoPackageReadsBackThroughGdalInTheStoresCrs) {
  const fs::path file = dir_ / "objects.gpkg";
  exportVector(*store_, file, VectorFormat::kGeoPackage);
  GDALAllRegister();
  GDALDatasetH ds =
      GDALOpenEx(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRLayerH lines = GDALDatasetGetLayerByName(ds, "utility_lines");
  OGRLayerH points = GDALDatasetGetLayerByName(ds, "objects");
  ASSERT_NE(lines, nullptr);
  ASSERT_NE(points, nullptr);
  EXPECT_EQ(OGR_L_GetFeatureCount(lines, TRUE), 3);
  EXPECT_EQ(OGR_L_GetFeatureCount(points, TRUE), 1);
  const char* code = OSRGetAuthorityCode(OGR_L_GetSpatialRef(lines), nullptr);
  ASSERT_NE(code, nullptr);
  EXPECT_STREQ(code, "32631");
  OGR_L_ResetReading(points);
  OGRFeatureH stone = OGR_L_GetNextFeature(points);
  ASSERT_NE(stone, nullptr);
  EXPECT_STREQ(OGR_F_GetFieldAsString(stone, OGR_F_GetFieldIndex(stone, "class")), "stone");
  OGRGeometryH g = OGR_F_GetGeometryRef(stone);
  EXPECT_NEAR(OGR_G_GetX(g, 0), scene_.origin_P.x() + 1.5, kPositionTolerance_m);
  EXPECT_NEAR(OGR_G_GetY(g, 0), scene_.origin_P.y() - 1.0, kPositionTolerance_m);
  OGR_F_Destroy(stone);
  // The pipe on the drawn axis starts at its start, at its top's height.
  bool found_start = false;
  OGR_L_ResetReading(lines);
  while (OGRFeatureH f = OGR_L_GetNextFeature(lines)) {
    OGRGeometryH line = OGR_F_GetGeometryRef(f);
    const Eigen::Vector3d first(OGR_G_GetX(line, 0), OGR_G_GetY(line, 0), OGR_G_GetZ(line, 0));
    if ((first - scene_.origin_P).head<2>().norm() < kPositionTolerance_m) {
      found_start = true;
      EXPECT_NEAR(first.z(), scene_.origin_P.z() + kPipeRadius_m, kPositionTolerance_m);
      EXPECT_STREQ(OGR_F_GetFieldAsString(f, OGR_F_GetFieldIndex(f, "class")), "pipe");
      EXPECT_GE(OGR_G_GetPointCount(line), 10);
    }
    OGR_F_Destroy(f);
  }
  EXPECT_TRUE(found_start);
  GDALClose(ds);
}

TEST_F(VectorExport, BadNamesAndFoldersAreClearErrorsAndWriteNothing) {
  EXPECT_THROW(exportVector(*store_, dir_ / "objects.gpkg.txt", VectorFormat::kGeoPackage),
               ConfigError);
  EXPECT_THROW(exportVector(*store_, dir_ / "objects.shp", VectorFormat::kGeoJson), ConfigError);
  EXPECT_THROW(exportVector(*store_, dir_ / "missing" / "objects.gpkg", VectorFormat::kGeoPackage),
               IoError);
  EXPECT_THROW(vectorFormatFromName("shapefile"), ConfigError);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 0u);
}

}  // namespace
}  // namespace gprmap::exporting
