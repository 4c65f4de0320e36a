// How scans are described for the map and its queries: a query is the line's own descriptors of
// its traces, NetVLAD's single A-scans come with their time-shifted alternatives, and a query is
// described in the family the store holds, with one-line errors when it holds none or another
// kind.

#include <gtest/gtest.h>

#include "../support/temp_folder.h"
#include "gprmap/core/error.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/localize/netvlad.h"
#include "gprmap/localize/scan_describer.h"

namespace gprmap::localize {
namespace {

/// Ten traces of noise, 20 ns at 0.05 ns, the pulse leaving at 0.5 ns.
Radargram noiseLine() {
  Radargram rg(400, 10, 0.05e-9);
  rg.antenna().frequency_hz = 800e6;
  Rng rng(5);
  for (float& v : rg.data()) v = static_cast<float>(rng.normal());
  return rg;
}
constexpr double kTimeZero_s = 0.5e-9;

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i]) * b[i];
  return s;
}

void expectSameVectors(const std::vector<std::vector<float>>& got,
                       const std::vector<std::vector<float>>& all, std::size_t first) {
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(dot(got[i], all[first + i]), 1.0, 1e-5) << "trace " << first + i;
}

TEST(ScanDescriber, AQueryIsTheLinesOwnDescriptorsAndNetVladsAreTimeSearched) {
  const Radargram rg = noiseLine();
  const ScanDescriber netvlad(DescriptorFamily::kNetVlad);
  const AscanDescriptors all = netvlad.describe(rg, kTimeZero_s, "line");
  ASSERT_EQ(all.vectors.size(), 10u);
  EXPECT_EQ(descriptorFamilyOfKind(all.kind), DescriptorFamily::kNetVlad);

  const LocalizeQuery q = netvlad.query(rg, 3, 4, kTimeZero_s, 0.1, "line");
  EXPECT_EQ(q.kind, all.kind);
  ASSERT_EQ(q.descriptors.size(), 4u);
  expectSameVectors(q.descriptors, all.vectors, 3);
  // The alternatives: the same traces with the time zero 0.1 ns earlier, then later.
  ASSERT_EQ(q.alternatives.size(), 2u);
  const AscanDescriptors earlier = netvlad.describe(rg, kTimeZero_s - 0.1e-9, "line");
  ASSERT_EQ(q.alternatives[0].size(), 4u);
  expectSameVectors(q.alternatives[0], earlier.vectors, 3);
  EXPECT_LT(dot(q.alternatives[0][0], q.descriptors[0]), 0.9999);  // another description
  EXPECT_TRUE(netvlad.query(rg, 3, 4, kTimeZero_s, 0.0, "line").alternatives.empty());

  // The correlation's descriptor has lags of its own: no alternatives.
  const ScanDescriber correlation(DescriptorFamily::kCorrelation);
  const LocalizeQuery c = correlation.query(rg, 0, 10, kTimeZero_s, 0.1, "line");
  EXPECT_TRUE(c.alternatives.empty());
  EXPECT_EQ(descriptorFamilyOfKind(c.kind), DescriptorFamily::kCorrelation);
  expectSameVectors(c.descriptors, correlationDescriptors(rg, kTimeZero_s, {}, "x").vectors, 0);
}

// --descriptors auto takes the family of the records near the prior: a store may hold NetVLAD
// surveys in one place and a correlation survey in another.
TEST(ScanDescriber, TheFamilyNearThePriorIsTheOneItsRecordsHave) {
  tiles::StoreOptions so;
  so.crs = ProjectedCrs(31, true);
  tiles::TileStore store =
      tiles::TileStore::create(gprmap::testing::freshTempFolder("family_near") / "store", so);
  const Eigen::Vector3d here = so.crs.toProjected({52.0116, 4.3571, 44.6});
  const Eigen::Vector3d north = so.crs.toProjected({52.0126, 4.3571, 44.6});  // 111 m on
  const auto put = [&](const std::string& survey, const std::string& kind,
                       const Eigen::Vector3d& at) {
    store.ingest(survey, "test/" + survey, {});
    tiles::DescriptorRecord r;
    r.position_P = at;
    r.vector = {1.0f, 0.0f};
    store.putDescriptors(survey, {r}, kind);
  };
  put("learned", "netvlad/2 gate_ns=1.50 window_ns=12.70 image=64x16 v=0.1 weights=crc32:0", here);
  put("ncc", "ncc-ascan/1 gate_ns=1.50 window_ns=10.70 length=256 gain=1.00", north);
  EXPECT_EQ(familyNear(store, here, 2.0), DescriptorFamily::kNetVlad);
  EXPECT_EQ(familyNear(store, north, 2.0), DescriptorFamily::kCorrelation);
  EXPECT_FALSE(familyNear(store, so.crs.toProjected({52.02, 4.3571, 44.6}), 2.0));
  EXPECT_EQ(queryFamilyFor(store, familyNear(store, north, 2.0)), DescriptorFamily::kCorrelation);
}

// The golden v1 store's record predates recorded kinds: said so, not "no descriptors".
TEST(ScanDescriber, RecordsWithoutARecordedKindAreNamedSo) {
  const auto dir = gprmap::testing::freshTempFolder("unkinded");
  std::filesystem::copy(std::filesystem::path(GPRMAP_SOURCE_DIR) / "tiles" / "golden" / "v1",
                        dir / "g", std::filesystem::copy_options::recursive);
  try {
    queryFamilyFor(tiles::TileStore::open(dir / "g"), std::nullopt);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("have no recorded kind"), std::string::npos) << e.what();
  }
}

// A time zero picked 0.06 ns later ends the trace's own window a tenth of a nanosecond earlier
// (19.45 -> 19.39 ns after time zero, rounded down to 19.4 and 19.3): the line is still described
// in the first's kind, its window reaching 0.01 ns past the record; 0.3 ns later it cannot be.
TEST(ScanDescriber, ALineIsDescribedInAnotherLinesKindWhereItHoldsItsWindow) {
  const Radargram rg = noiseLine();
  for (const DescriptorFamily family :
       {DescriptorFamily::kCorrelation, DescriptorFamily::kNetVlad}) {
    const ScanDescriber describer(family);
    const AscanDescriptors first = describer.describe(rg, kTimeZero_s, "line 1");
    const double later_s = kTimeZero_s + 0.06e-9;
    const AscanDescriptors own = describer.describe(rg, later_s, "line 2");
    EXPECT_NE(own.kind, first.kind);
    ASSERT_TRUE(descriptorWindow_ns(first.kind)) << first.kind;
    EXPECT_NEAR(*descriptorWindow_ns(first.kind), 17.9, 1e-9) << first.kind;
    EXPECT_NEAR(*descriptorWindow_ns(own.kind), 17.8, 1e-9) << own.kind;
    const AscanDescriptors aligned = describer.describeAs(rg, later_s, "line 2", first.kind);
    EXPECT_EQ(aligned.kind, first.kind);
    EXPECT_EQ(aligned.vectors.size(), 10u);
    const double much_later_s = kTimeZero_s + 0.3e-9;
    EXPECT_EQ(describer.describeAs(rg, much_later_s, "line 3", first.kind).kind,
              describer.describe(rg, much_later_s, "line 3").kind);
  }
  EXPECT_FALSE(descriptorWindow_ns("netvlad/2 gate_ns=1.50 image=64x16"));
  EXPECT_FALSE(descriptorWindow_ns("ncc-ascan/1 window_ns=x"));
}

// A query is described in the window of the records near its prior, not of a survey elsewhere
// whose shorter window would fit too; a trace that holds none of them is refused.
TEST(ScanDescriber, AQueryTakesTheWindowOfTheRecordsNearItsPrior) {
  tiles::StoreOptions so;
  so.crs = ProjectedCrs(31, true);
  tiles::TileStore store =
      tiles::TileStore::create(gprmap::testing::freshTempFolder("query_window") / "store", so);
  const Radargram rg = noiseLine();
  const ScanDescriber correlation(DescriptorFamily::kCorrelation);
  const Eigen::Vector3d here = so.crs.toProjected({52.0116, 4.3571, 44.6});
  const Eigen::Vector3d north = so.crs.toProjected({52.0126, 4.3571, 44.6});
  const auto put = [&](const std::string& survey, const std::string& kind,
                       const Eigen::Vector3d& at) {
    store.ingest(survey, "test/" + survey, {});
    tiles::DescriptorRecord r;
    r.position_P = at;
    r.vector = std::vector<float>(256, 0.0f);
    store.putDescriptors(survey, {r}, kind);
  };
  // An earlier survey elsewhere (north) with a shorter window (a later time zero), sorting first.
  put("a_elsewhere", correlation.describe(rg, kTimeZero_s + 0.5e-9, "elsewhere").kind, north);
  const std::string here_kind = correlation.describe(rg, kTimeZero_s, "map").kind;
  put("b_here", here_kind, here);
  const double later_s = kTimeZero_s + 0.06e-9;
  ASSERT_NE(correlation.query(rg, 2, 3, later_s, 0.0, "scan").kind, here_kind);
  const LocalizeQuery q =
      queryInStoreKind(correlation, store, here, 2.0, rg, 2, 3, later_s, 0.0, "scan");
  EXPECT_EQ(q.kind, here_kind);
  EXPECT_EQ(q.descriptors.size(), 3u);
  EXPECT_THROW(
      queryInStoreKind(correlation, store, here, 2.0, rg, 2, 3, kTimeZero_s + 0.4e-9, 0.0, "scan"),
      ConfigError);
}

TEST(ScanDescriber, ImpossibleQueriesAreConfigErrors) {
  const Radargram rg = noiseLine();
  const ScanDescriber correlation(DescriptorFamily::kCorrelation);
  EXPECT_THROW(correlation.query(rg, 8, 4, kTimeZero_s, 0.0, "line"), ConfigError);
  EXPECT_THROW(correlation.query(rg, 0, 0, kTimeZero_s, 0.0, "line"), ConfigError);
  EXPECT_THROW(correlation.query(rg, 0, 1, kTimeZero_s, 2.0, "line"), ConfigError);
  EXPECT_THROW(descriptorFamilyFromName("sift"), ConfigError);
  EXPECT_THROW(ScanDescriber(DescriptorFamily::kNetVlad, "/nonexistent/netvlad.pt"), IoError);
}

TEST(ScanDescriber, AQueryIsDescribedInTheFamilyTheStoreHolds) {
  tiles::StoreOptions so;
  so.crs = ProjectedCrs(31, true);
  tiles::TileStore store =
      tiles::TileStore::create(gprmap::testing::freshTempFolder("describer") / "store", so);
  store.ingest("cells-only", "test/cells-only", {});
  EXPECT_THROW(queryFamilyFor(store, std::nullopt), FormatError);

  const Eigen::Vector3d at = so.crs.toProjected({52.0116, 4.3571, 44.6});
  const auto put = [&](const std::string& survey, const std::string& kind) {
    store.ingest(survey, "test/" + survey, {});
    tiles::DescriptorRecord r;
    r.position_P = at;
    r.vector = {1.0f, 0.0f};
    store.putDescriptors(survey, {r}, kind);
  };
  const std::string correlation_kind = "ncc-ascan/1 gate_ns=1.50 window_ns=12.70";
  put("a", correlation_kind);
  EXPECT_EQ(queryFamilyFor(store, std::nullopt), DescriptorFamily::kCorrelation);
  EXPECT_THROW(queryFamilyFor(store, DescriptorFamily::kNetVlad), ConfigError);
  const std::string netvlad_kind = "netvlad/2 gate_ns=1.50 window_ns=12.70 weights=crc32:0000aaaa";
  put("b", netvlad_kind);
  EXPECT_EQ(queryFamilyFor(store, std::nullopt), DescriptorFamily::kNetVlad);
  EXPECT_EQ(queryFamilyFor(store, DescriptorFamily::kCorrelation), DescriptorFamily::kCorrelation);

  EXPECT_NO_THROW(requireStoreKind(store, netvlad_kind, "scan.out"));
  EXPECT_NO_THROW(requireStoreKind(store, correlation_kind, "scan.out"));
  try {
    requireStoreKind(store, "netvlad/2 gate_ns=1.50 window_ns=12.70 weights=crc32:0000bbbb",
                     "scan.out");
    ADD_FAILURE() << "other weights accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("scan.out"), std::string::npos) << message;
    EXPECT_NE(message.find("--netvlad-weights"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace gprmap::localize
