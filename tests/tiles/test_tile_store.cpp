// The tile store against known answers: GeographicLib's own projection for where an object must
// land, exact equality for re-ingest and merge, a SIGKILLed writer, corrupted files.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <GeographicLib/UTMUPS.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "../support/temp_folder.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/json_schema.h"
#include "store_fixtures.h"

namespace gprmap::tiles {
namespace {

using testing::allCells;
using testing::delftStore;
using testing::expectSameCells;
using testing::pipeAndStone;
namespace fs = std::filesystem;

std::size_t regularFiles(const fs::path& dir) {
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  return files;
}

/// Makes every file in `dir` look 11 minutes old (past a superseded version's grace period).
void ageFiles(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    fs::last_write_time(e.path(), fs::file_time_type::clock::now() - std::chrono::minutes(11));
}

TEST(TileStore, ObjectLandsInTheTileAndCellGeographicLibPredicts) {
  const auto dir = gprmap::testing::freshTempFolder("geo");
  TileStore store = TileStore::create(dir / "store", delftStore());
  // A valve 0.6 m below the ground at a surveyed WGS84 position.
  const double lat = 52.01163, lon = 4.35712, h = 44.4;
  Observation o;
  o.position_P = store.options().crs.toProjected({lat, lon, h});
  o.class_id = classId("pipe");
  store.ingest("survey-a", "test", {o});
  // Independently: GeographicLib's UTM in zone 31 and the tiling arithmetic by hand.
  int zone = 0;
  bool north = false;
  double e = 0, n = 0;
  GeographicLib::UTMUPS::Forward(lat, lon, zone, north, e, n);
  ASSERT_EQ(zone, 31);
  const TileKey key{static_cast<int>(std::floor(e / 25.6)), static_cast<int>(std::floor(n / 25.6))};
  const CellIndex cell{static_cast<int>(std::floor((e - key.x * 25.6) / 0.02)),
                       static_cast<int>(std::floor((n - key.y * 25.6) / 0.02)),
                       static_cast<int>(std::floor(h / 0.02))};
  const auto found = store.cellsInRadius(Geodetic{lat, lon, h}, 0.05);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].tile, key);
  EXPECT_EQ(found[0].index, cell);
  EXPECT_EQ(found[0].class_id, classId("pipe"));
  // The manifest: valid against its schema, the CRS, and tile bounds that hold the object.
  const auto doc =
      readValidatedJson((dir / "store" / "tileset.json").string(), "tileset.schema.json");
  EXPECT_EQ(doc.at("crs"), "EPSG:32631");
  ASSERT_EQ(doc.at("tiles").size(), 1u);
  const auto& t = doc.at("tiles").at(0);
  EXPECT_EQ(t.at("key"), nlohmann::json({key.x, key.y}));
  EXPECT_LE(t.at("bounds_m").at("min").at(0).get<double>(), e);
  EXPECT_GT(t.at("bounds_m").at("max").at(0).get<double>(), e);
  EXPECT_LE(t.at("bounds_m").at("min").at(1).get<double>(), n);
  EXPECT_GT(t.at("bounds_m").at("max").at(1).get<double>(), n);
  const auto& g = t.at("bounds_wgs84_deg");
  EXPECT_LT(g.at("west").get<double>(), lon);
  EXPECT_GT(g.at("east").get<double>(), lon);
  EXPECT_LT(g.at("south").get<double>(), lat);
  EXPECT_GT(g.at("north").get<double>(), lat);
  EXPECT_NEAR(g.at("east").get<double>() - g.at("west").get<double>(), 25.6 / 68560.0, 2e-5);
}

TEST(TileStore, ReingestReplacesAndMergeEqualsIngestingBoth) {
  const auto dir = gprmap::testing::freshTempFolder("merge");
  TileStore a = TileStore::create(dir / "a", delftStore());
  a.ingest("s1", "test/s1", pipeAndStone(0.0));
  const auto once = allCells(a);
  ASSERT_GT(once.size(), 1000u);
  EXPECT_EQ(a.tiles().size(), 3u);  // the 30 m run crosses two tile borders
  const IngestReport again = a.ingest("s1", "test/s1", pipeAndStone(0.0));
  EXPECT_TRUE(again.replaced);
  expectSameCells(allCells(a), once);
  EXPECT_EQ(a.surveys().size(), 1u);

  TileStore b = TileStore::create(dir / "b", delftStore());
  b.ingest("s2", "test/s2", pipeAndStone(0.01));  // one cell east: overlapping cells on the border
  TileStore both = TileStore::create(dir / "both", delftStore());
  both.ingest("s1", "test/s1", pipeAndStone(0.0));
  both.ingest("s2", "test/s2", pipeAndStone(0.01));
  a.merge(b);
  expectSameCells(allCells(a), allCells(both));
  EXPECT_EQ(a.surveys().size(), 2u);
  // Merging again changes nothing; reopening reads the same cells from disk.
  a.merge(b);
  expectSameCells(allCells(TileStore::open(dir / "a")), allCells(both));
  // Evidence accumulates where surveys agree: cells seen by both are more certain.
  const auto fused = allCells(both);
  const auto single = allCells(b);
  EXPECT_GT(std::max_element(fused.begin(), fused.end(),
                             [](const Cell& x, const Cell& y) { return x.log_odds < y.log_odds; })
                ->log_odds,
            single.front().log_odds);
  // Removing a survey leaves the other's contribution.
  ASSERT_TRUE(both.removeSurvey("s1"));
  expectSameCells(allCells(both), single);
  EXPECT_FALSE(both.removeSurvey("s1"));
}

TEST(Tiling, ATilesEdgeBelongsToOneTileAndCell) {
  const TilingScheme t = delftStore().tiling;
  const std::int32_t n = t.cellsPerSide();
  for (std::int32_t k = 23160; k < 23260; ++k) {  // eastings around Delft's
    const double edge = t.origin({k, 225100}).x();
    for (double x : {std::nextafter(edge, 0.0), edge, std::nextafter(edge, 1e9), edge - 1e-10}) {
      const Eigen::Vector3d p(x, 5763197.8, 44.0);
      const TileKey key = t.tileOf(p);
      const CellIndex c = t.cellOf(key, p);
      ASSERT_GE(c.i, 0) << x;
      ASSERT_LT(c.i, n) << x;
      // The same point's tile and cell name the same place: the edge's own cell or the one before.
      EXPECT_NEAR(t.cellCentre(key, c).x(), edge + (c.i == 0 ? 0.5 : -0.5) * t.voxel_size_m, 1e-6);
    }
    EXPECT_EQ(t.tileOf(t.origin({k, 225100})).x, k);  // a tile's origin lies in that tile
  }
  TilingScheme tiny = t;
  tiny.tile_size_m = tiny.voxel_size_m = 0.002;  // keys would overflow over UTM's northings
  EXPECT_THROW(tiny.validate(), ConfigError);
}

TEST(TileStore, AWgs84BoxAcrossTheCentralMeridianFindsWhatItHolds) {
  const auto dir = gprmap::testing::freshTempFolder("cm_box");
  TileStore s = TileStore::create(dir / "s", delftStore());  // zone 31: central meridian 3 E
  // Two pipe cells 2 m inside the box's south edge (51.99 N), on and beside the central meridian,
  // where the parallel bulges south of the line between the box's corners.
  std::vector<Observation> obs;
  for (double lon : {3.0, 2.97}) {
    Observation o;
    o.position_P = s.options().crs.toProjected({51.99 + 2.0 / 111250.0, lon, 44.0});
    o.class_id = classId("pipe");
    obs.push_back(o);
  }
  s.ingest("s", "test/s", obs);
  for (double half_width_deg : {0.001, 0.1, 1.0})
    EXPECT_EQ(s.cellsInBox(Geodetic{51.99, 3.0 - half_width_deg, 0.0},
                           Geodetic{52.0, 3.0 + half_width_deg, 100.0})
                  .size(),
              half_width_deg < 0.01 ? 1u : 2u)
        << half_width_deg;
}

// A store in UTM zone 60 S (central meridian 177 E) holding a cell on each side of the
// antimeridian: a box across it, its east corner written 180.001 or -179.999, is the narrow box
// it means (before, the first found one side only and the second asked for a band round the
// globe and failed).
TEST(TileStore, AWgs84BoxAcrossTheAntimeridianFindsBothSides) {
  const auto dir = gprmap::testing::freshTempFolder("antimeridian_box");
  StoreOptions options;
  options.crs = ProjectedCrs(60, false);
  TileStore s = TileStore::create(dir / "s", options);
  std::vector<Observation> obs;
  for (double lon : {179.9995, -179.9995}) {
    Observation o;
    o.position_P = s.options().crs.toProjected({-17.0, lon, 44.0});
    o.class_id = classId("pipe");
    obs.push_back(o);
  }
  s.ingest("s", "test/s", obs);
  ASSERT_EQ(allCells(s).size(), 2u);
  for (double east : {180.001, -179.999})
    EXPECT_EQ(s.cellsInBox(Geodetic{-17.001, 179.999, 0.0}, Geodetic{-16.999, east, 100.0}).size(),
              2u)
        << east;
  const std::vector<Cell> west =
      s.cellsInBox(Geodetic{-17.001, 179.999, 0.0}, Geodetic{-16.999, 179.9999, 100.0});
  ASSERT_EQ(west.size(), 1u);
  EXPECT_GT(s.options().crs.toGeodetic(west[0].centre_P).longitude_deg, 179.999);
  EXPECT_EQ(
      s.cellsInBox(Geodetic{-17.001, -179.9999, 0.0}, Geodetic{-16.999, -179.999, 100.0}).size(),
      1u);
}

TEST(TileStore, ASurveyIdFromAnotherSourceIsRefusedNotReplaced) {
  const auto dir = gprmap::testing::freshTempFolder("same_id");
  TileStore a = TileStore::create(dir / "a", delftStore());
  a.ingest("survey", "/data/2024/survey", pipeAndStone(0.0));
  const auto before = allCells(a);
  // Another folder of the same name: another survey, refused before anything is written.
  EXPECT_THROW(a.ingest("survey", "/data/2025/survey", pipeAndStone(0.5)), ConfigError);
  expectSameCells(allCells(a), before);
  TileStore b = TileStore::create(dir / "b", delftStore());
  b.ingest("survey", "/data/2025/survey", pipeAndStone(0.5));
  EXPECT_THROW(a.merge(b), ConfigError);
  expectSameCells(allCells(TileStore::open(dir / "a")), before);
  EXPECT_EQ(a.surveys().at(0).source, "/data/2024/survey");
  // The same folder again replaces its earlier ingest; another one only when asked to.
  EXPECT_TRUE(a.ingest("survey", "/data/2024/survey", pipeAndStone(0.0)).replaced);
  EXPECT_TRUE(a.ingest("survey", "/data/2025/survey", pipeAndStone(0.5), nullptr, nullptr,
                       /*replace_other_source=*/true)
                  .replaced);
  expectSameCells(allCells(a), allCells(b));
  // Stores whose fusion settings differ clamped their evidence differently: not merged.
  StoreOptions other = delftStore();
  other.fusion.max_log_odds = 10.0;
  TileStore c = TileStore::create(dir / "c", other);
  c.ingest("s3", "/data/s3", pipeAndStone(1.0));
  EXPECT_THROW(a.merge(c), ConfigError);
}

// Without fingerprints (older stores), one folder under a second id is fused again (its path may
// hold new data: a card's mount), with a warning naming the other survey: the same data would
// count its evidence twice.
TEST(TileStore, ASourceUnderASecondIdIsFusedWithAWarning) {
  const auto dir = gprmap::testing::freshTempFolder("same_source");
  TileStore a = TileStore::create(dir / "a", delftStore());
  a.ingest("survey", "/data/incoming", pipeAndStone(0.0));
  ::testing::internal::CaptureStderr();
  a.ingest("next_day", "/data/incoming", pipeAndStone(0.5));
  const std::string warned = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warned.find("/data/incoming is also in the store as survey 'survey'"),
            std::string::npos)
      << warned;
  EXPECT_EQ(a.surveys().size(), 2u);
  TileStore b = TileStore::create(dir / "b", delftStore());
  b.ingest("third", "/data/incoming", pipeAndStone(1.0));
  ::testing::internal::CaptureStderr();
  a.merge(b);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("as survey 'next_day'"),
            std::string::npos);
  EXPECT_EQ(a.surveys().size(), 3u);
}

// With fingerprints of the data, the store tells: the same data under another id and path (a
// copied card) is warned about, merged too; new data at a path another survey used is not; the
// same id with the same data at another path is the survey moved, not another one; the same id
// and path with other data is another survey.
TEST(TileStore, FingerprintsTellTheSameDataFromNewDataAtAPath) {
  const auto dir = gprmap::testing::freshTempFolder("fingerprints");
  TileStore a = TileStore::create(dir / "a", delftStore());
  a.ingest("monday", {"/mnt/card", "crc32:0badf00d/1000"}, pipeAndStone(0.0));
  ::testing::internal::CaptureStderr();
  a.ingest("tuesday", {"/mnt/card", "crc32:12345678/1000"}, pipeAndStone(0.5));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "new data at a used path";
  ::testing::internal::CaptureStderr();
  a.ingest("copy", {"/home/me/card_copy", "crc32:0badf00d/1000"}, pipeAndStone(0.0));
  std::string warned = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warned.find("/home/me/card_copy holds the same data as survey 'monday' (from "
                        "/mnt/card): its evidence now counts twice"),
            std::string::npos)
      << warned;
  // The survey moved: its id with its data at another path replaces it, no error.
  EXPECT_NO_THROW(a.requireSameSource("monday", {"/archive/monday", "crc32:0badf00d/1000"}));
  EXPECT_THROW(a.requireSameSource("monday", {"/archive/monday", "crc32:00000000/1000"}),
               ConfigError);
  // Its folder refilled with other data under its id: another survey, refused unless asked.
  try {
    a.ingest("monday", {"/mnt/card", "crc32:00000000/1000"}, pipeAndStone(1.0));
    ADD_FAILURE() << "other data in monday's folder replaced monday";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/mnt/card holds other data than when it was ingested as "
                                         "survey 'monday'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(a.requireSameSource("monday", {"/mnt/card", "crc32:00000000/1000"}, true));
  EXPECT_NO_THROW(a.requireSameSource("monday", {"/mnt/card", ""}))  // not known: the path decides
      << "a caller without a fingerprint";
  // The fingerprint is kept in the manifest and travels with a merge.
  const TileStore reopened = TileStore::open(dir / "a");
  std::map<std::string, std::string> fingerprints;
  for (const SurveyInfo& s : reopened.surveys()) fingerprints[s.id] = s.fingerprint;
  EXPECT_EQ(fingerprints.at("tuesday"), "crc32:12345678/1000");
  TileStore b = TileStore::create(dir / "b", delftStore());
  b.ingest("wednesday", {"/elsewhere", "crc32:12345678/1000"}, pipeAndStone(1.0));
  TileStore c = TileStore::create(dir / "c", delftStore());
  ::testing::internal::CaptureStderr();
  c.merge(a);
  c.merge(b);
  warned = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warned.find("/elsewhere holds the same data as survey 'tuesday'"), std::string::npos)
      << warned;
  for (const SurveyInfo& s : c.surveys())
    if (s.id == "wednesday") EXPECT_EQ(s.fingerprint, "crc32:12345678/1000");
}

// Ctrl-C during a write with no Progress to poll (gprmap run's commit, merge) stops it before the
// manifest: the store keeps its revision. This test's own process (gtest_discover_tests).
TEST(TileStore, AnInterruptedCommitLeavesTheStoreAsItWas) {
  const auto dir = gprmap::testing::freshTempFolder("interrupted_commit");
  TileStore a = TileStore::create(dir / "a", delftStore());
  a.ingest("s1", "test/s1", pipeAndStone(0.0));
  TileStore b = TileStore::create(dir / "b", delftStore());
  b.ingest("s2", "test/s2", pipeAndStone(0.5));
  const auto before = allCells(a);
  const std::int64_t revision = a.revision();
  requestInterrupt(2);
  EXPECT_THROW(a.ingest("s3", "test/s3", pipeAndStone(1.0)), CancelledError);
  EXPECT_THROW(a.merge(b), CancelledError);
  const TileStore reopened = TileStore::open(dir / "a");
  EXPECT_EQ(reopened.revision(), revision);
  expectSameCells(allCells(reopened), before);
}

TEST(TileStore, QueriesByBoxRadiusAndClass) {
  const auto dir = gprmap::testing::freshTempFolder("query");
  TileStore s = TileStore::create(dir / "s", delftStore());
  const auto obs = pipeAndStone();
  s.ingest("s1", "test/s1", obs);
  const Eigen::Vector3d stone = obs.back().position_P;
  const auto near = s.cellsInRadius(stone, 0.05);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].class_id, classId("stone"));
  EXPECT_FLOAT_EQ(near[0].depth_m, 0.7f);
  EXPECT_EQ(s.cellsOfClass(classId("stone")).size(), 1u);
  // 30 m in 1 cm steps fills 1500 or 1501 cells of 2 cm, as the start falls in its cell.
  EXPECT_NEAR(static_cast<double>(s.cellsOfClass(classId("pipe")).size()), 1500.0, 1.0);
  const Eigen::Vector3d p0 = obs.front().position_P;
  const auto box =
      s.cellsInBox(p0 - Eigen::Vector3d(0.5, 0.001, 0.5), p0 + Eigen::Vector3d(0.5, 0.999, 0.5));
  EXPECT_EQ(box.size(), 50u);
  EXPECT_TRUE(s.cellsInRadius(p0 + Eigen::Vector3d(100, 0, 0), 1.0).empty());
  // The same first metre of pipe as a WGS84 box (its corners from the CRS).
  const Geodetic g0 = s.options().crs.toGeodetic(p0 - Eigen::Vector3d(0.5, 0.001, 0.5));
  const Geodetic g1 = s.options().crs.toGeodetic(p0 + Eigen::Vector3d(0.5, 0.999, 0.5));
  EXPECT_NEAR(static_cast<double>(s.cellsInBox(g0, g1).size()), 50.0, 1.0);
  EXPECT_EQ(s.tilesNear(p0, 1.0).size(), 1u);
}

TEST(TileStore, DescriptorsNearAPosition) {
  const auto dir = gprmap::testing::freshTempFolder("desc");
  TileStore s = TileStore::create(dir / "s", delftStore());
  const auto obs = pipeAndStone();
  s.ingest("s1", "test/s1", obs);
  std::vector<DescriptorRecord> records;
  for (int i = 0; i < 40; ++i) {
    DescriptorRecord r;
    r.position_P = obs.front().position_P + Eigen::Vector3d(0, 1.0 * i, 0);
    r.line = 2;
    r.trace = i;
    r.vector = {float(i), 1.0f, -2.5f};
    records.push_back(r);
  }
  s.putDescriptors("s1", records, "test-vector/1");
  const auto near = TileStore::open(dir / "s").descriptorsNear(obs.front().position_P, 0.5);
  ASSERT_FALSE(near.empty());
  bool found_first = false;
  for (const auto& r : near) {
    EXPECT_EQ(r.survey, "s1");
    if (r.trace == 0) {
      found_first = true;
      EXPECT_NEAR((r.position_P - obs.front().position_P).norm(), 0.0, 1e-3);  // float32 offsets
      EXPECT_EQ(r.vector, std::vector<float>({0.0f, 1.0f, -2.5f}));
    }
  }
  EXPECT_TRUE(found_first);
  EXPECT_EQ(near.front().kind, "test-vector/1");
  EXPECT_THROW(s.putDescriptors("unknown", records, "test-vector/1"), ConfigError);
  // Re-ingesting with descriptors replaces cells and records in one commit.
  const auto revision = s.revision();
  SurveyDescriptors fewer{{records.front()}, "test-vector/2"};
  s.ingest("s1", "test/s1", obs, nullptr, &fewer);
  EXPECT_EQ(s.revision(), revision + 1);
  const auto again = s.descriptorsNear(obs.front().position_P, 100.0);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].kind, "test-vector/2");
  s.removeSurvey("s1");
  EXPECT_TRUE(s.descriptorsNear(obs.front().position_P, 0.5).empty());
}

TEST(TileStore, SurveysWithDescriptorsOfDifferentLengthsShareATile) {
  // Descriptor file version 2 keeps one length per survey (version 1, one per file, still reads:
  // the golden store's test).
  const auto dir = gprmap::testing::freshTempFolder("desc_lengths");
  TileStore s = TileStore::create(dir / "s", delftStore());
  const auto obs = pipeAndStone();
  s.ingest("ncc", "test/ncc", {});
  s.ingest("learned", "test/learned", {});
  std::vector<DescriptorRecord> short_records, long_records;
  for (int i = 0; i < 5; ++i) {
    DescriptorRecord r;
    r.position_P = obs.front().position_P + Eigen::Vector3d(0.05 * i, 0, 0);
    r.trace = i;
    r.vector = std::vector<float>(3, float(i));
    short_records.push_back(r);
    r.vector = std::vector<float>(7, -float(i));
    long_records.push_back(r);
  }
  s.putDescriptors("ncc", short_records, "test-vector/3");
  s.putDescriptors("learned", long_records, "test-vector/7");
  const auto near = TileStore::open(dir / "s").descriptorsNear(obs.front().position_P, 1.0);
  ASSERT_EQ(near.size(), 10u);
  for (const auto& r : near) {
    const bool learned = r.survey == "learned";
    EXPECT_EQ(r.kind, learned ? "test-vector/7" : "test-vector/3");
    EXPECT_EQ(r.vector, std::vector<float>(learned ? 7 : 3, (learned ? -1.0f : 1.0f) * r.trace));
  }
  // Within one survey the lengths must agree.
  long_records[2].vector.resize(4);
  EXPECT_THROW(s.putDescriptors("learned", long_records, "test-vector/7"), ConfigError);
  EXPECT_EQ(TileStore::open(dir / "s").descriptorsNear(obs.front().position_P, 1.0).size(), 10u);
}

TEST(TileStore, KilledWriterLeavesThePreviousStore) {
  const auto dir = gprmap::testing::freshTempFolder("kill");
  {
    TileStore s = TileStore::create(dir / "s", delftStore());
    s.ingest("s1", "test/s1", pipeAndStone(0.0));
  }
  const auto before = allCells(TileStore::open(dir / "s"));
  const auto revision = TileStore::open(dir / "s").revision();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The writer dies by SIGKILL after its first new tile file, before the manifest.
    TileStore s = TileStore::open(dir / "s");
    Progress progress("tiles", 2, [](std::size_t done, std::size_t) {
      if (done == 1) ::raise(SIGKILL);
    });
    s.ingest("s1", "test/s1", pipeAndStone(0.5), &progress);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  // A leftover tile file is there, but the store reads as before.
  EXPECT_EQ(regularFiles(dir / "s" / "tiles"), 4u);  // three tiles and one new file
  TileStore s = TileStore::open(dir / "s");
  EXPECT_EQ(s.revision(), revision);
  expectSameCells(allCells(s), before);
  // A writer clears leftovers (the lock died with the killed process) once they are older than
  // a superseded version's grace period: a fresh one could be a version a reader still reads.
  s.ingest("s2", "test/s2", {});
  EXPECT_EQ(regularFiles(dir / "s" / "tiles"), 4u);
  ageFiles(dir / "s" / "tiles");
  s.ingest("s3", "test/s3", {});
  EXPECT_EQ(regularFiles(dir / "s" / "tiles"), 3u);
}

TEST(TileStore, AReaderReadsOnWhileAWriterCommits) {
  const auto dir = gprmap::testing::freshTempFolder("reader");
  TileStore::create(dir / "s", delftStore()).ingest("s1", "test/s1", pipeAndStone(0.0));
  const TileStore reader = TileStore::open(dir / "s");
  const auto before = allCells(TileStore::open(dir / "s"));
  // Another process rewrites every tile (a second survey over the same cells).
  TileStore::open(dir / "s").ingest("s2", "test/s2", pipeAndStone(0.0));
  expectSameCells(allCells(reader), before);  // the versions it opened are still there
  // Once the grace period has passed, the next write removes them; a reader that stayed open
  // that long is told to open the store again.
  const TileStore late = TileStore::open(dir / "s");
  TileStore::open(dir / "s").ingest("s3", "test/s3", pipeAndStone(0.0));  // supersedes late's files
  ageFiles(dir / "s" / "tiles");
  TileStore::open(dir / "s").ingest("s4", "test/s4", {});  // removes them
  try {
    allCells(late);
    FAIL() << "a removed version was read";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("rewritten since it was opened"), std::string::npos)
        << e.what();
  }
}

TEST(TileStore, SecondWriterIsRefused) {
  const auto dir = gprmap::testing::freshTempFolder("lock");
  TileStore s = TileStore::create(dir / "s", delftStore());
  const int fd = ::open((dir / "s" / ".lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // another writer
  EXPECT_THROW(s.ingest("s1", "test/s1", pipeAndStone()), StoreLockedError);
  ::close(fd);
  EXPECT_NO_THROW(s.ingest("s1", "test/s1", pipeAndStone()));
}

TEST(TileStore, CorruptedFilesAreClearErrors) {
  const auto dir = gprmap::testing::freshTempFolder("corrupt");
  {
    TileStore s = TileStore::create(dir / "s", delftStore());
    s.ingest("s1", "test/s1", pipeAndStone());
  }
  TileStore s = TileStore::open(dir / "s");
  const fs::path tile = s.tilePath(s.tiles().front().key);
  {
    std::fstream f(tile, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  try {
    TileStore::open(dir / "s").cellsOfTile(s.tiles().front().key);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(tile.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupted"), std::string::npos) << e.what();
  }
  // An ingest touching the corrupted tile fails and leaves the manifest as it was.
  std::ifstream m0(dir / "s" / "tileset.json");
  const std::string manifest((std::istreambuf_iterator<char>(m0)), {});
  EXPECT_THROW(TileStore::open(dir / "s").ingest("s1", "test/s1", pipeAndStone()), FormatError);
  std::ifstream m1(dir / "s" / "tileset.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(m1)), {}), manifest);
  // A malformed or invalid manifest.
  std::ofstream(dir / "s" / "tileset.json") << "{\"format\": \"gprmap tile store\",";
  EXPECT_THROW(TileStore::open(dir / "s"), FormatError);
  std::ofstream(dir / "s" / "tileset.json") << "{\"format\": \"something else\"}";
  EXPECT_THROW(TileStore::open(dir / "s"), FormatError);
  EXPECT_THROW(TileStore::open(dir / "nowhere"), IoError);
}

TEST(TileStore, OptionsAreChecked) {
  const auto dir = gprmap::testing::freshTempFolder("options");
  StoreOptions o = delftStore();
  o.tiling.voxel_size_m = 0.03;  // 25.6 m is not a whole number of 3 cm cells
  EXPECT_THROW(TileStore::create(dir / "s", o), ConfigError);
  TileStore::create(dir / "s", delftStore());
  EXPECT_THROW(TileStore::create(dir / "s", delftStore()), ConfigError);
  StoreOptions other = delftStore();
  other.crs = ProjectedCrs(32, true);
  EXPECT_THROW(TileStore::openOrCreate(dir / "s", other), ConfigError);
  TileStore b = TileStore::create(dir / "b", other);
  EXPECT_THROW(TileStore::open(dir / "s").merge(b), ConfigError);
}

}  // namespace
}  // namespace gprmap::tiles
