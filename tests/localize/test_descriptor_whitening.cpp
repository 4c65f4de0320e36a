// Whitening of learned descriptors against known answers: places whose descriptors share one
// strong direction that changes between passes (as a scene's common texture does) are told apart
// only once that direction is damped; identical vectors stay identical; bad input is an error.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "../support/unit_vector.h"
#include "gprmap/core/error.h"
#include "gprmap/core/random.h"
#include "gprmap/localize/descriptor_whitening.h"
#include "gprmap/localize/localizer.h"

namespace gprmap::localize {
namespace {

constexpr int kDim = 32;
constexpr int kPlaces = 300;

using gprmap::testing::unitVector;

// A place's descriptor: strong components along a few directions common to all places, drawn
// afresh for every pass (what two passes see differently everywhere), plus the place's weak
// signature with a little noise.
constexpr int kCommon = 3;
std::vector<float> pass(const std::vector<float>& signature, Rng& rng) {
  std::vector<float> v(kDim);
  for (int j = 0; j < kCommon; ++j)
    v[static_cast<std::size_t>(j)] = static_cast<float>(rng.normal());
  for (int j = kCommon; j < kDim; ++j)
    v[static_cast<std::size_t>(j)] =
        static_cast<float>(0.1 * (signature[static_cast<std::size_t>(j)] + 0.2 * rng.normal()));
  return unitVector(v);
}

TEST(DescriptorWhitening, PlacesHiddenUnderACommonDirectionAreFoundOnlyWhitened) {
  Rng rng(5);
  std::vector<std::vector<float>> signatures(kPlaces, std::vector<float>(kDim));
  for (auto& s : signatures)
    for (float& x : s) x = static_cast<float>(rng.normal());
  std::vector<tiles::DescriptorRecord> map;
  for (int i = 0; i < kPlaces; ++i) {
    tiles::DescriptorRecord r;
    r.position_P = {0.05 * i, 0.0, 0.0};
    r.trace = i;
    r.kind = "netvlad/test";
    r.vector = pass(signatures[static_cast<std::size_t>(i)], rng);
    map.push_back(std::move(r));
  }
  LocalizeOptions o;
  o.method = LocalizeMethod::kCorrelation;
  o.max_lag = 0;
  int right_whitened = 0, right_raw = 0;
  for (int i = 0; i < kPlaces; i += 3) {
    LocalizeQuery q;
    q.kind = "netvlad/test";
    q.descriptors = {pass(signatures[static_cast<std::size_t>(i)], rng)};
    q.prior_P = {0.05 * kPlaces / 2.0, 0.0, 0.0};
    q.radius_m = 100.0;
    o.whiten = true;
    right_whitened += localize(map, q, o).record.trace == i;
    o.whiten = false;
    right_raw += localize(map, q, o).record.trace == i;
  }
  const int queries = (kPlaces + 2) / 3;
  std::cout << "right whitened " << right_whitened << ", raw " << right_raw << " of " << queries
            << "\n";
  EXPECT_GE(right_whitened, queries * 7 / 10);  // measured 82 of 100
  EXPECT_LE(right_raw, queries / 5);            // measured 3 of 100
  // The correlation descriptors are matched as they are, whatever the option says.
  EXPECT_FALSE(isLearnedDescriptorKind("ncc-ascan/1 gate_ns=1.5"));
  EXPECT_TRUE(isLearnedDescriptorKind("netvlad/2 gate_ns=1.50"));
}

TEST(DescriptorWhitening, IdenticalVectorsStayIdenticalAndUnitLength) {
  Rng rng(2);
  std::vector<std::vector<float>> v(50, std::vector<float>(8));
  for (auto& x : v)
    for (float& y : x) y = static_cast<float>(rng.normal());
  std::vector<const std::vector<float>*> pointers;
  for (const auto& x : v) pointers.push_back(&x);
  const DescriptorWhitening w = DescriptorWhitening::estimate(pointers);
  ASSERT_EQ(w.dim(), 8u);
  const std::vector<float> a = w.apply(v[3]), b = w.apply(v[3]);
  double dot = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) dot += double(a[j]) * b[j];
  EXPECT_NEAR(dot, 1.0, 1e-5);
}

TEST(DescriptorWhitening, BadInputIsAConfigError) {
  const std::vector<float> a(4, 1.0f), b(5, 1.0f);
  EXPECT_THROW(DescriptorWhitening::estimate({&a}), ConfigError);
  EXPECT_THROW(DescriptorWhitening::estimate({&a, &b}), ConfigError);
  EXPECT_THROW(DescriptorWhitening::estimate({&a, &a}, 0.0), ConfigError);
  const DescriptorWhitening w = DescriptorWhitening::estimate({&a, &a});
  EXPECT_THROW(w.apply(b), ConfigError);
  // Two equal vectors: no variance at all; the regularization keeps the result finite.
  for (float x : w.apply(a)) EXPECT_TRUE(std::isfinite(x));
}

TEST(DescriptorWhitening, APriorOfOneRecordIsMatchedAsItIs) {
  // No statistics from one record: it is matched unwhitened rather than refused.
  tiles::DescriptorRecord only;
  only.kind = "netvlad/2 gate_ns=1.50";
  only.trace = 7;
  only.vector = unitVector(std::vector<float>{1.0f, 2.0f, 3.0f, 4.0f});
  LocalizeQuery q;
  q.kind = only.kind;
  q.descriptors = {only.vector};
  q.radius_m = 1.0;
  LocalizeOptions o;
  o.method = LocalizeMethod::kCorrelation;
  o.max_lag = 0;
  ASSERT_TRUE(o.whiten);
  const LocalizeResult r = localize({only}, q, o);
  EXPECT_EQ(r.record.trace, 7);
  EXPECT_NEAR(r.score, 1.0, 1e-6);
}

}  // namespace
}  // namespace gprmap::localize
