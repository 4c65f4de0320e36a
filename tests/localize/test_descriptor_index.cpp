// The FAISS descriptor index against exact answers (inner products computed here), and the store
// localizer's indexed search against its exact search on a store whose descriptor lines cross a
// tile border.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "../support/temp_folder.h"
#include "../support/unit_vector.h"
#include "gprmap/core/error.h"
#include "gprmap/core/random.h"
#include "gprmap/localize/descriptor_index.h"
#include "gprmap/localize/localizer.h"

namespace gprmap::localize {
namespace {

constexpr int kDim = 48;

using gprmap::testing::unitVector;

/// Vectors that drift along "lines" of 100 (neighbours alike, as a survey's traces are).
std::vector<std::vector<float>> drifting(int count, Rng& rng) {
  std::vector<std::vector<float>> out;
  std::vector<float> v(kDim);
  for (int i = 0; i < count; ++i) {
    for (float& x : v) x = static_cast<float>((i % 100 ? 0.8 * x : 0.0) + rng.normal());
    out.push_back(unitVector(v));
  }
  return out;
}

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i]) * b[i];
  return s;
}

std::vector<const std::vector<float>*> pointers(const std::vector<std::vector<float>>& v) {
  std::vector<const std::vector<float>*> out;
  for (const auto& x : v) out.push_back(&x);
  return out;
}

std::vector<float> noisy(const std::vector<float>& v, double sigma, Rng& rng) {
  std::vector<float> q = v;
  for (float& x : q) x = static_cast<float>(x + sigma * rng.normal());
  return unitVector(q);
}

TEST(DescriptorIndex, ExactScanRanksByInnerProductAndHonoursTheFilter) {
  Rng rng(5);
  const auto vectors = drifting(500, rng);
  const DescriptorIndex index(pointers(vectors), kDim);
  EXPECT_TRUE(index.exact());
  EXPECT_EQ(index.size(), 500u);
  const std::vector<float> q = noisy(vectors[123], 0.05, rng);
  std::vector<std::pair<double, std::size_t>> truth;
  for (std::size_t i = 0; i < vectors.size(); ++i) truth.push_back({dot(q, vectors[i]), i});
  std::sort(truth.rbegin(), truth.rend());
  const auto found = index.search(q, 10);
  ASSERT_EQ(found.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(found[i].second, truth[i].second);
    EXPECT_NEAR(found[i].first, truth[i].first, 1e-5);
  }
  // Only odd positions: the best odd ones, in order.
  const auto odd = index.search(q, 5, [](std::size_t i) { return i % 2 == 1; });
  ASSERT_EQ(odd.size(), 5u);
  std::vector<std::size_t> best_odd;
  for (const auto& [s, i] : truth)
    if (i % 2 == 1 && best_odd.size() < 5) best_odd.push_back(i);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(odd[i].second, best_odd[i]);
}

TEST(DescriptorIndex, InvertedFileFindsTheTrueNearestAlmostAlways) {
  Rng rng(9);
  const auto vectors = drifting(8000, rng);
  DescriptorIndexOptions o;
  o.exact_below = 0;
  const DescriptorIndex index(pointers(vectors), kDim, o);
  EXPECT_FALSE(index.exact());
  int same = 0;
  const int queries = 200;
  for (int k = 0; k < queries; ++k) {
    const std::size_t target = static_cast<std::size_t>(rng.integer(0, 7999));
    const std::vector<float> q = noisy(vectors[target], 0.05, rng);
    std::size_t best = 0;
    for (std::size_t i = 1; i < vectors.size(); ++i)
      if (dot(q, vectors[i]) > dot(q, vectors[best])) best = i;
    const auto found = index.search(q, 1);
    ASSERT_EQ(found.size(), 1u);
    same += found.front().second == best;
  }
  // nprobe 8 of 89 lists: the exact nearest in at least 95 % of the queries (measured 100 %).
  std::cout << "inverted file = exact nearest in " << same << " of " << queries << "\n";
  EXPECT_GE(same, queries * 95 / 100);
}

TEST(DescriptorIndex, BadInputIsAConfigError) {
  EXPECT_THROW(DescriptorIndex({}, kDim), ConfigError);
  const std::vector<float> a(kDim, 0.1f), b(kDim + 1, 0.1f);
  EXPECT_THROW(DescriptorIndex({&a, &b}, kDim), ConfigError);
  const DescriptorIndex index({&a}, kDim);
  EXPECT_THROW(index.search(b, 1), ConfigError);
  DescriptorIndexOptions o;
  o.nprobe = 0;
  EXPECT_THROW(DescriptorIndex({&a}, kDim, o), ConfigError);
}

/// A store with 6 descriptor lines of 300 traces 5 cm apart (15 m) across a tile border (2.56 m
/// tiles), vectors a smooth field along each line, of descriptor kind `kind`.
tiles::TileStore storeWithLines(const std::filesystem::path& folder,
                                const std::string& kind = "test-field/1") {
  tiles::StoreOptions so;
  so.crs = ProjectedCrs(31, true);
  so.tiling.tile_size_m = 2.56;
  tiles::TileStore store = tiles::TileStore::create(folder, so);
  store.ingest("db", "test/db", {});
  const Eigen::Vector3d origin = so.crs.toProjected({52.0116, 4.3571, 44.6});
  std::vector<tiles::DescriptorRecord> records;
  Rng rng(21);
  for (int l = 0; l < 6; ++l) {
    std::vector<float> v(kDim, 0.0f);
    for (int t = 0; t < 300; ++t) {
      for (float& x : v) x = static_cast<float>(0.85 * x + rng.normal());
      tiles::DescriptorRecord r;
      r.position_P = origin + Eigen::Vector3d(0.05 * t, 0.5 * l, 0.0);
      r.survey = "db";
      r.line = l;
      r.trace = t;
      r.vector = unitVector(v);
      records.push_back(r);
    }
  }
  store.putDescriptors("db", records, kind);
  return store;
}

TEST(StoreLocalizer, IndexedSearchFindsWhatTheExactSearchFinds) {
  const auto dir = gprmap::testing::freshTempFolder("store_localizer");
  const tiles::TileStore store = storeWithLines(dir / "s");
  StoreLocalizer localizer(store);
  LocalizeOptions exact, indexed;
  exact.search = DescriptorSearch::kExact;
  indexed.search = DescriptorSearch::kIndex;
  indexed.index.exact_below = 0;  // inverted files even in these small tiles
  Rng rng(4);
  const auto all = store.descriptorsNear(
      store.options().crs.toProjected({52.0116, 4.3571, 44.6}) + Eigen::Vector3d(7.5, 1.25, 0),
      20.0);
  ASSERT_EQ(all.size(), 1800u);
  int agree_single = 0, agree_sequence = 0, right = 0;
  const int queries = 40;
  for (int k = 0; k < queries; ++k) {
    const int l = rng.integer(0, 5), t = rng.integer(0, 291);
    const auto at = [&](int trace) {
      return std::find_if(all.begin(), all.end(), [&](const tiles::DescriptorRecord& r) {
        return r.line == l && r.trace == trace;
      });
    };
    LocalizeQuery q;
    for (int s = 0; s < 8; ++s) q.descriptors.push_back(noisy(at(t + s)->vector, 0.03, rng));
    q.kind = "test-field/1";
    q.spacing_m = 0.05;
    q.prior_P = at(t)->position_P + Eigen::Vector3d(0.8, -0.6, 0.0);
    q.radius_m = 4.0;
    const LocalizeResult a = localizer.locate(q, exact), b = localizer.locate(q, indexed);
    EXPECT_FALSE(a.indexed);
    EXPECT_TRUE(b.indexed);
    EXPECT_EQ(a.searched, b.searched);
    EXPECT_LT(b.scored, a.scored);
    agree_sequence += a.record.line == b.record.line && a.record.trace == b.record.trace;
    right += b.record.line == l && b.record.trace == t;
    LocalizeQuery one = q;
    one.descriptors.resize(1);
    const LocalizeResult c = localizer.locate(one, exact), d = localizer.locate(one, indexed);
    agree_single += c.record.line == d.record.line && c.record.trace == d.record.trace;
  }
  std::cout << "indexed = exact: " << agree_sequence << " sequences, " << agree_single
            << " single scans; right: " << right << " of " << queries << "\n";
  EXPECT_GE(agree_sequence, queries - 1);
  EXPECT_GE(agree_single, queries - 2);
  EXPECT_GE(right, queries - 1);
  std::filesystem::remove_all(dir);
}

TEST(StoreLocalizer, LearnedDescriptorsAreMatchedWhitenedAcrossTilesAndThroughTheIndex) {
  const auto dir = gprmap::testing::freshTempFolder("store_localizer_whitened");
  const tiles::TileStore store = storeWithLines(dir / "s", "netvlad/test");
  StoreLocalizer localizer(store);
  LocalizeOptions exact, indexed;
  exact.method = indexed.method = LocalizeMethod::kCorrelation;
  exact.max_lag = indexed.max_lag = 0;
  exact.search = DescriptorSearch::kExact;
  indexed.search = DescriptorSearch::kIndex;
  indexed.index.exact_below = 0;
  Rng rng(8);
  const auto all = store.descriptorsNear(
      store.options().crs.toProjected({52.0116, 4.3571, 44.6}) + Eigen::Vector3d(7.5, 1.25, 0),
      20.0);
  int right_exact = 0, right_indexed = 0;
  const int queries = 40;
  for (int k = 0; k < queries; ++k) {
    const int l = rng.integer(0, 5), t = rng.integer(0, 299);
    const auto at = std::find_if(all.begin(), all.end(), [&](const tiles::DescriptorRecord& r) {
      return r.line == l && r.trace == t;
    });
    LocalizeQuery q;
    q.descriptors = {noisy(at->vector, 0.03, rng)};
    q.kind = "netvlad/test";
    q.prior_P = at->position_P + Eigen::Vector3d(0.8, -0.6, 0.0);
    q.radius_m = 4.0;  // several 2.56 m tiles: one whitening for all of them
    const LocalizeResult a = localizer.locate(q, exact), b = localizer.locate(q, indexed);
    EXPECT_TRUE(b.indexed);
    right_exact += a.record.line == l && a.record.trace == t;
    right_indexed += b.record.line == l && b.record.trace == t;
  }
  EXPECT_GE(right_exact, queries - 1);
  EXPECT_GE(right_indexed, queries - 2);
  std::filesystem::remove_all(dir);
}

TEST(StoreLocalizer, AWriteToTheStoreIsSeenByTheNextQuery) {
  const auto dir = gprmap::testing::freshTempFolder("store_localizer_write");
  tiles::TileStore store = storeWithLines(dir / "s");
  StoreLocalizer localizer(store);
  LocalizeOptions indexed;
  indexed.search = DescriptorSearch::kIndex;
  indexed.method = LocalizeMethod::kCorrelation;
  auto records = store.descriptorsNear(
      store.options().crs.toProjected({52.0116, 4.3571, 44.6}) + Eigen::Vector3d(7.5, 1.25, 0),
      20.0);
  LocalizeQuery q;
  q.descriptors = {records[100].vector};
  q.kind = "test-field/1";
  q.prior_P = records[100].position_P;
  q.radius_m = 3.0;
  const LocalizeResult before = localizer.locate(q, indexed);
  EXPECT_EQ(before.record.trace, records[100].trace);
  // The same vectors moved 1 m east: the index built before must not answer for them.
  for (auto& r : records) r.position_P.x() += 1.0;
  store.putDescriptors("db", records, "test-field/1");
  const LocalizeResult after = localizer.locate(q, indexed);
  EXPECT_EQ(after.record.trace, records[100].trace);
  EXPECT_NEAR(after.position_P.x(), before.position_P.x() + 1.0, 1e-3);
  std::filesystem::remove_all(dir);
}

TEST(StoreLocalizer, APriorOutsideTheMapNamesTheStore) {
  const auto dir = gprmap::testing::freshTempFolder("store_localizer_far");
  const tiles::TileStore store = storeWithLines(dir / "s");
  StoreLocalizer localizer(store);
  LocalizeQuery q;
  q.descriptors = {unitVector(std::vector<float>(kDim, 1.0f))};
  q.prior_P = store.options().crs.toProjected({52.1, 4.4, 44.6});
  q.radius_m = 5.0;
  try {
    localizer.locate(q, {});
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "s").string()), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gprmap::localize
