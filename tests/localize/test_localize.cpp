// The localizer against known answers: synthetic descriptor lines whose positions are known, the
// A-scan descriptor's invariants, bad queries, and the paper's protocol on a small simulated
// survey.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../support/temp_folder.h"
#include "gprmap/core/error.h"
#include "gprmap/core/random.h"
#include "gprmap/localize/ascan_descriptor.h"
#include "gprmap/localize/localizer.h"
#include "gprmap/localize/netvlad.h"
#include "gprmap/pipeline/localization_eval.h"

namespace gprmap::localize {
namespace {

constexpr int kDim = 64;
// The shipped weights' recall@1 on the fixed small set below is measured in models/netvlad.md;
// the floor leaves room for libtorch's float differences between machines.
constexpr double kShippedNetVladRecallFloor = 0.85;  // measured 1.0 (40 queries)
constexpr double kSpacing_m = 0.05;

std::vector<float> normalized(std::vector<float> v) {
  double mean = 0, norm = 0;
  for (float x : v) mean += x / v.size();
  for (float& x : v) {
    x = static_cast<float>(x - mean);
    norm += double(x) * x;
  }
  for (float& x : v) x = static_cast<float>(x / std::sqrt(norm));
  return v;
}

/// A smooth random field along a line: the descriptor at distance s is a fixed random mix of
/// sines whose phase moves with s, so that descriptors between traces interpolate.
std::vector<float> fieldAt(double s_m, int line) {
  std::vector<float> v(kDim);
  for (int k = 0; k < kDim; ++k) {
    // Spatial wavelengths of 0.2 m and more: four or more traces, as a GPR footprint smooths.
    const double f = 5.0 + 0.4 * k + 1.3 * line;  // rad/m
    v[static_cast<std::size_t>(k)] = static_cast<float>(std::sin(f * s_m + 0.7 * k + 2.0 * line) +
                                                        0.5 * std::cos(0.8 * f * s_m - 1.3 * k));
  }
  return normalized(v);
}

std::vector<tiles::DescriptorRecord> database(int lines, int traces) {
  std::vector<tiles::DescriptorRecord> out;
  for (int l = 0; l < lines; ++l) {
    for (int t = 0; t < traces; ++t) {
      tiles::DescriptorRecord r;
      r.position_P = {t * kSpacing_m, 0.5 * l, 45.0};
      r.survey = "db";
      r.line = l;
      r.trace = t;
      r.vector = fieldAt(t * kSpacing_m, l);
      out.push_back(r);
    }
  }
  return out;
}

TEST(Localizer, SequenceFindsAPositionBetweenTraces) {
  const auto db = database(4, 80);
  LocalizeQuery q;
  const double start_m = 1.234;  // between traces 24 and 25
  for (int k = 0; k < 8; ++k) q.descriptors.push_back(fieldAt(start_m + k * 0.04, 2));
  q.spacing_m = 0.04;  // the query travels at another spacing than the database's
  q.prior_P = {1.5, 1.0, 45.0};
  q.radius_m = 3.0;
  const LocalizeResult r = localize(db, q, {});
  EXPECT_NEAR(r.position_P.x(), start_m, 0.01);
  EXPECT_NEAR(r.position_P.y(), 1.0, 1e-9);
  EXPECT_EQ(r.record.line, 2);
  EXPECT_EQ(r.record.trace, 25);
  EXPECT_GT(r.score, 0.9);
  // Travelling the other way: the same track read backwards.
  LocalizeQuery back = q;
  back.descriptors.clear();
  for (int k = 0; k < 8; ++k) back.descriptors.push_back(fieldAt(start_m - k * 0.04, 2));
  EXPECT_NEAR(localize(db, back, {}).position_P.x(), start_m, 0.01);
}

/// The alternatives' scores: one each, best first, the first the answer's.
void expectRankedScores(const LocalizeResult& r) {
  ASSERT_EQ(r.top_scores.size(), r.top.size());
  ASSERT_FALSE(r.top_scores.empty());
  EXPECT_DOUBLE_EQ(r.top_scores.front(), r.score);
  for (std::size_t k = 1; k < r.top_scores.size(); ++k)
    EXPECT_LE(r.top_scores[k], r.top_scores[k - 1]) << k;
}

// The prior bounds the first trace, the one reported: a sequence running out of the circle is
// still placed right, and a first trace outside it is not taken.
TEST(Localizer, ThePriorBoundsTheSequencesFirstTrace) {
  const auto db = database(4, 80);
  LocalizeQuery q;
  const double start_m = 1.0;  // trace 20 of line 1; the sequence's last trace 1.6 m further on
  for (int k = 0; k < 17; ++k) q.descriptors.push_back(fieldAt(start_m + k * 0.1, 1));
  q.spacing_m = 0.1;
  q.prior_P = {0.9, 0.5, 45.0};
  q.radius_m = 0.2;  // holds the first trace, not the last
  LocalizeResult r = localize(db, q, {});
  EXPECT_NEAR(r.position_P.x(), start_m, 0.01);
  EXPECT_NEAR(r.position_P.y(), 0.5, 1e-9);
  expectRankedScores(r);
  // A prior beside the first trace: the true start lies outside, so is not the answer.
  q.prior_P = {0.5, 0.5, 45.0};
  q.radius_m = 0.3;
  try {
    r = localize(db, q, {});
    EXPECT_LE((r.position_P - q.prior_P).head<2>().norm(), 0.3 + 1e-9);
  } catch (const FormatError&) {  // or no hypothesis at all
  }
}

TEST(Localizer, CorrelationFindsTheNearestRecord) {
  const auto db = database(3, 60);
  LocalizeQuery q;
  q.descriptors = {fieldAt(31 * kSpacing_m + 0.004, 1)};
  q.prior_P = {1.5, 0.5, 45.0};
  q.radius_m = 5.0;
  LocalizeOptions o;
  o.method = LocalizeMethod::kCorrelation;
  const LocalizeResult r = localize(db, q, o);
  EXPECT_EQ(r.record.line, 1);
  EXPECT_EQ(r.record.trace, 31);
  ASSERT_EQ(r.top.size(), 5u);
  expectRankedScores(r);
  EXPECT_EQ(r.searched, db.size());
}

TEST(Localizer, BadQueriesAreClearErrors) {
  const auto db = database(2, 40);
  LocalizeQuery q;
  q.descriptors = {fieldAt(0.5, 0)};
  q.prior_P = {500.0, 0.0, 45.0};  // far outside the map
  q.radius_m = 2.0;
  EXPECT_THROW(localize(db, q, {}), FormatError);
  q.prior_P = {1.0, 0.0, 45.0};
  q.descriptors = {std::vector<float>(kDim + 1, 0.1f)};
  EXPECT_THROW(localize(db, q, {}), ConfigError);
  q.descriptors.clear();
  EXPECT_THROW(localize(db, q, {}), ConfigError);
  q.descriptors = {fieldAt(0.5, 0), fieldAt(0.55, 0)};
  q.spacing_m = 0.0;  // a sequence without odometry
  EXPECT_THROW(localize(db, q, {}), ConfigError);
  auto other = db;
  for (auto& r : other) r.kind = "ncc-ascan/1 window_ns=30";
  q.spacing_m = 0.05;
  q.kind = "ncc-ascan/1 window_ns=20";
  EXPECT_THROW(localize(other, q, {}), ConfigError);
  q.kind.clear();
  q.alternatives = {{fieldAt(0.5, 0)}};  // one trace where the query has two
  EXPECT_THROW(localize(db, q, {}), ConfigError);
  q.alternatives = {{fieldAt(0.5, 0), std::vector<float>(kDim + 1, 0.1f)}};
  EXPECT_THROW(localize(db, q, {}), ConfigError);
}

TEST(Localizer, TheBestOfTheQuerysAlternativeDescriptionsWins) {
  const auto db = database(3, 60);
  LocalizeOptions o;
  o.method = LocalizeMethod::kCorrelation;
  LocalizeQuery q;
  Rng rng(3);
  std::vector<float> garbage(kDim);
  for (float& x : garbage) x = static_cast<float>(rng.normal());
  q.descriptors = {normalized(garbage)};  // a description that matches nothing
  q.prior_P = {1.0, 0.5, 45.0};
  q.radius_m = 5.0;
  const LocalizeResult alone = localize(db, q, o);
  q.alternatives = {{fieldAt(1.25, 1)}};  // the place's own description
  const LocalizeResult r = localize(db, q, o);
  EXPECT_NEAR(r.position_P.x(), 1.25, 1e-9);
  EXPECT_NEAR(r.position_P.y(), 0.5, 1e-9);
  EXPECT_GT(r.score, alone.score);
  EXPECT_EQ(r.scored, 2 * alone.scored);  // both descriptions scored every record
  // The runner-up is the best match at least distinct_m from the answer over both descriptions:
  // each record far enough away scored alone by each description.
  ASSERT_TRUE(r.runner_up_score.has_value());
  EXPECT_GE((r.runner_up_P - r.position_P).head<2>().norm(), o.distinct_m - 1e-9);
  double expected = -2.0;
  for (const auto& record : db) {
    if ((record.position_P - r.position_P).head<2>().norm() < o.distinct_m) continue;
    for (const auto& description : {q.descriptors, q.alternatives.front()}) {
      LocalizeQuery one = q;
      one.descriptors = description;
      one.alternatives.clear();
      expected = std::max(expected, localize({record}, one, o).score);
    }
  }
  EXPECT_NEAR(*r.runner_up_score, expected, 1e-9);
}

// The runner-up: the best match at least distinct_m from the answer. A place whose descriptors
// repeat elsewhere (a copy of line 1, 1 m beside it) has the copy as its runner-up, nearly level;
// a place found once has a clear margin over the rest.
TEST(Localizer, ARepeatedPlaceHasItsCopyAsTheRunnerUp) {
  auto db = database(3, 60);
  LocalizeQuery q;
  q.prior_P = {1.5, 0.5, 45.0};
  q.radius_m = 5.0;
  LocalizeOptions single;
  single.method = LocalizeMethod::kCorrelation;
  LocalizeOptions sequence;  // the default
  const auto describe = [&](int traces) {
    q.descriptors.clear();
    for (int k = 0; k < traces; ++k) q.descriptors.push_back(fieldAt((31 + k) * kSpacing_m, 1));
    q.spacing_m = kSpacing_m;
  };
  for (const LocalizeOptions& o : {single, sequence}) {
    describe(o.method == LocalizeMethod::kCorrelation ? 1 : 8);
    const LocalizeResult once = localize(db, q, o);
    EXPECT_NEAR(once.position_P.x(), 31 * kSpacing_m, 1e-6);
    ASSERT_TRUE(once.runner_up_score.has_value());
    EXPECT_GE((once.runner_up_P - once.position_P).head<2>().norm(), o.distinct_m - 1e-9);
    EXPECT_GT(once.score - *once.runner_up_score, 0.05) << "a unique place is distinct";
    EXPECT_FALSE(once.doubtful());
    auto repeated = db;
    for (const auto& r : db) {
      if (r.line != 1) continue;
      tiles::DescriptorRecord copy = r;
      copy.line = 7;
      copy.position_P.y() += 1.0;
      repeated.push_back(copy);
    }
    const LocalizeResult twice = localize(repeated, q, o);
    ASSERT_TRUE(twice.runner_up_score.has_value());
    EXPECT_NEAR(twice.score - *twice.runner_up_score, 0.0, 1e-6);
    EXPECT_NEAR(twice.runner_up_P.x(), 31 * kSpacing_m, 1e-6);
    EXPECT_NEAR(std::abs(twice.runner_up_P.y() - twice.position_P.y()), 1.0, 1e-6);
    EXPECT_TRUE(twice.doubtful() && twice.small_margin && !twice.low_score);
    // Nothing far enough away to be another place: no runner-up.
    LocalizeOptions wide = o;
    wide.distinct_m = 10.0;
    EXPECT_FALSE(localize(db, q, wide).runner_up_score.has_value());
  }
  LocalizeOptions bad;
  bad.distinct_m = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
}

/// `v` made zero-mean, orthogonal to every vector of `basis` (zero-mean unit vectors) and unit.
std::vector<float> orthonormal(std::vector<float> v, const std::vector<std::vector<float>>& basis) {
  v = normalized(v);
  for (const auto& b : basis) {
    double dot = 0;
    for (int k = 0; k < kDim; ++k) dot += double(v[k]) * b[k];
    for (int k = 0; k < kDim; ++k) v[k] = static_cast<float>(v[k] - dot * b[k]);
  }
  return normalized(v);
}

/// a * x + b * y (x, y orthonormal, a^2 + b^2 = 1: a unit vector whose correlation with x is a).
std::vector<float> mix(double a, const std::vector<float>& x, double b,
                       const std::vector<float>& y) {
  std::vector<float> out(kDim);
  for (int k = 0; k < kDim; ++k) out[k] = static_cast<float>(a * x[k] + b * y[k]);
  return out;
}

// An answer is doubtful when its score is below the floor (the scan matches nothing well) or its
// margin over the runner-up below the threshold (another place nearly as good). Vectors built
// with known correlations: the query correlates 0.3 or 0.9 with place A, 0 with place B, and
// place C is made to correlate 0.005 less than A does.
TEST(Localizer, ADoubtfulAnswerIsFlaggedByItsScoreOrItsMargin) {
  Rng rng(11);
  const auto random = [&] {
    std::vector<float> v(kDim);
    for (float& x : v) x = static_cast<float>(rng.normal());
    return v;
  };
  const std::vector<float> u = orthonormal(random(), {});
  const std::vector<float> w = orthonormal(random(), {u});
  const std::vector<float> z = orthonormal(random(), {u, w});
  const auto record = [](double x_m, std::vector<float> v, int trace) {
    tiles::DescriptorRecord r;
    r.position_P = {x_m, 0.0, 45.0};
    r.survey = "db";
    r.trace = trace;
    r.vector = std::move(v);
    return r;
  };
  LocalizeOptions o;
  o.method = LocalizeMethod::kCorrelation;
  o.max_lag = 0;  // correlations as built
  const DoubtThresholds doubt = doubtThresholds("", true);
  ASSERT_GT(doubt.score, 0.3);
  ASSERT_LT(doubt.score, 0.9);
  ASSERT_GT(doubt.margin, 0.005);
  LocalizeQuery q;
  q.prior_P = {2.0, 0.0, 45.0};
  q.radius_m = 5.0;
  std::vector<tiles::DescriptorRecord> db = {record(0.0, u, 0), record(2.0, z, 1)};
  q.descriptors = {mix(0.9, u, std::sqrt(1 - 0.81), w)};
  LocalizeResult r = localize(db, q, o);
  EXPECT_NEAR(r.score, 0.9, 1e-5);
  EXPECT_NEAR(*r.runner_up_score, 0.0, 1e-5);
  EXPECT_FALSE(r.doubtful());
  q.descriptors = {mix(0.3, u, std::sqrt(1 - 0.09), w)};  // A, but scoring low
  r = localize(db, q, o);
  EXPECT_EQ(r.record.trace, 0);
  EXPECT_NEAR(r.score, 0.3, 1e-5);
  EXPECT_TRUE(r.doubtful() && r.low_score && !r.small_margin);
  EXPECT_DOUBLE_EQ(r.doubt_thresholds.score, doubt.score);
  // C, 4 m away, correlates 0.295 with the query: the margin is 0.005.
  const std::vector<float> query = normalized(q.descriptors.front());
  db.push_back(record(4.0, mix(0.295, query, std::sqrt(1 - 0.295 * 0.295), z), 2));
  r = localize(db, q, o);
  EXPECT_EQ(r.record.trace, 0);
  EXPECT_NEAR(*r.runner_up_score, 0.295, 1e-5);
  EXPECT_NEAR(r.runner_up_P.x(), 4.0, 1e-9);
  EXPECT_TRUE(r.doubtful() && r.low_score && r.small_margin);
}

TEST(AscanDescriptor, UnitNormZeroMeanAndWindowChecks) {
  Radargram rg(400, 3, 0.05e-9);  // 20 ns
  rg.antenna().frequency_hz = 800e6;
  Rng rng(3);
  for (float& v : rg.data()) v = static_cast<float>(rng.normal());
  const auto d = correlationDescriptors(rg, 1e-9, {}, "line");
  ASSERT_EQ(d.vectors.size(), 3u);
  double sum = 0, norm = 0;
  for (float v : d.vectors[0]) {
    sum += v;
    norm += double(v) * v;
  }
  EXPECT_NEAR(sum, 0.0, 1e-4);
  EXPECT_NEAR(norm, 1.0, 1e-4);
  EXPECT_NEAR(bestCorrelation(d.vectors[1], d.vectors[1], 2), 1.0, 1e-5);
  EXPECT_NE(d.kind.find("window_ns=17.40"), std::string::npos) << d.kind;
  AscanDescriptorOptions long_window;
  long_window.window_ns = 40.0;
  EXPECT_THROW(correlationDescriptors(rg, 1e-9, long_window, "line"), FormatError);
}

TEST(LocalizationProtocol, ShippedNetVladAndTheBaselinesOnDrySand) {
  pipeline::LocalizationEvalOptions o;
  o.soil = "dry_sand";
  o.database = 300;
  o.queries = 40;
  o.seed = 3;  // an evaluation seed; NetVLAD trains on seeds 100 and up (tools/train_netvlad.sh)
  const pipeline::LocalizationEvalReport r = pipeline::evaluateLocalization(o);
  ASSERT_EQ(r.methods.size(), 4u);
  const auto& netvlad = r.methods.at("netvlad");
  const auto& correlation = r.methods.at("correlation");
  const auto& sequence = r.methods.at("sequence");
  const auto& netvlad_sequence = r.methods.at("netvlad_sequence");
  std::cout << "netvlad R@1 " << netvlad.recall_at_1 << ", correlation R@1 "
            << correlation.recall_at_1 << ", sequence R@1 " << sequence.recall_at_1
            << ", sequence median " << sequence.median_error_cm << " cm, netvlad sequence R@1 "
            << netvlad_sequence.recall_at_1 << ", median " << netvlad_sequence.median_error_cm
            << " cm\n";
  EXPECT_GE(netvlad.recall_at_1, kShippedNetVladRecallFloor);
  EXPECT_GE(correlation.recall_at_1, 0.8);
  EXPECT_GE(sequence.recall_at_1, 0.85);
  EXPECT_LE(sequence.median_error_cm, 5.0);  // the requirement
  EXPECT_GE(netvlad_sequence.recall_at_1, kShippedNetVladRecallFloor);
  EXPECT_LE(netvlad_sequence.median_error_cm, 5.0);
  // The paired comparison counts the same queries the recalls do.
  ASSERT_EQ(r.paired.size(), 6u);
  const pipeline::PairedComparison& c = r.paired.at("netvlad_vs_correlation");
  EXPECT_NEAR(netvlad.recall_at_1 - correlation.recall_at_1,
              double(c.first_only - c.second_only) / o.queries, 1e-12);
  EXPECT_GT(c.p_value, 0.0);
  // The doubts are counted over the same answers, a lower threshold flagging no more of them.
  for (const auto& [name, score] : r.methods) {
    const pipeline::DoubtCounts& d = score.doubts;
    EXPECT_EQ(d.right.count + d.near.count + d.far.count, o.queries) << name;
    EXPECT_NEAR(double(d.right.count) / o.queries, score.recall_at_1, 1e-12) << name;
    for (const pipeline::DoubtCounts::Answers* a : {&d.right, &d.near, &d.far}) {
      for (const std::vector<int>* below : {&a->margin_below, &a->score_below}) {
        for (std::size_t i = 1; i < below->size(); ++i)
          EXPECT_LE((*below)[i - 1], (*below)[i]) << name;
        EXPECT_LE(below->back(), a->count) << name;
      }
      EXPECT_LE(a->flagged, a->count) << name;
    }
  }
  EXPECT_LE(c.p_value, 1.0);
}

TEST(LocalizationProtocol, McNemarExactTest) {
  // Ten discordant queries all one way: 2 / 2^10.
  EXPECT_NEAR(pipeline::mcNemar(10, 0).p_value, 2.0 / 1024.0, 1e-12);
  EXPECT_NEAR(pipeline::mcNemar(0, 10).p_value, 2.0 / 1024.0, 1e-12);
  EXPECT_DOUBLE_EQ(pipeline::mcNemar(5, 5).p_value, 1.0);
  EXPECT_DOUBLE_EQ(pipeline::mcNemar(0, 0).p_value, 1.0);
  // 3 against 9: 2 * P(X <= 3), X ~ Bin(12, 1/2) = 2 * 299 / 4096.
  EXPECT_NEAR(pipeline::mcNemar(3, 9).p_value, 2.0 * 299.0 / 4096.0, 1e-12);
  // Large counts stay finite: 450 against 550.
  EXPECT_NEAR(pipeline::mcNemar(450, 550).p_value, 0.0017305, 1e-6);
}

TEST(LocalizationProtocol, ScenesArePooledByMeansAndSummedSplits) {
  const auto scene = [](std::uint64_t seed, double netvlad, double correlation, int a, int b) {
    pipeline::LocalizationEvalReport r;
    r.soil = "wet_clay";
    r.seed = seed;
    r.queries = 100;
    r.methods["netvlad"].recall_at_1 = netvlad;
    r.methods["netvlad"].median_error_cm = 0.5 * seed;
    r.methods["correlation"].recall_at_1 = correlation;
    r.paired["netvlad_vs_correlation"] = pipeline::mcNemar(a, b);
    // One right answer scoring 0.85 with a margin of 0.004 (flagged), one far wrong one scoring
    // 0.35 without a runner-up, per scene.
    LocalizeResult right, far;
    right.score = 0.85;
    right.runner_up_score = 0.846;
    right.small_margin = true;
    far.score = 0.35;
    r.methods["netvlad"].doubts.add(pipeline::AnswerKind::kRight, right);
    r.methods["netvlad"].doubts.add(pipeline::AnswerKind::kFar, far);
    return r;
  };
  const pipeline::PooledLocalizationReport p =
      pipeline::poolLocalizationReports({scene(1, 0.9, 0.8, 12, 2), scene(2, 0.7, 0.8, 3, 13)});
  EXPECT_EQ(p.soil, "wet_clay");
  ASSERT_EQ(p.scenes.size(), 2u);
  EXPECT_NEAR(p.methods.at("netvlad").recall_at_1, 0.8, 1e-12);
  EXPECT_NEAR(p.methods.at("netvlad").worst_recall_at_1, 0.7, 1e-12);
  EXPECT_EQ(p.methods.at("netvlad").worst_seed, 2u);
  EXPECT_NEAR(p.methods.at("netvlad").worst_median_error_cm, 1.0, 1e-12);
  const pipeline::PairedComparison& c = p.paired.at("netvlad_vs_correlation");
  EXPECT_EQ(c.first_only, 15);
  EXPECT_EQ(c.second_only, 15);
  EXPECT_DOUBLE_EQ(c.p_value, 1.0);
  const pipeline::DoubtCounts& d = p.methods.at("netvlad").doubts;
  EXPECT_EQ(d.right.count, 2);
  EXPECT_EQ(d.right.flagged, 2);
  EXPECT_EQ(d.far.count, 2);
  EXPECT_EQ(d.near.count, 0);
  EXPECT_EQ(d.right.margin_below, (std::vector<int>{0, 0, 2, 2, 2, 2, 2, 2}));  // 0.004 < 0.005
  EXPECT_EQ(d.right.score_below, (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 2}));   // 0.85 < 0.9
  EXPECT_EQ(d.far.margin_below, (std::vector<int>(8, 0)));  // no runner-up: never below
  EXPECT_EQ(d.far.score_below, (std::vector<int>{0, 0, 2, 2, 2, 2, 2, 2}));  // 0.35 < 0.4
  EXPECT_EQ(
      p.toJson().at("methods").at("netvlad").at("doubts").at("right").at("margin_below").at(2), 2);
  EXPECT_EQ(p.toJson().at("seeds"), nlohmann::json::array({1, 2}));
  // Scenes of another soil, or none, are not pooled.
  auto other = scene(3, 0.9, 0.9, 0, 0);
  other.soil = "dry_sand";
  EXPECT_THROW(pipeline::poolLocalizationReports({scene(1, 0.9, 0.8, 1, 1), other}), ConfigError);
  EXPECT_THROW(pipeline::poolLocalizationReports({}), ConfigError);
}

TEST(NetVladTraining, LossFallsInAFewSteps) {
  pipeline::NetVladDataOptions d;
  d.soils = {"wet_sand"};
  d.traces_per_scene = 200;
  d.seed = 77;
  d.work = gprmap::testing::processTempFolder("gprmap_netvlad_smoke");
  const NetVladTrainingSet set = pipeline::netVladTrainingSet(d);
  ASSERT_EQ(set.anchors.size(), 200u);
  NetVladTrainingOptions o;
  o.steps = 40;
  o.batch = 24;
  o.output = d.work / "w.pt";
  const NetVladTrainingReport r = trainNetVlad(set, o);
  EXPECT_LT(r.last_loss, r.first_loss);
  const NetVladDescriptor trained(o.output);
  Radargram rg(400, 2, 0.05e-9);
  Rng rng(1);
  for (float& v : rg.data()) v = static_cast<float>(rng.normal());
  const AscanDescriptors described = trained.describe(rg, 0.5e-9, "noise");
  ASSERT_EQ(described.vectors.size(), 2u);
  double norm = 0.0;
  for (float v : described.vectors[0]) norm += double(v) * v;
  EXPECT_NEAR(norm, 1.0, 1e-4);
  EXPECT_EQ(described.kind.rfind("netvlad/2", 0), 0u);
  // The kind names the weights: the shipped network's descriptors are not comparable to these.
  EXPECT_NE(described.kind.find(" weights=crc32:"), std::string::npos) << described.kind;
  EXPECT_NE(NetVladDescriptor().describe(rg, 0.5e-9, "noise").kind, described.kind);
  std::filesystem::remove_all(d.work);
}

TEST(NetVladTraining, ImpossibleOptionsAreConfigErrors) {
  NetVladTrainingOptions o;
  o.output = "w.pt";
  EXPECT_NO_THROW(o.validate());
  o.max_time_shift_ns = 2.0;  // beyond the image's gate: the image would start before the data
  EXPECT_THROW(o.validate(), ConfigError);
  o.max_time_shift_ns = -0.1;
  EXPECT_THROW(o.validate(), ConfigError);
  o.max_time_shift_ns = 0.5;
  o.run_length = o.batch + 1;
  EXPECT_THROW(o.validate(), ConfigError);
}

TEST(NetVladTraining, MissingOrForeignWeightsAreOneLineErrors) {
  EXPECT_THROW(NetVladDescriptor("/nonexistent/netvlad.pt"), IoError);
  EXPECT_THROW(NetVladDescriptor(std::filesystem::path(GPRMAP_SOURCE_DIR) / "models" / "parnet.pt"),
               FormatError);
}

}  // namespace
}  // namespace gprmap::localize
