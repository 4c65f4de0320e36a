// verifyStore (gprmap verify): an intact store reads without a problem and its counts are the
// manifest's; each damaged file is one problem naming it, the rest still read; files the
// manifest does not name are counted, not reported.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "../support/temp_folder.h"
#include "gprmap/core/file_checksum.h"
#include "gprmap/tiles/store_verify.h"
#include "store_fixtures.h"

namespace gprmap::tiles {
namespace {

using testing::allCells;
using testing::delftStore;
using testing::pipeAndStone;
namespace fs = std::filesystem;

/// Two surveys whose pipe crosses a tile border, and descriptor records along the first.
TileStore twoSurveyStore(const fs::path& folder) {
  TileStore s = TileStore::create(folder, delftStore());
  s.ingest("s1", "test/s1", pipeAndStone(0.0));
  s.ingest("s2", "test/s2", pipeAndStone(0.5));
  std::vector<DescriptorRecord> records;
  const std::vector<Observation> obs = pipeAndStone(0.0);
  for (std::size_t i = 0; i < obs.size(); i += 100) {
    DescriptorRecord r;
    r.position_P = obs[i].position_P;
    r.survey = "s1";
    r.trace = static_cast<std::int32_t>(i);
    r.vector = {1.0f, float(i)};
    records.push_back(r);
  }
  s.putDescriptors("s1", records, "test-vector/1");
  return s;
}

std::size_t descriptorsInManifest(const TileStore& s) {
  std::size_t n = 0;
  for (const TileInfo& t : s.tiles()) n += t.descriptors;
  return n;
}

TEST(VerifyStore, AnIntactStoreReadsWithoutAProblem) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  twoSurveyStore(dir);
  const TileStore store = TileStore::open(dir);
  ASSERT_GE(store.tiles().size(), 2u);  // the pipe crosses a tile border
  const StoreVerification v = verifyStore(store);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front().problem);
  EXPECT_EQ(v.tiles, store.tiles().size());
  EXPECT_EQ(v.cells, allCells(store).size());
  EXPECT_EQ(v.descriptors, 31u);  // every 100th of 3001 observations (the pipe and the stone)
  EXPECT_EQ(v.descriptors, descriptorsInManifest(store));
}

TEST(VerifyStore, EachDamagedFileIsOneProblemNamingIt) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  twoSurveyStore(dir);
  const std::vector<TileInfo> tiles = TileStore::open(dir).tiles();
  const auto with_descriptors = std::find_if(
      tiles.begin(), tiles.end(), [](const TileInfo& t) { return !t.descriptor_file.empty(); });
  ASSERT_NE(with_descriptors, tiles.end());
  const TileInfo& flipped = tiles.front();
  {  // one byte of one tile file changed
    std::fstream f(dir / flipped.file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(200);
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x5a);
    f.seekp(200);
    f.write(&c, 1);
  }
  fs::remove(dir / with_descriptors->descriptor_file);
  const StoreVerification v = verifyStore(TileStore::open(dir));
  ASSERT_EQ(v.problems.size(), 2u);
  EXPECT_EQ(v.problems[0].file, flipped.file);
  EXPECT_NE(v.problems[0].problem.find((dir / flipped.file).string()), std::string::npos);
  EXPECT_NE(v.problems[0].problem.find("corrupted"), std::string::npos) << v.problems[0].problem;
  EXPECT_EQ(v.problems[1].file, with_descriptors->descriptor_file);
  EXPECT_NE(v.problems[1].problem.find("missing"), std::string::npos) << v.problems[1].problem;
  EXPECT_EQ(v.problems[0].problem.find('\n'), std::string::npos);  // one line each
  EXPECT_EQ(v.tiles, tiles.size() - 1);                            // the others still read
  EXPECT_FALSE(v.ok());
}

// OpenVDB allocates a string or a metadata value as long as the file says before reading it: one
// damaged length byte (the fuzz file's: a metadata name of 16 made 3.9 G) took 19 GB and 100 s.
// Each such length is refused before OpenVDB reads the tile, named, even with the checksum right:
// the length before a string; a fixed-size value's stated size (OpenVDB reads the type's size
// and would take the next bytes for the next length); a delayed-load value's leaf count (2^32 - 1
// made OpenVDB zero-fill 36 GB).
TEST(VerifyStore, ALengthBeyondTheTileIsRefusedBeforeOpenVdbReadsIt) {
  struct Damage {
    const char* anchor;     // a string in the file
    std::ptrdiff_t offset;  // of the uint32 overwritten, from the anchor's first byte
    std::uint32_t value;
    std::string expected;
  };
  const std::string delayed = "__delayedload";
  const std::string format = "gprmap_tile_format";  // an int32: its type name, then its size
  for (const Damage& d :
       {Damage{"origin_easting_m", -4, 0xF0000000u,
               "its metadata name at byte 179 needs 4026531840 bytes"},
        Damage{"UniformScaleTranslateMap", -4, 0x7FFFFFF0u, "its transform type at byte"},
        Damage{"Tree_float_5_4_3", -4, 1000000u, "its grid type at byte"},
        Damage{"gprmap_tile_format", static_cast<std::ptrdiff_t>(format.size() + 4 + 5), 8u,
               "the file's metadata 'gprmap_tile_format' of type int32 states 8 bytes, not 4"},
        Damage{"__delayedload", static_cast<std::ptrdiff_t>(delayed.size() + 4), 0xFFFFFFFFu,
               "grid 'occupancy''s delayed-load metadata states 4294967295 leaves"}}) {
    SCOPED_TRACE(d.anchor);
    const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
    twoSurveyStore(dir);
    nlohmann::json manifest;
    std::ifstream(dir / "tileset.json") >> manifest;
    nlohmann::json& entry = manifest.at("tiles").at(0);
    const fs::path tile = dir / entry.at("file").get<std::string>();
    std::string bytes;
    {
      std::ifstream f(tile, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(f), {});
    }
    const std::size_t at = bytes.find(d.anchor);
    ASSERT_NE(at, std::string::npos);
    const std::ptrdiff_t field = static_cast<std::ptrdiff_t>(at) + d.offset;
    ASSERT_GE(field, 0);
    ASSERT_LE(static_cast<std::size_t>(field) + sizeof d.value, bytes.size());
    std::memcpy(&bytes[static_cast<std::size_t>(field)], &d.value, sizeof d.value);
    std::ofstream(tile, std::ios::binary | std::ios::trunc) << bytes;
    entry["checksum"] = fileChecksum(tile);
    std::ofstream(dir / "tileset.json") << manifest.dump();
    const StoreVerification v = verifyStore(TileStore::open(dir));
    ASSERT_EQ(v.problems.size(), 1u);
    const std::string& problem = v.problems[0].problem;
    EXPECT_NE(problem.find(tile.string() + ": unreadable tile: " + d.expected), std::string::npos)
        << problem;
  }
}

// A descriptor value that is not a number would match nothing (every distance NaN) and send a
// localization anywhere: the store refuses to write one, and a file holding one (its checksum
// right) is a problem naming it.
TEST(VerifyStore, ADescriptorThatIsNotANumberIsAProblem) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  TileStore store = twoSurveyStore(dir);
  DescriptorRecord bad;
  bad.position_P = pipeAndStone(0.0).front().position_P;
  bad.survey = "s1";
  bad.vector = {1.0f, std::numeric_limits<float>::quiet_NaN()};
  try {
    store.putDescriptors("s1", {bad}, "test-vector/1");
    ADD_FAILURE() << "a NaN descriptor was written";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  nlohmann::json manifest;
  std::ifstream(dir / "tileset.json") >> manifest;
  nlohmann::json* entry = nullptr;
  for (nlohmann::json& t : manifest.at("tiles"))
    if (t.contains("descriptors")) entry = &t;
  ASSERT_NE(entry, nullptr);
  const std::string file = entry->at("descriptors").at("file");
  {  // the last record's last value (the file's last 4 bytes) made a quiet NaN
    std::fstream f(dir / file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-4, std::ios::end);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    f.write(reinterpret_cast<const char*>(&nan), sizeof nan);
  }
  (*entry)["descriptors"]["checksum"] = fileChecksum(dir / file);
  std::ofstream(dir / "tileset.json") << manifest.dump();
  const StoreVerification v = verifyStore(TileStore::open(dir));
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0].file, file);
  EXPECT_NE(v.problems[0].problem.find("has a descriptor value that is not finite"),
            std::string::npos)
      << v.problems[0].problem;
}

TEST(VerifyStore, AManifestThatDisagreesWithItsFilesIsAProblem) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  twoSurveyStore(dir);
  // By hand: one tile's cell count, another's survey list given a survey the manifest does not
  // know, and a third's list without a survey whose cells its file holds (a removal of that
  // survey would leave them).
  nlohmann::json manifest;
  std::ifstream(dir / "tileset.json") >> manifest;
  ASSERT_GE(manifest.at("tiles").size(), 3u);
  const std::size_t cells = manifest["tiles"][0].at("cells").get<std::size_t>();
  manifest["tiles"][0]["cells"] = cells + 1;
  manifest["tiles"][1]["surveys"].push_back("ghost");
  nlohmann::json& third = manifest["tiles"][2]["surveys"];
  ASSERT_FALSE(third.empty());
  const std::string dropped = third.back();
  third.erase(third.size() - 1);
  std::ofstream(dir / "tileset.json") << manifest.dump();
  const StoreVerification v = verifyStore(TileStore::open(dir));
  std::string all;
  for (const StoreProblem& p : v.problems) all += p.problem + "\n";
  EXPECT_EQ(v.problems.size(), 4u) << all;  // the ghost is unknown, and not in the tile's file
  EXPECT_NE(all.find(fmt::format("{} occupied cells, the manifest says {}", cells, cells + 1)),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("names survey 'ghost', which the manifest does not list"), std::string::npos)
      << all;
  EXPECT_NE(all.find(dropped + "], the manifest lists ["), std::string::npos) << all;
}

/// The manifest of the store in `dir`, edited by `edit` and written back.
template <typename Edit>
void editManifest(const fs::path& dir, Edit edit) {
  nlohmann::json manifest;
  std::ifstream(dir / "tileset.json") >> manifest;
  edit(manifest);
  std::ofstream(dir / "tileset.json") << manifest.dump();
}

// Records of a survey the manifest does not list are never matched and no write removes them.
TEST(VerifyStore, DescriptorsOfASurveyTheManifestDoesNotListAreAProblem) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  twoSurveyStore(dir);  // s1's records; both surveys' cells
  editManifest(dir, [](nlohmann::json& m) {
    nlohmann::json kept = nlohmann::json::array();
    for (const nlohmann::json& s : m["surveys"])
      if (s["id"] != "s1") kept.push_back(s);
    m["surveys"] = kept;
  });
  const StoreVerification v = verifyStore(TileStore::open(dir));
  std::string all;
  std::size_t of_records = 0;
  for (const StoreProblem& p : v.problems) {
    all += p.file + ": " + p.problem + "\n";
    if (p.problem.find("descriptor records of survey(s) [s1], which the manifest does not list") !=
        std::string::npos) {
      ++of_records;
      EXPECT_NE(p.file.find(".desc"), std::string::npos) << p.file;
    }
  }
  EXPECT_GE(of_records, 1u) << all;
  EXPECT_FALSE(v.ok());
}

// The manifest's file names are checked on every open, so that no command reads a file outside
// the store or runs over a live tile spelled another way (the next write would take the real
// name for a leftover and remove it).
TEST(TileStore, ManifestFileNamesOutsideTilesOrNamedTwiceAreRefused) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  twoSurveyStore(dir);
  nlohmann::json original;
  std::ifstream(dir / "tileset.json") >> original;
  const std::string tile = original["tiles"][0]["file"];
  std::string descriptors;
  for (const nlohmann::json& t : original["tiles"])
    if (t.contains("descriptors")) descriptors = t["descriptors"]["file"];
  ASSERT_FALSE(descriptors.empty());
  const auto refused = [&](const std::function<void(nlohmann::json&)>& edit) {
    std::ofstream(dir / "tileset.json") << original.dump();
    editManifest(dir, edit);
    try {
      TileStore::open(dir);
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string dotted =
      refused([&](nlohmann::json& m) { m["tiles"][0]["file"] = "tiles/./" + tile.substr(6); });
  EXPECT_NE(dotted.find((dir / "tileset.json").string()), std::string::npos) << dotted;
  EXPECT_NE(dotted.find("not a file directly under tiles/"), std::string::npos) << dotted;
  const std::string outside = refused([&](nlohmann::json& m) {
    m["tiles"][0]["file"] = (dir.parent_path() / "outside.vdb").string();
  });
  EXPECT_NE(outside.find("not a file directly under tiles/"), std::string::npos) << outside;
  const std::string twice =
      refused([&](nlohmann::json& m) { m["tiles"][1]["file"] = m["tiles"][0]["file"]; });
  EXPECT_NE(twice.find("is named twice"), std::string::npos) << twice;
  const std::string shared = refused([&](nlohmann::json& m) {
    for (nlohmann::json& t : m["tiles"])  // every tile's records in one file
      t["descriptors"] = {{"file", descriptors}, {"count", 1}, {"checksum", "crc32:00000000"}};
  });
  EXPECT_NE(shared.find("'" + descriptors + "' is named twice"), std::string::npos) << shared;
  const std::string survey_twice =  // the last entry would win silently
      refused([&](nlohmann::json& m) { m["surveys"].push_back(m["surveys"][0]); });
  EXPECT_NE(survey_twice.find("survey 's1' listed twice"), std::string::npos) << survey_twice;
  std::ofstream(dir / "tileset.json") << original.dump();
  EXPECT_TRUE(verifyStore(TileStore::open(dir)).ok());
}

TEST(VerifyStore, DescriptorCountsAreCheckedAndBorderRecordsPass) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  {
    TileStore s = TileStore::create(dir, delftStore());
    s.ingest("s1", "test/s1", pipeAndStone(0.0));
    // Records on a tile's west border and a micrometre inside its east one: float offsets
    // from the origin bring them back a little across, and they are still the tile's.
    const TileKey key = s.tiles().front().key;
    const Eigen::Vector3d o = s.options().tiling.origin(key);
    const double size = s.options().tiling.tile_size_m;
    std::vector<DescriptorRecord> records;
    for (const double x : {0.0, size - 1e-6})
      for (const double y : {0.0, 0.5 * size, size - 1e-6}) {
        DescriptorRecord r;
        r.position_P = o + Eigen::Vector3d(x, y, 44.0);
        r.survey = "s1";
        r.vector = {1.0f};
        records.push_back(r);
      }
    s.putDescriptors("s1", records, "test-vector/1");
  }
  StoreVerification v = verifyStore(TileStore::open(dir));
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front().problem);
  EXPECT_EQ(v.descriptors, 6u);
  // The manifest's count of the tile's records off by one.
  std::string first_file;
  editManifest(dir, [&](nlohmann::json& m) {
    for (nlohmann::json& t : m["tiles"])
      if (t.contains("descriptors")) {
        first_file = t["descriptors"]["file"];
        t["descriptors"]["count"] = t["descriptors"]["count"].get<int>() + 1;
      }
  });
  v = verifyStore(TileStore::open(dir));
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0].file, first_file);
  EXPECT_NE(v.problems[0].problem.find("6 descriptor records, the manifest says 7"),
            std::string::npos)
      << v.problems[0].problem;
  EXPECT_EQ(v.descriptors, 0u);  // counted only where the file is right
}

TEST(VerifyStore, AnEmptyStoreHasNothingToRead) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  TileStore::create(dir, delftStore());
  fs::remove_all(dir / "tiles");
  const StoreVerification v = verifyStore(TileStore::open(dir));
  EXPECT_TRUE(v.ok());
  EXPECT_EQ(v.tiles + v.cells + v.descriptors + v.unnamed_files, 0u);
}

TEST(VerifyStore, FilesTheManifestDoesNotNameAreCountedNotReported) {
  const fs::path dir = gprmap::testing::freshTempFolder("verify") / "s";
  TileStore s = TileStore::create(dir, delftStore());
  s.ingest("s1", "test/s1", pipeAndStone(0.0));
  const std::size_t before = verifyStore(s).unnamed_files;
  s.ingest("s1", "test/s1", pipeAndStone(0.2));  // supersedes every tile: old versions stay a while
  std::ofstream(dir / "tiles" / "stray.bin") << "12345";
  const StoreVerification v = verifyStore(TileStore::open(dir));
  EXPECT_TRUE(v.ok());
  EXPECT_EQ(before, 0u);
  EXPECT_GE(v.unnamed_files, s.tiles().size() + 1);  // the superseded versions and the stray
  EXPECT_GT(v.unnamed_bytes, 5u);
}

}  // namespace
}  // namespace gprmap::tiles
