// Completion: the sparse clouds the method makes, the metrics, the primitive baseline, GPRNet's
// shipped weights on held-out scenes, its training, and bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "gprmap/complete/corroboration.h"
#include "gprmap/complete/evaluation.h"
#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/gprnet_training.h"
#include "gprmap/complete/metrics.h"
#include "gprmap/complete/primitives.h"
#include "gprmap/complete/sparse_synthesis.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"

namespace gprmap::complete {
namespace {

namespace fs = std::filesystem;

sim::Scene sceneFromJson(const char* text) {
  return sim::Scene::fromJson(nlohmann::json::parse(text), "test scene");
}

/// Two steel pipes along y, 0.30 m apart (centres), tops 0.40 m deep, radius 5 cm.
sim::Scene twoParallelPipes() {
  return sceneFromJson(R"({
    "name": "two parallel pipes", "extent": {"x_m": 3.0, "y_m": 3.0, "depth_m": 1.5},
    "ground": {"type": "flat"}, "soil": {"preset": "dry_sand"},
    "objects": [
      {"id": "a", "class": "pipe", "shape": "cylinder", "p1_m": [1.35, 0.1, -0.45], "p2_m": [1.35, 2.9, -0.45],
       "radius_m": 0.05, "material": "steel"},
      {"id": "b", "class": "pipe", "shape": "cylinder", "p1_m": [1.65, 0.1, -0.45], "p2_m": [1.65, 2.9, -0.45],
       "radius_m": 0.05, "material": "steel"}]})");
}

SparseSynthesisOptions perfectDetector(double spacing) {
  SparseSynthesisOptions o;
  o.line_spacing_min_m = o.line_spacing_max_m = spacing;
  o.detection_probability = 1.0;
  o.along_sigma_m = o.depth_sigma_m = o.depth_scale_sigma = 0.0;
  o.false_detections_per_m2 = 0.0;
  return o;
}

/// Apexes of a flat-ground scene (ground at z = 0).
std::vector<SparseApex> apexes(const std::vector<io::LabelledPoint>& points) {
  std::vector<SparseApex> out;
  for (const auto& p : points) out.push_back({p.position_m.cast<double>(), -p.position_m.z()});
  return out;
}

SparseApex at(double x, double y, double z) { return {Eigen::Vector3d(x, y, z), -z}; }

TEST(SparseSynthesis, ApexesAreTheTopsOfThePipesUnderEachCrossingLine) {
  const sim::Scene scene = twoParallelPipes();
  Rng rng(3);
  const auto sparse = synthesizeSparseApexes(scene, perfectDetector(0.25), rng);
  ASSERT_GE(sparse.size(), 12u);  // ~10 lines cross each pipe (the grid's heading is random)
  int per_pipe[2] = {0, 0};
  for (const auto& p : sparse) {
    ASSERT_GE(p.instance, 0) << "no false detections were asked for";
    ++per_pipe[p.instance];
    EXPECT_EQ(p.class_id, classId("pipe"));
    EXPECT_NEAR(p.position_m.z(), -0.40, 0.002);  // the top: centre -0.45 + radius 0.05
    EXPECT_NEAR(p.position_m.x(), p.instance == 0 ? 1.35 : 1.65, 0.002);
  }
  EXPECT_GE(per_pipe[0], 6);
  EXPECT_GE(per_pipe[1], 6);
}

TEST(SparseSynthesis, DetectorModelDropsJittersAndAddsFalseDetections) {
  const sim::Scene scene = twoParallelPipes();
  SparseSynthesisOptions noisy = perfectDetector(0.25);
  noisy.detection_probability = 0.5;
  noisy.depth_scale_sigma = 0.1;
  noisy.false_detections_per_m2 = 2.0;
  Rng a(5), b(5);
  const auto perfect = synthesizeSparseApexes(scene, perfectDetector(0.25), a);
  const auto degraded = synthesizeSparseApexes(scene, noisy, b);
  int kept = 0, false_detections = 0;
  double max_dz = 0.0;
  for (const auto& p : degraded) {
    if (p.instance < 0) {
      ++false_detections;
      EXPECT_EQ(p.class_id, 0);
      continue;
    }
    ++kept;
    max_dz = std::max(max_dz, std::fabs(p.position_m.z() + 0.40));
  }
  EXPECT_LT(kept, static_cast<int>(perfect.size()));
  EXPECT_GT(kept, 0);
  EXPECT_GT(false_detections, 3);  // 2 per m2 over 6.76 m2
  EXPECT_GT(max_dz, 0.01);         // 10 % of 0.4 m depth scale error
}

TEST(SparseSynthesis, ExamplesAreReproducibleAndDataSetsRoundTrip) {
  CompletionExampleOptions o;
  const auto expectSamePoints = [](const std::vector<io::LabelledPoint>& x,
                                   const std::vector<io::LabelledPoint>& y, const char* what) {
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_EQ(x[i].position_m, y[i].position_m) << what << " " << i;
      ASSERT_EQ(x[i].class_id, y[i].class_id) << what << " " << i;
      ASSERT_EQ(x[i].instance, y[i].instance) << what << " " << i;
    }
  };
  const CompletionExample a = makeCompletionExample(42, o), b = makeCompletionExample(42, o);
  ASSERT_FALSE(a.sparse.empty());
  expectSamePoints(a.sparse, b.sparse, "sparse, same seed");
  expectSamePoints(a.dense, b.dense, "dense, same seed");
  const fs::path dir = fs::temp_directory_path() / "gprmap_test_completion_set";
  fs::remove_all(dir);
  writeCompletionDataset(dir, 7, 2, o);
  const auto read = readCompletionDataset(dir);
  ASSERT_EQ(read.size(), 2u);
  // The files hold what the seed makes: positions (float32 in the PLY, as in memory), classes and
  // instances, point by point.
  const CompletionExample again = makeCompletionExample(7000, o);
  expectSamePoints(read[0].sparse, again.sparse, "sparse, read back");
  expectSamePoints(read[0].dense, again.dense, "dense, read back");
  EXPECT_THROW(readCompletionDataset(dir / "scene_0000" / "nothing"), IoError);
  fs::remove_all(dir);
}

TEST(CompletionMetrics, KnownDistancesAndClasses) {
  std::vector<io::LabelledPoint> truth;
  DenseCloud same, shifted;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(0.02 * i, 0.0, -0.5);
    truth.push_back({p.cast<float>(), 1, 1.0f, 0});
    same.add(p, 1, 1.0f);
    shifted.add(p + Eigen::Vector3d(0.0, 0.01, 0.0), 2, 1.0f);  // 1 cm off, wrong class
  }
  const auto m0 = completionMetrics(same, truth, {}, 0.02, true);
  EXPECT_NEAR(m0.all.cd_l2_cm2, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(m0.all.f_score, 1.0);
  EXPECT_DOUBLE_EQ(*m0.all.miou, 1.0);
  const auto m1 = completionMetrics(shifted, truth, {}, 0.02, true);
  EXPECT_NEAR(m1.all.pred_gt_cm2, 1.0, 1e-3);
  EXPECT_NEAR(m1.all.gt_pred_cm2, 1.0, 1e-3);
  EXPECT_NEAR(m1.all.cd_l2_cm2, 2.0, 2e-3);
  EXPECT_DOUBLE_EQ(m1.all.f_score, 1.0);
  EXPECT_DOUBLE_EQ(*m1.all.miou, 0.0);  // every point of class 2 where class 1 is
  EXPECT_DOUBLE_EQ(completionMetrics(shifted, truth, {}, 0.005, true).all.f_score, 0.0);
  // Missing region: with an input point at the first truth point, the rest (> 10 cm) is missing.
  const auto m2 = completionMetrics(same, truth, {Eigen::Vector3d(0.001, 0, -0.5)}, 0.02, true);
  EXPECT_EQ(m2.missing.truth, 50u - 6u);  // 0, 2, ..., 10 cm are within 10 cm of x = 1 mm
  // An empty prediction scores nothing and never crashes.
  const auto m3 = completionMetrics(DenseCloud{}, truth, {}, 0.02, true);
  EXPECT_DOUBLE_EQ(m3.all.f_score, 0.0);
  EXPECT_TRUE(std::isnan(m3.all.cd_l2_cm2));
}

TEST(CompletionMetrics, CountObjectsSeparatesTwoLinesThirtyCentimetresApart) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) {
    points.emplace_back(0.0, 0.02 * i, 0.0);
    points.emplace_back(0.30, 0.02 * i, 0.0);
  }
  EXPECT_EQ(countObjects(points, 0.05), 2);
  EXPECT_EQ(countObjects(points, 0.35), 1);
  EXPECT_EQ(countObjects({}, 0.05), 0);
}

TEST(DenseCloud, NearestApexOfEveryPointInProjectedCoordinates) {
  // Projected-CRS magnitudes: the k-d tree must keep the millimetres.
  const Eigen::Vector3d base(594000.0, 5763000.0, 44.0);
  const std::vector<SparseApex> apexes = {{base, 0.4},
                                          {base + Eigen::Vector3d(0.004, 0.0, 0.0), 0.4},
                                          {base + Eigen::Vector3d(2.0, 1.0, -0.3), 0.7}};
  DenseCloud dense;
  dense.add(base + Eigen::Vector3d(0.0011, 0.0, 0.0), 1, 1.0f);  // 1.1 mm from the first
  dense.add(base + Eigen::Vector3d(0.0029, 0.0, 0.0), 1, 1.0f);  // 1.1 mm from the second
  dense.add(base + Eigen::Vector3d(1.9, 1.1, -0.25), 2, 1.0f);   // beside the third
  EXPECT_EQ(nearestApex(dense, apexes), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(nearestApex(dense, {}).empty());
  EXPECT_TRUE(nearestApex(DenseCloud{}, apexes).empty());
}

TEST(Corroboration, AnApexAloneIsOneWithNoOtherWithinTheRadius) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::Vector3d> points = {
      {0.0, 0.0, -0.4},  {0.25, 0.0, -0.4},  // neighbours on one pipe
      {2.0, 2.0, -0.5},                      // alone: the nearest is 2.4 m away
      {2.0, 2.55, -0.5},                     // 0.55 m from it: corroborates it at 0.6 m
      {nan, 0.0, 0.0},                       // not a point
      {5.0, 5.0, -1.0},  {5.0, 5.0, -1.0}};  // two at one place corroborate each other
  const std::vector<bool> alone = uncorroboratedPoints(points, 0.6);
  EXPECT_EQ(alone, (std::vector<bool>{false, false, false, false, false, false, false}));
  const std::vector<bool> at_half = uncorroboratedPoints(points, 0.5);
  EXPECT_EQ(at_half, (std::vector<bool>{false, false, true, true, false, false, false}));
  EXPECT_EQ(uncorroboratedPoints(points, 0.0), std::vector<bool>(points.size(), false));
  EXPECT_EQ(uncorroboratedPoints({Eigen::Vector3d(1.0, 2.0, 3.0)}, 0.6), std::vector<bool>{true});
  // Far from the origin (UTM-sized coordinates) the cells still find the neighbour.
  const Eigen::Vector3d far(512345.6, 5412345.6, 320.0);
  EXPECT_EQ(uncorroboratedPoints({far, far + Eigen::Vector3d(0.59, 0.0, 0.0)}, 0.6),
            (std::vector<bool>{false, false}));
}

TEST(Primitives, ApexesAlongALineBecomeAPipeAndALoneApexAStone) {
  std::vector<SparseApex> sparse;
  for (int i = 0; i < 8; ++i) sparse.push_back(at(1.0, 0.2 + 0.25 * i, -0.40));
  sparse.push_back(at(2.5, 1.0, -0.30));
  sparse.push_back(at(2.5, 1.3, -0.32));  // a stone two lines saw
  sparse.push_back(at(0.3, 2.4, -0.70));  // an apex alone (1.0 m from the pipe's last)
  const DenseCloud dense = completeWithPrimitives(sparse);
  ASSERT_GT(dense.size(), 500u);
  int pipe = 0, stone = 0, alone = 0;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const Eigen::Vector3d& p = dense.positions[i];
    if (dense.class_id[i] == classId("pipe")) {
      ++pipe;
      // On a 6 cm cylinder whose top is the apex line.
      EXPECT_NEAR(std::hypot(p.x() - 1.0, p.z() + 0.46), 0.06, 1e-6);
      EXPECT_GE(p.y(), 0.2 - 1e-6);
      EXPECT_LE(p.y(), 1.95 + 1e-6);
      continue;
    }
    EXPECT_EQ(dense.class_id[i], classId("stone"));
    if (p.y() < 2.0) {
      // 6 cm spheres whose tops are the two corroborated apexes.
      ++stone;
      const double d = std::min((p - Eigen::Vector3d(2.5, 1.0, -0.36)).norm(),
                                (p - Eigen::Vector3d(2.5, 1.3, -0.38)).norm());
      EXPECT_NEAR(d, 0.06, 1e-6);
    } else {
      // The lone apex's sphere reaches only kUncorroboratedExtent_m below it.
      ++alone;
      EXPECT_NEAR((p - Eigen::Vector3d(0.3, 2.4, -0.725)).norm(), 0.025, 1e-6);
    }
  }
  EXPECT_GT(pipe, 400);
  EXPECT_GT(stone, 40);
  EXPECT_GT(alone, 3);
  // Without the rule the lone apex is a 6 cm stone like the others.
  PrimitiveOptions every_apex;
  every_apex.corroboration_radius_m = 0.0;
  const DenseCloud without = completeWithPrimitives(sparse, every_apex);
  int lone_points = 0;
  for (const auto& p : without.positions)
    if (p.y() > 2.0) {
      ++lone_points;
      EXPECT_NEAR((p - Eigen::Vector3d(0.3, 2.4, -0.76)).norm(), 0.06, 1e-6);
    }
  EXPECT_GT(lone_points, 4 * alone);
  EXPECT_EQ(completeWithPrimitives({}).size(), 0u);
}

// ---- GPRNet, shipped weights ----

std::vector<CompletionExample> heldOut(int count) {
  std::vector<CompletionExample> out;
  CompletionExampleOptions o;
  for (int i = 0; i < count; ++i)
    out.push_back(makeCompletionExample(901000 + static_cast<std::uint64_t>(i), o));
  return out;
}

// Measured with the shipped weights on these 8 scenes (2026-12-21, models/gprnet.md): GPRNet CD
// 143 cm2 (gt->pred 54), F 0.273 at 2 cm, mIoU 0.31; the primitives CD 264 (98), F 0.262; the
// sparse input CD 477 (277), F 0.012 (the weights before: CD 159 (82), F 0.273, mIoU 0.38).
TEST(GprNet, ShippedWeightsOnHeldOutScenes) {
  CompletionEvalOptions o;
  o.networks = {{"gprnet", defaultGprNetWeights()}};
  const CompletionEvaluation e = evaluateCompletion(heldOut(8), o);
  ASSERT_EQ(e.methods.size(), 3u);
  const CloudMetrics& net = e.methods[0].mean.all;
  const CloudMetrics& primitives = e.methods[1].mean.all;
  const CloudMetrics& sparse = e.methods[2].mean.all;
  std::printf(
      "gprnet CD %.1f (gt-pred %.1f) F %.3f mIoU %.2f | primitives CD %.1f (gt-pred %.1f) F %.3f | "
      "sparse CD %.1f (gt-pred %.1f) F %.3f\n",
      net.cd_l2_cm2, net.gt_pred_cm2, net.f_score, net.miou.value_or(-1), primitives.cd_l2_cm2,
      primitives.gt_pred_cm2, primitives.f_score, sparse.cd_l2_cm2, sparse.gt_pred_cm2,
      sparse.f_score);
  EXPECT_LT(net.cd_l2_cm2, 200.0);
  EXPECT_LT(net.cd_l2_cm2, primitives.cd_l2_cm2);
  EXPECT_LT(net.pred_gt_cm2, primitives.pred_gt_cm2);
  EXPECT_GT(net.f_score, 0.25);
  EXPECT_GT(net.f_score, primitives.f_score);  // at 2 cm
  EXPECT_GT(*net.miou, 0.3);
  EXPECT_LT(net.gt_pred_cm2, primitives.gt_pred_cm2);  // completes more of the truth
  EXPECT_LT(net.gt_pred_cm2, sparse.gt_pred_cm2);
  EXPECT_GT(net.f_score, sparse.f_score);
}

/// Pipe points of a completion, and how many lie in the 10 cm between two pipes' surfaces.
struct PipeSplit {
  std::vector<Eigen::Vector3d> points;
  int between = 0;
};
PipeSplit pipePoints(const DenseCloud& dense) {
  PipeSplit out;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (dense.class_id[i] != classId("pipe")) continue;
    out.points.push_back(dense.positions[i]);
    out.between += dense.positions[i].x() > 1.45 && dense.positions[i].x() < 1.55;
  }
  return out;
}

/// Longest run of 5 cm bins along a pipe (between its first and last apex) without a point near it.
int longestGap_bins(const std::vector<SparseApex>& sparse,
                    const std::vector<Eigen::Vector3d>& points, double x) {
  double lo = 1e9, hi = -1e9;
  for (const auto& a : sparse)
    if (std::fabs(a.position.x() - x) < 0.05)
      lo = std::min(lo, a.position.y()), hi = std::max(hi, a.position.y());
  std::vector<int> covered(static_cast<std::size_t>((hi - lo) / 0.05) + 1, 0);
  for (const auto& p : points)
    if (std::fabs(p.x() - x) < 0.1 && p.y() >= lo && p.y() <= hi)
      covered[static_cast<std::size_t>((p.y() - lo) / 0.05)] = 1;
  int gap = 0, longest = 0;
  for (int c : covered) gap = c ? 0 : gap + 1, longest = std::max(longest, gap);
  return longest;
}

// Two parallel pipes 30 cm apart stay two objects, each one continuous cylinder between the
// first and the last line that crosses it, wherever the scene lies on the grid of output cells
// (kCell_m). GPRNet sees no radius and imagines wider pipes whose flanks would meet midway
// (692 of 2862 points there before clearGapsBetweenLines); with whole cores as cells the pipe
// nearer a core's edge came out beside its apexes and in several pieces (models/gprnet.md).
TEST(GprNet, TwoParallelPipesThirtyCentimetresApart) {
  const sim::Scene scene = twoParallelPipes();
  Rng rng(11);
  const auto sparse = apexes(synthesizeSparseApexes(scene, perfectDetector(0.25), rng));
  const PipeSplit primitive = pipePoints(completeWithPrimitives(sparse));
  EXPECT_EQ(countObjects(primitive.points, 0.06, 20), 2);
  EXPECT_EQ(primitive.between, 0);
  for (double x : {1.35, 1.65}) EXPECT_EQ(longestGap_bins(sparse, primitive.points, x), 0);

  const GprNet gprnet;
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.13),
                                       Eigen::Vector2d(0.15, 0.0), Eigen::Vector2d(0.05, 0.07)}) {
    std::vector<SparseApex> moved = sparse;
    for (SparseApex& a : moved) a.position.head<2>() += shift;
    DenseCloud dense = gprnet.complete(moved);
    for (Eigen::Vector3d& p : dense.positions) p.head<2>() -= shift;
    const PipeSplit net = pipePoints(dense);
    SCOPED_TRACE(testing::Message() << "scene moved by " << shift.transpose());
    ASSERT_GT(net.points.size(), 1000u);
    EXPECT_EQ(countObjects(net.points, 0.06, 20), 2);
    EXPECT_EQ(countObjects(net.points, 0.10, 20), 2);
    EXPECT_LT(net.between, static_cast<int>(net.points.size()) / 200);
    for (double x : {1.35, 1.65}) {
      int near = 0;
      for (const auto& p : net.points) near += std::fabs(p.x() - x) < 0.1;
      EXPECT_GT(near, 500) << "pipe at x = " << x;
      EXPECT_EQ(longestGap_bins(sparse, net.points, x), 0) << "pipe at x = " << x;
    }
  }
}

TEST(GprNet, APartWithItsContextGivesTheWholeScenesPointsThere) {
  const GprNet net;
  const std::vector<SparseApex> all = sparseApexes(heldOut(1).front());
  const double cut = 12 * kCell_m;  // a cell boundary, mid-scene
  std::vector<SparseApex> part;
  for (const auto& a : all)
    if (a.position.x() < cut + kCompletionReach_m) part.push_back(a);
  ASSERT_LT(part.size(), all.size());
  auto leftOf = [&](const DenseCloud& c) {
    std::vector<std::array<double, 4>> out;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.positions[i].x() < cut)
        out.push_back(
            {c.positions[i].x(), c.positions[i].y(), c.positions[i].z(), double(c.class_id[i])});
    return out;
  };
  const auto whole = leftOf(net.complete(all)), alone = leftOf(net.complete(part));
  ASSERT_GT(whole.size(), 100u);
  ASSERT_EQ(whole.size(), alone.size());
  // The same points up to float32 rounding (a micrometre: the network's batches differ in size,
  // and BLAS kernels may sum in another order for another batch), and the same classes. Matched
  // by nearest point, not by sorted order: two points with x a rounding apart may swap places.
  for (const auto& w : whole) {
    double best = 1e300;
    double best_class = -1;
    for (const auto& a : alone) {
      const double d = std::hypot(w[0] - a[0], w[1] - a[1], w[2] - a[2]);
      if (d < best) best = d, best_class = a[3];
    }
    EXPECT_LT(best, 1e-6);
    EXPECT_EQ(w[3], best_class);
  }
}

TEST(GprNet, BadInputGivesEmptyOrSensibleResults) {
  const GprNet net;
  EXPECT_EQ(net.complete({}).size(), 0u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(net.complete({at(nan, 0.0, -0.5)}).size(), 0u);
  EXPECT_EQ(net.complete({{Eigen::Vector3d(1.0, 1.0, -0.4), nan}}).size(), 0u);
  // A single apex is uncorroborated: its completion stays within kUncorroboratedExtent_m of it;
  // without the rule it reaches the support radius.
  const DenseCloud one = net.complete({at(1.0, 1.0, -0.4)});
  ASSERT_GT(one.size(), 0u);
  for (const auto& p : one.positions)
    EXPECT_LT((p - Eigen::Vector3d(1.0, 1.0, -0.4)).norm(), kUncorroboratedExtent_m + 1e-9);
  const DenseCloud unruled = net.complete({at(1.0, 1.0, -0.4)}, kSupportRadius_m, 0.0);
  double reach = 0.0;
  for (const auto& p : unruled.positions)
    reach = std::max(reach, (p - Eigen::Vector3d(1.0, 1.0, -0.4)).norm());
  EXPECT_GT(unruled.size(), one.size());
  EXPECT_GT(reach, 2 * kUncorroboratedExtent_m);
  EXPECT_LT(reach, kSupportRadius_m + kDenseVoxel_m);
  // Far from the scene frame's origin (UTM-sized coordinates): points stay near their input.
  const Eigen::Vector3d far(512345.6, 5412345.6, 320.0);
  std::vector<SparseApex> line;
  for (int i = 0; i < 6; ++i) line.push_back({far + Eigen::Vector3d(0.0, 0.25 * i, -0.4), 0.4});
  line.push_back(at(nan, nan, nan));
  const DenseCloud dense = net.complete(line);
  ASSERT_GT(dense.size(), 0u);
  for (const auto& p : dense.positions) EXPECT_LT((p - far).norm(), 2.5);
}

TEST(GprNet, MissingOrForeignWeightsAreOneLineErrors) {
  EXPECT_THROW(GprNet("/nonexistent/gprnet.pt"), IoError);
  const fs::path junk = fs::temp_directory_path() / "gprmap_test_junk.pt";
  { std::ofstream(junk) << "not a network"; }
  EXPECT_THROW(GprNet{junk}, FormatError);
  fs::remove(junk);
  // Weights of another network (NetVLAD's) are refused at load, not inside a forward pass.
  EXPECT_THROW(GprNet(fs::path(GPRMAP_SOURCE_DIR) / "models" / "netvlad.pt"), FormatError);
  EXPECT_THROW(variantFromName("pointnet"), ConfigError);
}

TEST(GprNetTraining, LossFallsInAShortRun) {
  for (ChamferLoss loss : {ChamferLoss::kSquared, ChamferLoss::kDistance}) {
    SCOPED_TRACE(chamferLossName(loss));
    GprNetTrainingOptions o;
    o.scenes = 12;
    o.steps = 40;
    o.batch = 8;
    o.learning_rate = 2e-3;
    o.chamfer_loss = loss;
    o.output = fs::temp_directory_path() / "gprmap_test_gprnet.pt";
    const GprNetTrainingReport r = trainGprNet(o, [](const std::string&) {});
    EXPECT_EQ(r.steps, 40);
    EXPECT_LT(r.last_loss, r.first_loss);
    const GprNet trained(o.output);  // the written weights load back
    EXPECT_EQ(trained.variant(), GprNetVariant::kFull);
    fs::remove(o.output);
    o.steps = 0;
    EXPECT_THROW(trainGprNet(o, [](const std::string&) {}), ConfigError);
  }
  EXPECT_EQ(chamferLossFromName("l1"), ChamferLoss::kDistance);
  EXPECT_THROW(chamferLossFromName("l3"), ConfigError);
}

}  // namespace
}  // namespace gprmap::complete
