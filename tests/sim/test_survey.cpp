// Scenes and simulated surveys: ground-truth apexes (from geometry) agree with the simulated
// B-scans; scenes and B-scans are reproducible; bad scenes and plans are refused clearly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <fstream>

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

// The bounds: the strongest reflection lies within 2 traces and 0.5 ns of the label.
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
/// within +-kTrack_ns of the labelled curve (the reflection, followed along its hyperbola), then
/// the vertex of a parabola fitted to those times. Kinematic rather than by amplitude, so that a
/// neighbour's crossing flank cannot pass for the apex.
constexpr double kTrack_ns = 0.75;
constexpr int kFitHalfWidth = 6;  // traces each side of the labelled apex

void expectApexesAgree(const fs::path& scene_file, const fs::path& plan_file, bool fast = false) {
  const Scene scene = Scene::load(scene_file);
  const SurveyPlan plan = SurveyPlan::load(plan_file, scene);
  for (std::size_t l = 0; l < plan.lines.size(); ++l) {
    const SimulatedLine line = simulateLine(scene, plan, l, fast);
    ASSERT_FALSE(line.truth.empty());
    const double dt_ns = line.bscan.dt_s() * 1e9;
    for (const HyperbolaTruth& h : line.truth) {
      // Least squares of time = a t^2 + b t + c over the traces around the labelled apex.
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      const int centre = static_cast<int>(std::lround(h.apex_trace));
      for (int t = std::max(0, centre - kFitHalfWidth);
           t <= std::min(static_cast<int>(line.bscan.traces()) - 1, centre + kFitHalfWidth); ++t) {
        const double label = h.curve_time_ns[static_cast<std::size_t>(t)] + line.pulse_delay_ns;
        int best_s = -1;
        for (int s = std::max(0, static_cast<int>((label - kTrack_ns) / dt_ns));
             s < std::min(static_cast<int>(line.bscan.samples()),
                          static_cast<int>((label + kTrack_ns) / dt_ns));
             ++s) {
          if (best_s < 0 || line.bscan.at(s, t) > line.bscan.at(best_s, t)) best_s = s;
        }
        const double time = best_s * dt_ns - line.pulse_delay_ns;
        const Eigen::Vector3d row(static_cast<double>(t) * t, t, 1.0);
        ata += row * row.transpose();
        atb += row * time;
      }
      const Eigen::Vector3d p = ata.ldlt().solve(atb);
      const double vertex = -p(1) / (2.0 * p(0));
      const double vertex_time = p(2) - p(1) * p(1) / (4.0 * p(0));
      std::cout << (fast ? "[fast] " : "") << scene_file.filename().string() << " line " << l << " "
                << h.object_id << ": apex trace " << h.apex_trace << " (data " << vertex
                << "), time " << h.apex_time_ns << " ns (data " << vertex_time << ")\n";
      EXPECT_GT(p(0), 0.0) << h.object_id
                           << ": the data's reflection does not curve like a hyperbola";
      EXPECT_LE(std::fabs(vertex - h.apex_trace), kMaxTraceError) << h.object_id;
      EXPECT_LE(std::fabs(vertex_time - h.apex_time_ns), kMaxTimeError_ns) << h.object_id;
    }
  }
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
