// The main job on a simulated survey of examples/scenes/street_crossing.json (a steel main, a
// water-filled PVC pipe and a power cable, four lines across them): the store's pipe cells
// against the true pipe tops (without completion), the completed cells against the objects'
// surfaces, every object present with its class, re-runs, bad input.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <vector>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "../support/silent_line.h"
#include "../support/temp_folder.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/localize/localizer.h"
#include "gprmap/pipeline/run_survey.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"

namespace gprmap::pipeline {
namespace {

namespace fs = std::filesystem;
const fs::path kExamples = fs::path(GPRMAP_SOURCE_DIR) / "examples";
// The oracle's points are exact, so only the 2 cm cells (a centre is at most 1.7 cm from its
// point) and the rough ground (4 mm rms) separate them from the truth.
constexpr double kOracleTolerance_m = 0.02;
// The map made by the classical detector, depths at the survey's velocity (pooled over the four
// lines' fits): measured 4.3 cm median from the tops (each line's own velocity, 12 % fast where
// only the steel main's oblique hyperbola sets it: 4-7 cm). The 5 cm.
constexpr double kDetectorMedianTolerance_m = 0.05;
// Completed cells (GPRNet on the oracle's apexes) against the true object surfaces: measured
// with the shipped weights (2026-12-21) medians 1.9 (main), 1.8 (PVC) and 2.5 cm (cable, 1.5 cm
// radius) for the 965-1017 cells within 10 cm of each (the weights before: 1.9, 2.1, 4.5 cm).
constexpr double kCompletedSurfaceMedian_m = 0.05;

struct Fixture {
  sim::Scene scene;
  sim::SurveyPlan plan;
  fs::path survey;
};

const Fixture& streetCrossingSurvey() {
  static const Fixture f = [] {
    Fixture x;
    x.scene = sim::Scene::load(kExamples / "scenes" / "street_crossing.json");
    nlohmann::json plan_json;
    std::ifstream(kExamples / "surveys" / "street_crossing_grid.json") >> plan_json;
    x.plan = sim::SurveyPlan::fromJson(plan_json, x.scene, "street_crossing_grid.json");
    x.survey = gprmap::testing::processTempFolder("gprmap_street_grid");
    sim::SurveySimulationOptions o;
    o.mode = sim::SurveySimulationOptions::Mode::kFast;
    sim::simulateSurvey(x.scene, x.plan, plan_json, x.survey, o);
    return x;
  }();
  return f;
}

/// The top line of a cylinder (its axis raised by the radius), sampled every 5 mm, in the store's
/// CRS through the plan's georeference.
std::vector<Eigen::Vector3d> topLine(const ProjectedCrs& crs, const sim::SurveyPlan& plan,
                                     const sim::SceneObject& o) {
  std::vector<Eigen::Vector3d> out;
  const double length = (o.p2_m - o.p1_m).norm();
  for (double s = 0.0; s <= length; s += 0.005) {
    const Eigen::Vector3d axis = o.p1_m + (o.p2_m - o.p1_m) * (s / length);
    out.push_back(crs.toProjected(plan.toGeodetic(axis + Eigen::Vector3d(0, 0, o.radius_m))));
  }
  return out;
}

double distanceTo(const std::vector<Eigen::Vector3d>& line, const Eigen::Vector3d& p) {
  double best = 1e30;
  for (const Eigen::Vector3d& q : line) best = std::min(best, (q - p).norm());
  return best;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

struct MapCheck {
  std::vector<double> pipe_errors_m;           ///< every pipe cell to the nearest pipe top
  std::map<std::string, bool> object_present;  ///< a cell of the object's class near its top
};

MapCheck checkMap(const tiles::TileStore& store, const Fixture& f, double present_within_m) {
  MapCheck m;
  std::vector<std::vector<Eigen::Vector3d>> tops;
  for (const sim::SceneObject& o : f.scene.objects)
    tops.push_back(topLine(store.options().crs, f.plan, o));
  for (const tiles::Cell& c : store.cellsOfClass(classId("pipe"))) {
    double best = 1e30;
    for (std::size_t k = 0; k < tops.size(); ++k)
      if (f.scene.objects[k].class_id == classId("pipe"))
        best = std::min(best, distanceTo(tops[k], c.centre_P));
    m.pipe_errors_m.push_back(best);
  }
  for (std::size_t k = 0; k < tops.size(); ++k) {
    const sim::SceneObject& o = f.scene.objects[k];
    bool present = false;
    for (const tiles::Cell& c : store.cellsOfClass(o.class_id))
      present = present || distanceTo(tops[k], c.centre_P) <= present_within_m;
    m.object_present[o.id] = present;
  }
  return m;
}

TEST(RunSurvey, OracleDetectionsMapEveryObjectWithItsClass) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_truth");
  RunOptions o;
  o.method = "truth";
  o.complete = "none";  // the apexes themselves, against the tops
  const RunReport r = runSurvey(f.survey, dir / "store", o);
  EXPECT_EQ(r.lines, 4u);
  EXPECT_EQ(r.crs, "EPSG:32631");
  EXPECT_EQ(r.objects_per_class.at("pipe"), 2);
  EXPECT_EQ(r.objects_per_class.at("cable"), 1);
  const tiles::TileStore store = tiles::TileStore::open(dir / "store");
  const MapCheck m = checkMap(store, f, kOracleTolerance_m);
  ASSERT_FALSE(m.pipe_errors_m.empty());
  EXPECT_LT(*std::max_element(m.pipe_errors_m.begin(), m.pipe_errors_m.end()), kOracleTolerance_m);
  for (const auto& [id, present] : m.object_present) EXPECT_TRUE(present) << id;
  // The report and the sparse cloud are where the report says.
  readValidatedJson(r.report_file.string(), "run_report.schema.json");
  EXPECT_TRUE(fs::exists(r.sparse_cloud));
  // Every trace's NetVLAD descriptor (the default) is in the store; a sequence of line 1 finds
  // its own place.
  EXPECT_EQ(r.descriptors, 524u);
  EXPECT_EQ(r.descriptor_kind.rfind("netvlad/2 ", 0), 0u) << r.descriptor_kind;
  const auto records =
      store.descriptorsNear(store.cellsOfClass(classId("pipe")).front().centre_P, 10.0);
  EXPECT_EQ(records.size(), 524u);
  localize::LocalizeQuery q;
  tiles::DescriptorRecord first;
  for (const auto& rec : records) {
    if (rec.line == 1 && rec.trace >= 40 && rec.trace < 48) q.descriptors.push_back(rec.vector);
    if (rec.line == 1 && rec.trace == 40) first = rec;
  }
  ASSERT_EQ(q.descriptors.size(), 8u);
  q.spacing_m = 0.02;
  q.prior_P = first.position_P + Eigen::Vector3d(0.3, -0.2, 0.0);
  q.radius_m = 1.0;
  const localize::LocalizeResult found = localize::localizeInStore(store, q, {});
  EXPECT_EQ(found.record.line, 1);
  EXPECT_EQ(found.record.trace, 40);
  EXPECT_LT((found.position_P - first.position_P).norm(), 0.005);
  // Running the same survey again replaces it: the same cells.
  const auto before = store.cellsOfClass(classId("pipe")).size();
  const RunReport again = runSurvey(f.survey, dir / "store", o);
  EXPECT_TRUE(again.ingest.replaced);
  EXPECT_EQ(tiles::TileStore::open(dir / "store").cellsOfClass(classId("pipe")).size(), before);
}

TEST(RunSurvey, ClassicalDetectorMapsTheSteelMain) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_classical");
  RunOptions o;
  o.complete = "none";
  o.method = "classical";
  const RunReport r = runSurvey(f.survey, dir / "store", o);
  const tiles::TileStore store = tiles::TileStore::open(dir / "store");
  const MapCheck m = checkMap(store, f, 0.10);
  ASSERT_GE(m.pipe_errors_m.size(), 3u) << "the steel main, crossed by four lines";
  EXPECT_LE(median(m.pipe_errors_m), kDetectorMedianTolerance_m);
  EXPECT_TRUE(m.object_present.at("water_main"));
  // What the classical detector does not find yet (issue 5): the PVC pipe and the cable.
  std::cout << "classical: " << r.detections << " detections, pipe cells " << m.pipe_errors_m.size()
            << ", median error " << median(m.pipe_errors_m) << " m; pvc "
            << m.object_present.at("pvc_pipe") << ", cable " << m.object_present.at("power_cable")
            << "\n";
}

/// The soil's velocity as a site calibration would give it: the median over the simulated lines'
/// ground-truth hyperbolas (each the travel-time average along its rays).
double calibratedVelocity(const Fixture& f) {
  std::vector<double> v;
  for (int l = 0; l < 4; ++l) {
    nlohmann::json truth;
    std::ifstream(f.survey / ("line_00" + std::to_string(l) + "_truth.json")) >> truth;
    for (const auto& h : truth.at("hyperbolas")) v.push_back(h.at("velocity_m_per_ns"));
  }
  return median(v);
}

// The default detector, ParNet (measured: 11 detections, 8 pipe cells 1.6 cm from the true tops
// in the median (2.6 cm before the envelope lag, detect/bscan_prep.h); the main and the PVC pipe
// mapped as pipes; the cable found on three lines and mapped as a cable: no fit resolves its
// radius, but the apex classifier's votes over the run do, detect/apex_classifier.h). Depths at
// the survey's velocity (the default), measured 5.3 % above the calibrated 0.172 m/ns (3.8 %
// before the lag: the fits' own bias, the main's 8 cm radius among it, is no longer offset by
// late apexes); with each line's own velocity instead the pipe cells are 3.5 cm from the tops
// in the mean (the survey's: 2.2 cm).
TEST(RunSurvey, ShippedParNetMapsBothPipesWithinFiveCentimetresAtTheSurveysVelocity) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_parnet");
  RunOptions o;
  o.complete = "none";
  const RunReport r = runSurvey(f.survey, dir / "store", o);
  const MapCheck m = checkMap(tiles::TileStore::open(dir / "store"), f, 0.10);
  std::cout << "parnet: " << r.detections << " detections, pipe cells " << m.pipe_errors_m.size()
            << ", median error " << (m.pipe_errors_m.empty() ? -1 : median(m.pipe_errors_m))
            << " m; main " << m.object_present.at("water_main") << ", pvc "
            << m.object_present.at("pvc_pipe") << ", cable " << m.object_present.at("power_cable")
            << "\n";
  for (const auto& [cls, n] : r.objects_per_class) std::cout << cls << " " << n << "\n";
  ASSERT_GE(m.pipe_errors_m.size(), 3u);
  EXPECT_LE(median(m.pipe_errors_m), 0.05);  // the requirement
  EXPECT_TRUE(m.object_present.at("water_main"));
  EXPECT_TRUE(m.object_present.at("pvc_pipe"));
  EXPECT_TRUE(m.object_present.at("power_cable"));  // as a cable
  EXPECT_EQ(r.objects_per_class.at("pipe"), 2);
  EXPECT_EQ(r.objects_per_class.at("cable"), 1);

  ASSERT_TRUE(r.survey_velocity_m_per_ns.has_value());
  EXPECT_NEAR(*r.survey_velocity_m_per_ns / calibratedVelocity(f), 1.0, 0.06);
  o.velocity_from = "line";
  const RunReport line = runSurvey(f.survey, dir / "line", o);
  EXPECT_FALSE(line.survey_velocity_m_per_ns.has_value());
  EXPECT_EQ(line.detections, r.detections);  // the same hyperbolas, other depths
  const MapCheck by_line = checkMap(tiles::TileStore::open(dir / "line"), f, 0.10);
  // Closer on the whole (measured, mean of the 8 cells: 2.2 cm against 3.5; the medians are
  // both 1.6 cm).
  EXPECT_LT(mean(m.pipe_errors_m), mean(by_line.pipe_errors_m));
  o.velocity_from = "sideways";
  EXPECT_THROW(runSurvey(f.survey, dir / "bad", o), ConfigError);
}

TEST(RunSurvey, ClassicalDetectorWithACalibratedVelocityMeetsFiveCentimetres) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_calibrated");
  RunOptions o;
  o.complete = "none";
  o.method = "classical";
  o.detector.fit.velocity_m_per_ns = calibratedVelocity(f);
  runSurvey(f.survey, dir / "store", o);
  const MapCheck m = checkMap(tiles::TileStore::open(dir / "store"), f, 0.05);
  ASSERT_GE(m.pipe_errors_m.size(), 3u);
  EXPECT_LE(median(m.pipe_errors_m), 0.05);  // the requirement
  EXPECT_TRUE(m.object_present.at("water_main"));
}

/// Distance from a store point to a cylinder's surface (in the store's CRS).
double distanceToSurface(const ProjectedCrs& crs, const sim::SurveyPlan& plan,
                         const sim::SceneObject& o, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = crs.toProjected(plan.toGeodetic(o.p1_m));
  const Eigen::Vector3d b = crs.toProjected(plan.toGeodetic(o.p2_m));
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return std::fabs((p - (a + t * (b - a))).norm() - o.radius_m);
}

/// Per object: the store's cells nearer to it than to any other object and within 10 cm of its
/// surface, their distances to it and their classes.
struct CellsNearObjects {
  std::map<std::string, std::vector<double>> errors;
  std::map<std::string, std::map<int, int>> classes;
};

CellsNearObjects cellsNearObjects(const tiles::TileStore& store, const Fixture& f) {
  const ProjectedCrs& crs = store.options().crs;
  CellsNearObjects out;
  for (const tiles::TileInfo& t : store.tiles()) {
    for (const tiles::Cell& c : store.cellsOfTile(t.key)) {
      double best = 1e30;
      const sim::SceneObject* nearest = nullptr;
      for (const sim::SceneObject& obj : f.scene.objects) {
        const double d = distanceToSurface(crs, f.plan, obj, c.centre_P);
        if (d < best) best = d, nearest = &obj;
      }
      if (best > 0.10) continue;
      out.errors[nearest->id].push_back(best);
      ++out.classes[nearest->id][c.class_id];
    }
  }
  for (const sim::SceneObject& obj : f.scene.objects) {
    std::cout << obj.id << ": " << out.errors[obj.id].size()
              << " cells, median distance to the surface "
              << (out.errors[obj.id].empty() ? -1.0 : median(out.errors[obj.id])) << " m; classes";
    for (const auto& [c, n] : out.classes[obj.id]) std::cout << " " << className(c) << " " << n;
    std::cout << "\n";
  }
  return out;
}

TEST(RunSurvey, CompletionMapsDenseLabelledPipesAroundTheirSurfaces) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_complete");
  RunOptions o;
  o.method = "truth";  // the detector's part is measured above; here the completion's
  const RunReport r = runSurvey(f.survey, dir / "store", o);
  EXPECT_EQ(r.completion, "gprnet");
  auto [errors, classes] = cellsNearObjects(tiles::TileStore::open(dir / "store"), f);
  for (const sim::SceneObject& obj : f.scene.objects) {
    ASSERT_GE(errors[obj.id].size(), 50u) << obj.id << ": completed around its surface";
    EXPECT_LE(median(errors[obj.id]), kCompletedSurfaceMedian_m) << obj.id;
  }
  // Classes (measured): every cell of each object its own. GPRNet alone calls the PVC pipe a
  // cable (it sees no radius) and part of the main a stone; the runs' classes, from the true
  // radii here, decide (fusedClass in run_survey.cpp).
  for (const sim::SceneObject& obj : f.scene.objects)
    EXPECT_GT(classes[obj.id][obj.class_id], static_cast<int>(errors[obj.id].size()) * 9 / 10)
        << obj.id;
  EXPECT_GT(r.dense_points, 1000u);
  // The plan's four lines are 0.4 m apart: an apex is corroborated by another within 0.8 m
  // (complete/corroboration.h; every apex here has one, as each object crosses every line).
  ASSERT_TRUE(r.line_spacing_m);
  EXPECT_NEAR(*r.line_spacing_m, 0.4, 0.005);
  EXPECT_NEAR(r.corroboration_radius_m, 2 * *r.line_spacing_m, 1e-12);
  const nlohmann::json report = readValidatedJson(r.report_file.string(), "run_report.schema.json");
  EXPECT_NEAR(report["corroboration_radius_m"].get<double>(), r.corroboration_radius_m, 1e-12);
  EXPECT_FALSE(r.classes_from_apexes);  // lines 0.4 m apart: GPRNet's classes count
  EXPECT_FALSE(report["classes_from_apexes"].get<bool>());
  // The primitive baseline runs through the same path.
  o.complete = "primitives";
  EXPECT_GT(runSurvey(f.survey, dir / "store2", o).dense_points, 1000u);
  // Weights that are not there stop the run before the store is touched.
  o.complete = "gprnet";
  o.gprnet_weights = dir / "missing.pt";
  EXPECT_THROW(runSurvey(f.survey, dir / "store3", o), IoError);
  EXPECT_FALSE(fs::exists(dir / "store3" / "tileset.json"));
}

/// The street crossing surveyed (fast mode) by lines across the utilities, x from 0.3 to 2.9 m, at
/// each of `ys` [m], into `folder`.
void simulateStreetCrossingAcross(const std::vector<double>& ys, const fs::path& folder) {
  const sim::Scene scene = sim::Scene::load(kExamples / "scenes" / "street_crossing.json");
  nlohmann::json plan_json;
  std::ifstream(kExamples / "surveys" / "street_crossing_grid.json") >> plan_json;
  plan_json["lines"] = nlohmann::json::array();
  for (double y : ys) plan_json["lines"].push_back({{"start_m", {0.3, y}}, {"end_m", {2.9, y}}});
  const sim::SurveyPlan plan = sim::SurveyPlan::fromJson(plan_json, scene, "plan across");
  sim::SurveySimulationOptions sim_options;
  sim_options.mode = sim::SurveySimulationOptions::Mode::kFast;
  sim::simulateSurvey(scene, plan, plan_json, folder, sim_options);
}

// Lines farther apart than 0.5 m (here three, 0.8 m apart) cross each object once or twice:
// every class comes from the apex classifier (kSparseLineSpacing_m in run_survey.cpp), so every
// dense cell has the class of an apex, whatever GPRNet's segmentation says. Measured: a pipe, a
// cable and a void (the water-filled PVC pipe, which the classifier often takes for a water-filled
// cavity: models/apex_classifier.md); 607, 282 and 442 cells.
TEST(RunSurvey, SparseLinesTakeEveryClassFromTheApexes) {
  const auto dir = gprmap::testing::freshTempFolder("run_sparse_lines");
  simulateStreetCrossingAcross({0.4, 1.2, 2.0}, dir / "survey");
  RunOptions o;
  o.descriptors = "none";
  const RunReport r = runSurvey(dir / "survey", dir / "store", o);
  ASSERT_TRUE(r.line_spacing_m);
  EXPECT_NEAR(*r.line_spacing_m, 0.8, 0.005);
  EXPECT_TRUE(r.classes_from_apexes);
  const nlohmann::json report = readValidatedJson(r.report_file.string(), "run_report.schema.json");
  EXPECT_TRUE(report["classes_from_apexes"].get<bool>());
  ASSERT_GT(r.dense_points, 100u);
  std::cout << "sparse lines: objects";
  for (const auto& [name, n] : r.objects_per_class) std::cout << " " << name << " " << n;
  std::cout << "; cells";
  for (const auto& [name, n] : r.cells_per_class) std::cout << " " << name << " " << n;
  std::cout << "\n";
  for (const auto& [name, n] : r.cells_per_class)
    EXPECT_TRUE(r.objects_per_class.count(name)) << name << ": a class no apex has";
}

// Lines a metre apart cross each utility about a metre apart: the link reaches 1.2 spacings there
// (run_survey.cpp, kWideLinkSpacings), so the oracle's six apexes of the main, the PVC pipe and the
// cable on two lines are three objects. With the 1 m link of nearer lines they were four.
TEST(RunSurvey, LinesAMetreApartLinkEachUtilityIntoOneObject) {
  const auto dir = gprmap::testing::freshTempFolder("run_metre_lines");
  simulateStreetCrossingAcross({0.45, 1.45}, dir / "survey");
  RunOptions o;
  o.method = "truth";
  o.complete = "none";
  o.descriptors = "none";
  const RunReport r = runSurvey(dir / "survey", dir / "store", o);
  ASSERT_TRUE(r.line_spacing_m);
  EXPECT_NEAR(*r.line_spacing_m, 1.0, 0.005);
  EXPECT_EQ(r.detections, 6u);
  int objects = 0;
  for (const auto& [name, n] : r.objects_per_class) objects += n;
  EXPECT_EQ(objects, 3);
}

// The main job as a user runs it (ParNet, GPRNet). Measured: every cell near each object of its
// class (main 588 pipe, PVC 550 pipe, cable 345 cable): the runs' classes, from the apex
// classifier's votes (detect/apex_classifier.h), decide between pipe and cable where GPRNet's
// segmentation tells them apart by little more than depth (before the classifier the PVC pipe was
// 33 % pipe, the cable 68 % cable). Every object is there around its surface, never a stone; but
// the dense pipe cells cover the pipes' surfaces, 9 cm from the tops in the median, so the tops'
// 5 cm holds for the apex-only map above (issue 6 note).
TEST(RunSurvey, DefaultRunMapsEveryObjectWithItsClass) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_default");
  runSurvey(f.survey, dir / "store", RunOptions{});
  const tiles::TileStore store = tiles::TileStore::open(dir / "store");
  const MapCheck m = checkMap(store, f, 0.10);
  std::cout << "default run: pipe cells " << m.pipe_errors_m.size() << ", median to a pipe top "
            << median(m.pipe_errors_m) << " m\n";
  auto [errors, classes] = cellsNearObjects(store, f);
  const auto most_common = [&](const std::string& id) {
    const auto& counts = classes[id];
    return std::max_element(counts.begin(), counts.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
  };
  for (const sim::SceneObject& obj : f.scene.objects) {
    ASSERT_GE(errors[obj.id].size(), 50u) << obj.id;
    auto& counts = classes[obj.id];
    EXPECT_GE(counts[classId("pipe")] + counts[classId("cable")],
              static_cast<int>(errors[obj.id].size()) * 9 / 10)
        << obj.id << ": a utility";
    EXPECT_TRUE(m.object_present.at(obj.id)) << obj.id;
    EXPECT_LE(median(errors[obj.id]), 0.07) << obj.id << ": around its surface";
  }
  for (const sim::SceneObject& obj : f.scene.objects) {
    EXPECT_EQ(most_common(obj.id), obj.class_id) << obj.id;
    EXPECT_GE(classes[obj.id][obj.class_id], static_cast<int>(errors[obj.id].size()) * 9 / 10)
        << obj.id << ": its own class";
  }
  // No linked utility's cell is a stone.
  for (const sim::SceneObject& obj : f.scene.objects)
    EXPECT_EQ(classes[obj.id][classId("stone")], 0) << obj.id;
}

/// A copy of the survey in `folder` whose line `id` recorded nothing (every sample zero).
fs::path surveyWithSilentLine(const fs::path& survey, const fs::path& folder, int id) {
  fs::copy(survey, folder, fs::copy_options::recursive);
  gprmap::testing::silenceGprMaxFile(folder / fmt::format("line_{:03d}.out", id));
  return folder;
}

TEST(RunSurvey, ASilentLineIsListedAndTheOthersMapped) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_silent");
  RunOptions o;
  o.complete = "none";
  o.method = "classical";
  o.descriptors = "correlation";
  const RunReport full = runSurvey(f.survey, dir / "store_full", o);
  const RunReport r =
      runSurvey(surveyWithSilentLine(f.survey, dir / "silent", 2), dir / "store", o);
  EXPECT_TRUE(full.silent_lines.empty());
  EXPECT_EQ(r.silent_lines, std::vector<int>{2});
  EXPECT_EQ(r.lines, 4u);
  // The silent line's hyperbolas and descriptors are gone, the other three lines' kept.
  EXPECT_GT(r.detections, 0u);
  EXPECT_LT(r.detections, full.detections);
  EXPECT_EQ(r.traces, full.traces);
  const std::size_t silent_traces =
      io::readGprFile(dir / "silent" / "line_002.out").channels.at(0).traces();
  EXPECT_EQ(r.descriptors, full.descriptors - silent_traces);
  const nlohmann::json report = readValidatedJson(r.report_file.string(), "run_report.schema.json");
  EXPECT_EQ(report.at("silent_lines"), nlohmann::json::array({2}));
}

TEST(RunSurvey, BadInputLeavesTheStoreUnchanged) {
  const Fixture& f = streetCrossingSurvey();
  const auto dir = gprmap::testing::freshTempFolder("run_bad");
  RunOptions o;
  o.method = "truth";
  o.complete = "none";
  runSurvey(f.survey, dir / "store", o);
  std::ifstream m0(dir / "store" / "tileset.json");
  const std::string manifest((std::istreambuf_iterator<char>(m0)), {});
  // A copy of the survey whose second trajectory is cut short.
  fs::copy(f.survey, dir / "cut", fs::copy_options::recursive);
  {
    std::ifstream in(dir / "cut" / "line_001.csv");
    std::string text, line;
    for (int i = 0; i < 20 && std::getline(in, line); ++i) text += line + "\n";
    in.close();
    std::ofstream(dir / "cut" / "line_001.csv") << text;
  }
  try {
    runSurvey(dir / "cut", dir / "store", o);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line_001"), std::string::npos) << e.what();
  }
  // A survey folder with no lines.
  fs::create_directories(dir / "empty");
  EXPECT_THROW(runSurvey(dir / "empty", dir / "store", o), FormatError);
  EXPECT_THROW(runSurvey(dir / "missing", dir / "store", o), IoError);
  std::ifstream m1(dir / "store" / "tileset.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(m1)), {}), manifest);
}

}  // namespace
}  // namespace gprmap::pipeline
