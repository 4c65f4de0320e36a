// Both detectors end to end: on gprMax's own B-scans (another simulator's data, geometry from the
// .in files), on simulated surveys with ground truth, and ParNet's training.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../support/silent_line.h"
#include "gprmap/core/error.h"
#include "gprmap/detect/detector.h"
#include "gprmap/detect/evaluation.h"
#include "gprmap/detect/label_contrast.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/detect/parnet_training.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/simulation.h"
#include "simulated_survey.h"

namespace gprmap::detect {
namespace {

const std::string kReference = std::string(GPRMAP_REFERENCE_DIR) + "/gprmax/";

DetectionResult detectReference(const std::string& file, DetectMethod method, double spacing_m,
                                double offset_m) {
  io::GprFile gpr = io::readGprFile(kReference + file);
  DetectorOptions options;
  options.method = method;
  BscanPrepOptions prep;
  prep.trace_spacing_m = spacing_m;
  prep.offset_m = offset_m;
  prep.antenna_height_m = 0.01;  // antennas at y 0.56 (0.66), ground at 0.55 (0.65)
  return HyperbolaDetector(options).detect(gpr.channels.at(0), prep, file);
}

// bscan_pipe_sand.in: PEC pipe r 4 cm, centre x 0.5, y 0.30; ground 0.55; dry sand eps_r 3.
// First trace midpoint at x 0.2, 2 cm steps: the pipe is at 0.30 m along the line; its top is
// 0.21 m below the ground; v = c / sqrt(3) = 0.1731 m/ns.
void expectThePipe(const DetectionResult& r) {
  ASSERT_EQ(r.detections.size(), 1u);
  const Detection& d = r.detections[0];
  EXPECT_NEAR(d.x_m, 0.30, 0.01);
  EXPECT_NEAR(d.apex_trace, 15.0, 0.5);
  EXPECT_NEAR(d.depth_m, 0.21, 0.02);
  EXPECT_NEAR(d.velocity_m_per_ns, 0.1731, 0.1 * 0.1731);
}

TEST(GprMaxReference, ClassicalFindsThePipeInDrySand) {
  expectThePipe(
      detectReference("bscan_pipe_sand_merged.out", DetectMethod::kClassical, 0.02, 0.05));
}

TEST(GprMaxReference, ShippedParNetFindsThePipeInDrySand) {
  expectThePipe(detectReference("bscan_pipe_sand_merged.out", DetectMethod::kParNet, 0.02, 0.05));
}

// bscan_mixed_clay.in: moist clay eps_r 10 (v = 0.0948 m/ns), antennas 1 cm above the ground
// (y 0.66, ground 0.65), Tx-Rx 6 cm, first midpoint at x 0.17, 3 cm steps, 40 traces: a PEC pipe r
// 3 cm at x 0.35 (trace 6.0, top 0.17 m deep), an air-filled PVC pipe r 5 cm at x 0.75 (trace
// 19.3, 0.22 m), a stone r 5 cm at x 1.05 (trace 29.3, 0.10 m) and a wooden board from x 1.2 to
// 1.4 (traces 34.3-41, top 0.32 m).
struct ClayObject {
  const char* name;
  double trace, depth_m;
};
const ClayObject kMixedClay[] = {{"steel pipe", 6.0, 0.17},
                                 {"PVC pipe", 19.3, 0.22},
                                 {"stone", 29.3, 0.10},
                                 {"board", 37.5, 0.32}};

/// The first detection at the object (nullptr: none).
const Detection* clayHit(const DetectionResult& r, const ClayObject& o) {
  const auto hit = std::find_if(r.detections.begin(), r.detections.end(), [&](const Detection& d) {
    // The board is found by its middle (its edges diffract faintly).
    return std::abs(d.apex_trace - o.trace) <= (o.trace > 34 ? 3.5 : 1.0);
  });
  return hit == r.detections.end() ? nullptr : &*hit;
}

int clayObjectsFound(const DetectionResult& r, double depth_tolerance_m) {
  int found = 0;
  for (const ClayObject& o : kMixedClay) {
    const Detection* hit = clayHit(r, o);
    if (!hit) continue;
    ++found;
    EXPECT_NEAR(hit->depth_m, o.depth_m, depth_tolerance_m) << o.name;
    EXPECT_NEAR(hit->velocity_m_per_ns, 0.0948, 0.1 * 0.0948) << o.name;
  }
  return found;
}

DetectionResult detectMixedClay(bool straight_fallback,
                                double pick_lag_periods = BscanPrepOptions{}.pick_lag_periods) {
  io::GprFile gpr = io::readGprFile(kReference + "bscan_mixed_clay_merged.out");
  DetectorOptions options;
  options.fit.straight_air_gap_fallback = straight_fallback;
  BscanPrepOptions prep;
  prep.pick_lag_periods = pick_lag_periods;
  prep.trace_spacing_m = 0.03;
  prep.offset_m = 0.06;
  prep.antenna_height_m = 0.01;
  return HyperbolaDetector(options).detect(gpr.channels.at(0), prep, "bscan_mixed_clay");
}

// All four objects, within the 2 cm, velocity +6 %. Depths (measured): pipe +0.4, PVC
// +1.8, stone +0.5, board +1.4 cm (before the envelope lag, bscan_prep.h: +1.1, +2.4, +1.4,
// +1.9).
TEST(GprMaxReference, ShippedParNetFindsEveryObjectInMixedClay) {
  EXPECT_EQ(clayObjectsFound(detectMixedClay(true), 0.02), 4);
}

// Reflection times picked on the envelope lag the arrivals: taken as they are, every top comes
// out deeper (measured: 1.7 cm in the mean, against 1.0 with the lag taken out).
TEST(GprMaxReference, TheEnvelopeLagBringsTheClayTopsUp) {
  const auto meanDepthError = [](const DetectionResult& r) {
    double sum = 0.0;
    int n = 0;
    for (const ClayObject& o : kMixedClay)
      if (const Detection* hit = clayHit(r, o)) {
        sum += hit->depth_m - o.depth_m;
        ++n;
      }
    EXPECT_EQ(n, 4);
    return sum / std::max(n, 1);
  };
  const double taken_out = meanDepthError(detectMixedClay(true));
  const double as_picked = meanDepthError(detectMixedClay(true, 0.0));
  std::cout << "mean depth error: lag taken out " << taken_out << " m, as picked " << as_picked
            << " m\n";
  EXPECT_GT(as_picked, taken_out + 0.003);
  EXPECT_LT(std::abs(taken_out), 0.012);
}

// Without the straight-ray fallback the refracted model cannot fit the clay's reflections (an
// air gap of a fortieth of a wavelength: the antenna is coupled into the ground).
TEST(GprMaxReference, RefractedFitAloneLosesTheClayObjects) {
  const DetectionResult r = detectMixedClay(false);
  int near = 0;
  for (const ClayObject& o : kMixedClay)
    near += std::any_of(r.detections.begin(), r.detections.end(), [&](const Detection& d) {
      return std::abs(d.apex_trace - o.trace) <= 1.0;
    });
  EXPECT_LE(near, 1);
}

// A gprMax model no detector has seen: examples/models/street_crossing.in, run by gprmap's FDTD
// engine (which agrees with gprMax 3.1.7 to 0.0007 % on the reference models). Dry sand eps_r 4
// (v = 0.1499 m/ns) over wet sand, antennas 5 mm above the ground at y 0.70, first midpoint at
// x 0.175, 3 cm steps: steel main r 6 cm at x 0.45 (0.275 m along the line, top 0.22 m deep),
// water-filled PVC pipe r 4.5 cm at x 0.95 (0.775 m, 0.175 m), cable r 1.2 cm at x 1.30
// (1.125 m, 0.128 m).
struct Expected {
  const char* name;
  double x_m, depth_m;
};
const Expected kStreetCrossing[] = {
    {"steel main", 0.275, 0.22}, {"water-filled PVC pipe", 0.775, 0.175}, {"cable", 1.125, 0.128}};

DetectionResult detectStreetCrossing(DetectMethod method) {
  static const Radargram rg = [] {
    const auto path =
        std::filesystem::path(GPRMAP_SOURCE_DIR) / "examples/models/street_crossing.in";
    const sim::FdtdModel model = sim::FdtdModel::build(sim::parseGprMaxInput(path), 45);
    return io::toRadargram(sim::toGprMaxOutput(model, sim::simulate(model)), path.string(), "Ez");
  }();
  DetectorOptions options;
  options.method = method;
  BscanPrepOptions prep;
  prep.antenna_height_m = 0.005;
  return HyperbolaDetector(options).detect(rg, prep, "street_crossing.in");
}

std::vector<std::string> expectObjects(const DetectionResult& r,
                                       std::vector<std::string> required) {
  std::vector<std::string> found;
  for (const Expected& e : kStreetCrossing) {
    for (const Detection& d : r.detections) {
      if (std::abs(d.x_m - e.x_m) > 0.03) continue;
      found.push_back(e.name);
      EXPECT_NEAR(d.depth_m, e.depth_m, 0.02) << e.name;
      EXPECT_NEAR(d.velocity_m_per_ns, 0.1499, 0.1 * 0.1499) << e.name;
    }
  }
  for (const std::string& name : required)
    EXPECT_NE(std::find(found.begin(), found.end(), name), found.end()) << name << " not found";
  return found;
}

TEST(UnseenGprMaxModel, ClassicalFindsTheMainAndTheCable) {
  expectObjects(detectStreetCrossing(DetectMethod::kClassical), {"steel main", "cable"});
}

// The shipped ParNet finds all three (the cable unfitted: its flanks run off the line's end, so
// its depth comes from the line's velocity).
TEST(UnseenGprMaxModel, ShippedParNetFindsAllThreeObjects) {
  expectObjects(detectStreetCrossing(DetectMethod::kParNet),
                {"steel main", "water-filled PVC pipe", "cable"});
}

TEST(Detectors, EmptyResultOnALineWithoutObjects) {
  // Layer-free, object-free noise: a clear "nothing here", not an error.
  Radargram rg(256, 64, 5e-11);
  std::uint64_t state = 12345;
  for (float& v : rg.data()) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    v = static_cast<float>((state >> 40) % 2001) / 1000.0f - 1.0f;
  }
  BscanPrepOptions prep;
  prep.trace_spacing_m = 0.02;
  prep.frequency_hz = 800e6;
  for (DetectMethod m : {DetectMethod::kClassical, DetectMethod::kParNet}) {
    DetectorOptions options;
    options.method = m;
    EXPECT_TRUE(HyperbolaDetector(options).detect(rg, prep, "noise").detections.empty())
        << detectMethodName(m);
  }
}

TEST(Detectors, MissingOrForeignWeightsAreOneLineErrors) {
  DetectorOptions options;
  options.parnet_weights = "/nonexistent/parnet.pt";
  EXPECT_THROW(HyperbolaDetector{options}, IoError);
  const auto bogus = std::filesystem::temp_directory_path() / "gprmap_bogus_weights.pt";
  { std::ofstream(bogus) << "not a checkpoint"; }
  options.parnet_weights = bogus;
  EXPECT_THROW(HyperbolaDetector{options}, FormatError);
  std::filesystem::remove(bogus);
}

// The shipped weights on a scene they never saw: scene_0003 of the held-out set (`dataset make
// --seed 901`, loamy sand, 4 objects, 13 labelled hyperbolas on 8 lines), rebuilt here with the
// same seed and plan. Measured: ParNet F1 0.83 (10 hits, 11 detections), the classical detector
// 0.70 (7 hits, 7 detections); models/parnet.md has the whole held-out sets.
TEST(ShippedParNet, BeatsTheClassicalDetectorOnAHeldOutScene) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  const std::vector<LabelledLine> lines = loadLabelledLines(folder);
  ASSERT_EQ(lines.size(), 8u);
  DetectorOptions options;
  const DetectionScores parnet = evaluateDetector(HyperbolaDetector(options), lines);
  options.method = DetectMethod::kClassical;
  const DetectionScores classical = evaluateDetector(HyperbolaDetector(options), lines);
  std::cout << toJson(parnet).dump() << "\n" << toJson(classical).dump() << "\n";
  EXPECT_EQ(parnet.labels, 13u);
  EXPECT_GE(parnet.f1, 0.78);
  EXPECT_GT(parnet.f1, classical.f1 + 0.05);
}

// A line that recorded nothing (every sample zero) is scored as a line without detections: its
// labels are misses, the other lines score as before.
TEST(Detectors, ASilentLineIsScoredWithoutDetections) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  std::vector<LabelledLine> lines = loadLabelledLines(folder);
  DetectorOptions options;
  options.method = DetectMethod::kClassical;
  const HyperbolaDetector detector(options);
  EvaluationOptions eval;
  eval.survey_velocity = false;  // each line on its own: the other lines' scores cannot move
  const DetectionScores full = evaluateDetector(detector, lines, eval);
  const std::vector<LabelledLine> before = lines;
  const std::size_t k = gprmap::testing::silenceFirstLabelledLine(lines);
  ASSERT_LT(k, lines.size());
  const DetectionScores alone =
      evaluateDetector(detector, std::vector<LabelledLine>{before[k]}, eval);
  const DetectionScores silent = evaluateDetector(detector, lines, eval);
  EXPECT_EQ(full.silent_lines, 0u);
  EXPECT_EQ(silent.silent_lines, 1u);
  EXPECT_EQ(silent.lines, lines.size());
  EXPECT_EQ(silent.labels, full.labels);
  EXPECT_EQ(silent.hits, full.hits - alone.hits);
  EXPECT_EQ(silent.detections, full.detections - alone.detections);
  EXPECT_EQ(toJson(silent).at("silent_lines"), 1);
}

// The survey's velocity on the same held-out scene: the fits of its eight lines pooled
// (applySurveyVelocity) against each line's own few. Measured: survey velocity 0.1028 m/ns against
// the labels' median 0.1069 (-3.8 %); median depth error 1.07 cm against 2.56 cm line by line,
// velocity error 0.040 against 0.093.
TEST(ShippedParNet, TheSurveysVelocitySteadiesTheDepthsOfAHeldOutScene) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  const std::vector<LabelledLine> lines = loadLabelledLines(folder);
  const HyperbolaDetector detector{DetectorOptions{}};
  std::vector<DetectionResult> results;
  std::vector<double> true_velocities;
  for (const LabelledLine& line : lines) {
    results.push_back(detector.detect(line.radargram, prepOptions(line), line.bscan.string()));
    for (const HyperbolaLabel& h : line.hyperbolas) true_velocities.push_back(h.velocity_m_per_ns);
  }
  std::sort(true_velocities.begin(), true_velocities.end());
  const double truth = true_velocities[true_velocities.size() / 2];
  std::vector<DetectionResult*> survey;
  for (DetectionResult& r : results) survey.push_back(&r);
  const std::optional<double> v = applySurveyVelocity(survey, detector.options().survey_velocity);
  ASSERT_TRUE(v.has_value());
  for (const DetectionResult& r : results)
    for (const Detection& d : r.detections) {
      EXPECT_EQ(d.velocity_m_per_ns, *v);
      EXPECT_EQ(d.velocity_source, VelocitySource::kSurvey);
    }
  EvaluationOptions by_line;
  by_line.survey_velocity = false;
  const DetectionScores line_scores = evaluateDetector(detector, lines, by_line);
  const DetectionScores survey_scores = evaluateDetector(detector, lines);
  std::cout << "survey velocity " << *v << " (labels " << truth << "); median depth error "
            << survey_scores.median_depth_error_cm << " cm (by line "
            << line_scores.median_depth_error_cm << "), velocity error "
            << survey_scores.median_velocity_error << " (" << line_scores.median_velocity_error
            << ")\n";
  EXPECT_NEAR(*v / truth, 1.0, 0.05);
  EXPECT_EQ(survey_scores.hits, line_scores.hits);  // the same detections, other depths
  EXPECT_LT(survey_scores.median_depth_error_cm, line_scores.median_depth_error_cm);
  EXPECT_LE(survey_scores.median_velocity_error, 0.05);
  // The survey's own line in the scores: its velocity against its scored labels' median.
  std::vector<double> scored;
  for (const LabelledLine& line : lines)
    for (const HyperbolaLabel& h : line.hyperbolas)
      if (h.apex_in_line) scored.push_back(h.velocity_m_per_ns);
  std::sort(scored.begin(), scored.end());
  const double scored_median =
      scored.size() % 2 ? scored[scored.size() / 2]
                        : 0.5 * (scored[scored.size() / 2 - 1] + scored[scored.size() / 2]);
  ASSERT_EQ(survey_scores.surveys.size(), 1u);
  const SurveyVelocityOutcome& outcome = survey_scores.surveys.front();
  EXPECT_EQ(outcome.survey, folder.string());
  ASSERT_TRUE(outcome.velocity_m_per_ns.has_value());
  EXPECT_DOUBLE_EQ(*outcome.velocity_m_per_ns, *v);
  EXPECT_GE(outcome.evidence, 3u);
  EXPECT_EQ(outcome.labels, scored.size());
  EXPECT_NEAR(outcome.label_median_m_per_ns, scored_median, 1e-12);
  EXPECT_NEAR(survey_scores.median_survey_velocity_error,
              std::abs(*v - scored_median) / scored_median, 1e-12);
  EXPECT_LE(survey_scores.median_survey_velocity_error, 0.05);
  EXPECT_EQ(survey_scores.surveys_with_velocity, 1u);
  EXPECT_TRUE(line_scores.surveys.empty());  // line by line: no survey velocity
}

// Labels the data does not show are left out of the score when asked, and listed among the
// misses (with details) otherwise: an invented label in the quiet time before the first arrival
// is faint (its contrast below 1 row RMS), neither a miss nor a match, while the scene's real
// labels keep their hits.
TEST(Evaluation, FaintLabelsAreLeftOutWhenAsked) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  std::vector<LabelledLine> lines = loadLabelledLines(folder);
  ASSERT_FALSE(lines.empty());
  HyperbolaLabel invented = lines[0].hyperbolas.empty() ? HyperbolaLabel{} : lines[0].hyperbolas[0];
  invented.apex = {5.0, 0.2};
  invented.left = {0.0, 0.4};
  invented.right = {10.0, 0.4};
  BscanPrepOptions prep;
  prep.time_zero_ns = lines[0].time_zero_ns;
  const PreparedBscan b = prepareBscan(lines[0].radargram, prep, "line 0");
  EXPECT_LT(labelContrast(b, invented), 1.0);
  lines[0].hyperbolas.push_back(invented);

  DetectorOptions options;
  options.method = DetectMethod::kClassical;
  const HyperbolaDetector detector(options);
  EvaluationOptions every;
  every.details = true;
  const DetectionScores all = evaluateDetector(detector, lines, every);
  EvaluationOptions visible;
  visible.min_label_contrast = 1.0;
  const DetectionScores shown = evaluateDetector(detector, lines, visible);
  EXPECT_EQ(all.faint_labels, 0u);
  EXPECT_EQ(all.labels, 14u);
  EXPECT_GE(shown.faint_labels, 1u);
  EXPECT_EQ(shown.labels + shown.faint_labels, all.labels);
  EXPECT_EQ(shown.hits, all.hits);
  EXPECT_GT(shown.recall, all.recall);
  // The details name the invented label among the misses, with its contrast.
  bool listed = false;
  for (const LineOutcome& o : all.outcomes)
    for (const LineOutcome::Miss& m : o.missed)
      listed = listed || (m.apex.trace == 5.0 && m.apex.time_ns == 0.2 && m.contrast < 1.0);
  EXPECT_TRUE(listed);
  EXPECT_TRUE(shown.outcomes.empty());  // not asked for
}

TEST(ParNetTraining, LossFallsInAFewSteps) {
  const auto folder = testing::simulatedSurvey("train", 424242, "dry_sand");
  ParNetTrainingOptions o;
  o.data = {folder};
  o.output = std::filesystem::temp_directory_path() /
             ("gprmap_parnet_smoke_" + std::to_string(::getpid()) + ".pt");
  o.epochs = 1;
  o.steps_per_epoch = 40;
  o.batch = 4;
  o.threads = 1;
  o.seed = 3;
  // A copy of the survey with one line's samples all zeroed (a fast-mode line over a homogeneous
  // soil with nothing beneath it records nothing): that line is left out, not an error.
  const auto silent = folder.parent_path() / (folder.filename().string() + "_silent");
  std::filesystem::remove_all(silent);
  std::filesystem::copy(folder, silent, std::filesystem::copy_options::recursive);
  gprmap::testing::silenceGprMaxFile(silent / "line_000.out");
  o.data.push_back(silent);
  const ParNetTrainingReport r = trainParNet(o);
  EXPECT_EQ(r.silent_lines, 1u);
  EXPECT_EQ(r.lines, 2 * loadLabelledLines(folder).size() - 1);
  std::filesystem::remove_all(silent);
  ASSERT_EQ(r.step_loss.size(), 40u);
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) {
    first += r.step_loss[static_cast<std::size_t>(i)];
    last += r.step_loss[r.step_loss.size() - 1 - static_cast<std::size_t>(i)];
  }
  EXPECT_LT(last, 0.8 * first);
  EXPECT_TRUE(std::filesystem::exists(o.output));
  // The weights it wrote load back into a detector.
  DetectorOptions options;
  options.parnet_weights = o.output;
  EXPECT_NO_THROW(HyperbolaDetector{options});
  std::filesystem::remove(o.output);
}

TEST(ParNetTraining, ImpossibleOptionsAreRejectedBeforeAnyWork) {
  ParNetTrainingOptions o;
  EXPECT_THROW(trainParNet(o), ConfigError);
  o.data = {"/nonexistent"};
  o.output = "/tmp/x.pt";
  o.batch = 0;
  EXPECT_THROW(trainParNet(o), ConfigError);
  o.batch = 4;
  EXPECT_THROW(trainParNet(o), IoError);
}

}  // namespace
}  // namespace gprmap::detect
