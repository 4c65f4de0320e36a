// Scenes and simulated surveys: ground-truth apexes (from geometry) agree with the simulated
// B-scans; scenes and B-scans are reproducible; bad scenes and plans are refused clearly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/point_cloud.h"
#include "gprmap/proc/filters.h"
#include "gprmap/sim/ground_truth.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/simulation.h"
#include "gprmap/sim/survey.h"
#include "gprmap/sim/waveform.h"

namespace gprmap::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
const fs::path kExamples = fs::path(GPRMAP_SOURCE_DIR) / "examples";

// The issue's bounds: the strongest reflection lies within 2 traces and 0.5 ns of the label.
constexpr double kMaxTraceError = 2.0;
constexpr double kMaxTimeError_ns = 0.5;

struct SimulatedLine {
  LineModel model;
  Radargram bscan;  ///< background removed, envelope
  std::vector<HyperbolaTruth> truth;
  double pulse_delay_ns;
};

/// Background-removed envelope of a line: full mode (one FDTD run per trace) or fast mode (the
/// exploding-reflector run with one receiver per trace).
SimulatedLine simulateLine(const Scene& scene, const SurveyPlan& plan, std::size_t line,
                           bool fast = false) {
  SimulatedLine out;
  out.model = buildLineModel(scene, plan.lines[line], plan.antenna, plan.model);
  if (fast) {
    const LineModel erm = explodingReflectorModel(out.model);
    const FdtdModel fdtd = FdtdModel::build(erm.spec, 1, erm.cells);
    const SimulationResult r = simulate(fdtd);
    out.bscan =
        Radargram(static_cast<std::size_t>(fdtd.iterations()), r.records[0].size(), fdtd.dt_s());
    for (std::size_t t = 0; t < r.records[0].size(); ++t) {
      std::copy(r.records[0][t].ez.begin(), r.records[0][t].ez.end(), out.bscan.trace(t));
    }
  } else {
    const FdtdModel fdtd = FdtdModel::build(out.model.spec, out.model.traces, out.model.cells);
    out.bscan = io::toRadargram(toGprMaxOutput(fdtd, simulate(fdtd)), "line");
  }
  proc::removeBackground(out.bscan);
  proc::envelope(out.bscan);
  out.pulse_delay_ns =
      Waveform{"p", WaveformType::kRicker, 1.0, plan.antenna.frequency_hz}.onset_s() * 1e9;
  out.truth =
      lineGroundTruth(scene, out.model, plan.model.time_window_s * 1e9 - out.pulse_delay_ns);
  return out;
}

/// The data's apex: per trace near the labelled apex, the time of the strongest envelope sample
/// within +-kTrack_ns of the labelled curve (the reflection, followed along its hyperbola).
/// Kinematic rather than by amplitude, so that a neighbour's crossing flank cannot pass for the
/// apex. Of a curved reflection, the vertex of a parabola fitted to those times within
/// kFitHalfWidth traces; of a flat one (a board's top), the middle of the traces whose time stays
/// within a tenth of a period of the earliest, as the detector takes a flat reflection's apex
/// (physical_fit.h), and that earliest time. (A quarter period, as before 2026-12-21, spans the
/// whole top; but in a heterogeneous soil the top's times tilt, in the labels (ground_truth.h) as
/// in the data, and the earliest run lies toward one end: field_stones_boards' board has its
/// earliest data at trace 43, labelled 43.9, while the quarter-period run is centred on 46.5.)
constexpr double kTrack_ns = 0.75;
constexpr int kFitHalfWidth = 6;  // traces each side of the labelled apex for the parabola

/// `lines`: the plan's lines to check (empty: all); `objects`: the objects to check (empty: all).
void expectApexesAgree(const Scene& scene, const SurveyPlan& plan, const std::string& name,
                       bool fast, std::vector<std::size_t> lines = {},
                       const std::vector<std::string>& objects = {}) {
  if (lines.empty())
    for (std::size_t l = 0; l < plan.lines.size(); ++l) lines.push_back(l);
  for (const std::size_t l : lines) {
    const SimulatedLine line = simulateLine(scene, plan, l, fast);
    ASSERT_FALSE(line.truth.empty());
    const double dt_ns = line.bscan.dt_s() * 1e9;
    const int traces = static_cast<int>(line.bscan.traces());
    for (const HyperbolaTruth& h : line.truth) {
      if (!objects.empty() &&
          std::find(objects.begin(), objects.end(), h.object_id) == objects.end())
        continue;
      const int centre = static_cast<int>(std::lround(h.apex_trace));
      const auto tracked = [&](int t) {
        const double label = h.curve_time_ns[static_cast<std::size_t>(t)] + line.pulse_delay_ns;
        int best_s = -1;
        for (int s = std::max(0, static_cast<int>((label - kTrack_ns) / dt_ns));
             s < std::min(static_cast<int>(line.bscan.samples()),
                          static_cast<int>((label + kTrack_ns) / dt_ns));
             ++s) {
          if (best_s < 0 || line.bscan.at(s, t) > line.bscan.at(best_s, t)) best_s = s;
        }
        return best_s * dt_ns - line.pulse_delay_ns;
      };
      double vertex = 0.0, vertex_time = 0.0;
      if (h.class_id == classId("board")) {
        // The traces whose labelled time lies within half a nanosecond of the apex's.
        const auto near_top = [&](int t) {
          return h.curve_time_ns[static_cast<std::size_t>(t)] <= h.apex_time_ns + 0.5;
        };
        int first = centre, last = centre;
        while (first > 0 && near_top(first - 1)) --first;
        while (last + 1 < traces && near_top(last + 1)) ++last;
        std::vector<double> time;
        for (int t = first; t <= last; ++t) time.push_back(tracked(t));
        const auto earliest = std::min_element(time.begin(), time.end()) - time.begin();
        const double level = time[earliest] + 0.1e9 / plan.antenna.frequency_hz;
        auto lo = earliest, hi = earliest;
        while (lo > 0 && time[lo - 1] <= level) --lo;
        while (hi + 1 < static_cast<long>(time.size()) && time[hi + 1] <= level) ++hi;
        vertex = first + 0.5 * double(lo + hi);
        vertex_time = time[earliest];
      } else {  // least squares of time = a t^2 + b t + c over the traces around the apex
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero();
        for (int t = std::max(0, centre - kFitHalfWidth);
             t <= std::min(traces - 1, centre + kFitHalfWidth); ++t) {
          const Eigen::Vector3d row(static_cast<double>(t) * t, t, 1.0);
          ata += row * row.transpose();
          atb += row * tracked(t);
        }
        const Eigen::Vector3d p = ata.ldlt().solve(atb);
        EXPECT_GT(p(0), 0.0) << h.object_id
                             << ": the data's reflection does not curve like a hyperbola";
        vertex = -p(1) / (2.0 * p(0));
        vertex_time = p(2) - p(1) * p(1) / (4.0 * p(0));
      }
      std::cout << (fast ? "[fast] " : "") << name << " line " << l << " " << h.object_id
                << ": apex trace " << h.apex_trace << " (data " << vertex << "), time "
                << h.apex_time_ns << " ns (data " << vertex_time << ")\n";
      EXPECT_LE(std::fabs(vertex - h.apex_trace), kMaxTraceError) << h.object_id;
      EXPECT_LE(std::fabs(vertex_time - h.apex_time_ns), kMaxTimeError_ns) << h.object_id;
    }
  }
}

void expectApexesAgree(const fs::path& scene_file, const fs::path& plan_file, bool fast = false) {
  const Scene scene = Scene::load(scene_file);
  expectApexesAgree(scene, SurveyPlan::load(plan_file, scene), scene_file.filename().string(),
                    fast);
}

TEST(Survey, GroundTruthApexesMatchTheDataTwoPipes) {
  expectApexesAgree(kExamples / "scenes" / "two_parallel_pipes.json",
                    kExamples / "surveys" / "two_parallel_pipes_line.json");
}

TEST(Survey, GroundTruthApexesMatchTheDataStreetCrossing) {
  expectApexesAgree(kExamples / "scenes" / "street_crossing.json",
                    kExamples / "surveys" / "street_crossing_line.json");
}

TEST(Survey, GroundTruthApexesMatchTheDataStonesAndBoards) {
  expectApexesAgree(kExamples / "scenes" / "field_stones_boards.json",
                    kExamples / "surveys" / "field_stones_boards_line.json");
}

TEST(Survey, FastModeKeepsTheKinematics) {
  // The exploding-reflector B-scan puts every hyperbola where the geometry says (the same bounds
  // as the full mode), at a fraction of the cost.
  expectApexesAgree(kExamples / "scenes" / "two_parallel_pipes.json",
                    kExamples / "surveys" / "two_parallel_pipes_line.json", true);
  expectApexesAgree(kExamples / "scenes" / "field_stones_boards.json",
                    kExamples / "surveys" / "field_stones_boards_line.json", true);
}

// In a heterogeneous soil the reflection's travel times follow the permittivity the waves cross,
// not the soil's at the object alone: the field tilts and skews a hyperbola by several traces.
// Held-out scene 9 of `gprmap dataset make --seed 901 --objects 3:10 --lines 4 --mode fast`
// (loamy sand, permittivity std 9.6 %), line 5: a pipe crossing 49 degrees off the line,
// whose labels once lay 3 traces from the data's apex (models/parnet.md), and two cables; the
// void at 15 ns is too faint in the data to track (its envelope does not curve there).
TEST(Survey, GroundTruthApexesFollowAHeterogeneousSoil) {
  RandomSceneOptions options;
  options.extent_m = {3.0, 3.0, 1.0};
  options.min_objects = 3;
  options.max_objects = 10;
  options.seed = 901ull * 1000003ull + 9ull;  // as dataset make seeds its scene 9
  const Scene scene = randomScene(options);
  ASSERT_TRUE(scene.soil.heterogeneity.has_value());
  const SurveyPlan plan =
      SurveyPlan::fromJson(SurveyPlan::defaultPlanJson(scene, 2.6 / 3.0), scene, "plan");
  expectApexesAgree(scene, plan, "heldout scene 9", true, {5}, {"pipe0", "cable1", "cable4"});
  // Where the object is stays the geometry's: the pipe's reflection point at the apex is the top
  // of its cross-section (on its surface, above its axis), not where the field moved the apex.
  const LineModel lm = buildLineModel(scene, plan.lines[5], plan.antenna, plan.model);
  const std::vector<HyperbolaTruth> truth =
      lineGroundTruth(scene, lm, plan.model.time_window_s * 1e9);
  const auto pipe = std::find_if(truth.begin(), truth.end(),
                                 [](const HyperbolaTruth& h) { return h.object_id == "pipe0"; });
  ASSERT_NE(pipe, truth.end());
  const SceneObject& o = scene.objects[static_cast<std::size_t>(pipe->object)];
  const Eigen::Vector3d axis = (o.p2_m - o.p1_m).normalized();
  const Eigen::Vector3d foot = o.p1_m + axis * axis.dot(pipe->apex_point_m - o.p1_m);
  EXPECT_NEAR((pipe->apex_point_m - foot).norm(), o.radius_m, 0.01);
  EXPECT_GT(pipe->apex_point_m.z() - foot.z(), 0.9 * o.radius_m);
}

// The apex convention, from geometry alone: a horizontal board's top is flat, so every trace over
// it has the earliest time (the minimum alone would be any of them; it was its first); the apex is
// the middle of the traces within a twentieth of a period of the earliest time, here the board's
// middle. A stone's apex is its vertex; a pipe just before the line's start has its apex outside
// the line (the data shows only its flank), and says so.
TEST(Survey, ApexesAreTheMiddleOfTheEarliestTimesAndFlaggedBeyondTheLine) {
  const Scene scene = Scene::fromJson(nlohmann::json::parse(R"({
    "name": "apex conventions", "extent": {"x_m": 3.0, "y_m": 2.0, "depth_m": 1.0},
    "ground": {"type": "flat"}, "soil": {"preset": "loamy_sand"},
    "objects": [
      {"id": "board", "class": "board", "shape": "box", "centre_m": [1.9, 1.0, -0.32],
       "size_m": [0.6, 0.3, 0.04], "material": "wood"},
      {"id": "stone", "class": "stone", "shape": "sphere", "centre_m": [0.9, 1.0, -0.4],
       "radius_m": 0.06, "material": "stone"},
      {"id": "pipe", "class": "pipe", "shape": "cylinder", "p1_m": [0.22, 0.2, -0.3],
       "p2_m": [0.22, 1.8, -0.3], "radius_m": 0.04, "material": "steel"}]})"),
                                      "test scene");
  const SurveyPlan plan = SurveyPlan::fromJson(nlohmann::json::parse(R"({
    "lines": [{"start_m": [0.3, 1.0], "end_m": [2.7, 1.0]}], "trace_spacing_m": 0.02,
    "frequency_mhz": 800, "offset_m": 0.05, "height_m": 0.02, "time_window_ns": 20,
    "anchor": {"latitude_deg": 52.0, "longitude_deg": 4.37, "height_m": 45.0,
               "heading_deg": 0.0}})"),
                                               scene, "test plan");
  const LineModel lm = buildLineModel(scene, plan.lines[0], plan.antenna, plan.model);
  const std::vector<HyperbolaTruth> truth =
      lineGroundTruth(scene, lm, plan.model.time_window_s * 1e9);
  const auto of = [&](const std::string& id) {
    const auto it = std::find_if(truth.begin(), truth.end(),
                                 [&](const HyperbolaTruth& h) { return h.object_id == id; });
    EXPECT_NE(it, truth.end()) << id;
    return it == truth.end() ? HyperbolaTruth{} : *it;
  };
  const auto trace_of = [](double x_m) { return (x_m - 0.3) / 0.02; };
  const HyperbolaTruth board = of("board"), stone = of("stone"), pipe = of("pipe");
  EXPECT_NEAR(board.apex_trace, trace_of(1.9), 1.0);
  EXPECT_NEAR(board.apex_point_m.x(), 1.9, 0.02);
  EXPECT_NEAR(board.apex_point_m.z(), -0.30, 0.01);
  EXPECT_TRUE(board.apex_in_line);
  EXPECT_NEAR(stone.apex_trace, trace_of(0.9), 0.5);
  EXPECT_TRUE(stone.apex_in_line);
  EXPECT_LE(pipe.apex_trace, 1.0);
  EXPECT_FALSE(pipe.apex_in_line);
  const nlohmann::json json = toJson(truth);
  for (const nlohmann::json& h : json)
    EXPECT_EQ(h.at("apex_in_line").get<bool>(), h.at("object") != "pipe") << h.dump();
}

TEST(Survey, FolderHoldsLinesTrajectoriesAndTruthAndIsReproducible) {
  const Scene scene = Scene::load(kExamples / "scenes" / "two_parallel_pipes.json");
  const fs::path plan_file = kExamples / "surveys" / "two_parallel_pipes_line.json";
  const SurveyPlan plan = SurveyPlan::load(plan_file, scene);
  const nlohmann::json plan_json = nlohmann::json::parse(std::ifstream(plan_file));
  const fs::path a = fs::temp_directory_path() / "gprmap_survey_a",
                 b = fs::temp_directory_path() / "gprmap_survey_b";
  fs::remove_all(a);
  fs::remove_all(b);
  SurveySimulationOptions options;
  options.threads = 2;
  EXPECT_EQ(simulateSurvey(scene, plan, plan_json, a, options), 41u);
  EXPECT_EQ(simulateSurvey(scene, plan, plan_json, b, options), 41u);
  for (const char* f : {"manifest.json", "scene.json", "plan.json", "line_000.out", "line_000.csv",
                        "line_000_truth.json"}) {
    EXPECT_TRUE(fs::exists(a / f)) << f;
  }
  const io::GprMaxOutput out_a = io::readGprMaxOutput(a / "line_000.out"),
                         out_b = io::readGprMaxOutput(b / "line_000.out");
  EXPECT_EQ(out_a.rxs[0].components.at("Ez"),
            out_b.rxs[0].components.at("Ez"));  // identical B-scans
  ASSERT_EQ(out_a.rxs[0].positions_m.size(), 41u);
  EXPECT_NEAR(out_a.rxs[0].positions_m[0].x(), 0.2 + 0.025,
              0.004);  // Rx ahead of the midpoint, scene frame
  EXPECT_NEAR(out_a.rxs[0].positions_m[0].z(), 0.02, 0.004);  // antenna height
  std::ifstream csv(a / "line_000.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "trace,time_s,x_m,y_m,z_m,latitude_deg,longitude_deg,height_m,heading_deg");
  EXPECT_THAT(first, HasSubstr(",52.0116"));  // the anchor's latitude
  // Dense truth: points on the two pipes' surfaces (radius 5 cm around their axes at z = -0.35).
  const std::vector<io::LabelledPoint> dense = io::readPly(a / "objects_dense.ply");
  ASSERT_GT(dense.size(), 1000u);
  for (const io::LabelledPoint& p : dense) {
    const double axis_x = p.instance == 0 ? 0.8 : 1.15;
    ASSERT_NEAR(std::hypot(p.position_m.x() - axis_x, p.position_m.z() + 0.35), 0.05, 1e-5);
    ASSERT_EQ(p.class_id, 1);  // pipe
  }
  // Sparse truth: one reflection point per hyperbola, on the pipe tops (a cell of 6.7 mm).
  const std::vector<io::LabelledPoint> sparse = io::readPly(a / "apexes_sparse.ply");
  ASSERT_EQ(sparse.size(), 2u);
  EXPECT_NEAR(sparse[0].position_m.x(), 0.8, 0.01);
  EXPECT_NEAR(sparse[0].position_m.z(), -0.30, 0.01);
  EXPECT_NEAR(sparse[1].position_m.x(), 1.15, 0.01);
  const nlohmann::json truth = nlohmann::json::parse(std::ifstream(a / "line_000_truth.json"));
  EXPECT_EQ(truth["hyperbolas"].size(), 2u);
  EXPECT_EQ(truth["hyperbolas"][0]["class"], "pipe");
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace gprmap::sim
