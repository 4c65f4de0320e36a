// What a detector is scored against where a reflection has no single earliest point: a flat
// reflector's top (a board's), and a hyperbola whose apex lies beyond the line's end.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "gprmap/core/classes.h"
#include "gprmap/detect/detector.h"
#include "gprmap/detect/evaluation.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/detect/physical_fit.h"
#include "simulated_survey.h"

namespace gprmap::detect {
namespace {

/// One line over a horizontal board (60 cm along the line, 32 cm deep) and a steel pipe, in loamy
/// sand, fast mode at 800 MHz, written once per process.
std::filesystem::path boardSurvey() {
  return testing::fastSurveyOf("board_line", R"({
    "name": "a board", "extent": {"x_m": 3.0, "y_m": 2.0, "depth_m": 1.0},
    "ground": {"type": "flat"}, "soil": {"preset": "loamy_sand"},
    "objects": [
      {"id": "board", "class": "board", "shape": "box", "centre_m": [1.9, 1.0, -0.34],
       "size_m": [0.6, 0.3, 0.04], "material": "wood"},
      {"id": "pipe", "class": "pipe", "shape": "cylinder", "p1_m": [0.9, 0.2, -0.3],
       "p2_m": [0.9, 1.8, -0.3], "radius_m": 0.03, "material": "steel"}]})",
                               testing::oneLinePlan({0.3, 1.0}, {2.7, 1.0}, 20));
}

// The board's top draws a flat reflection, flatter than any soil's hyperbola: the point fit runs
// to the fastest velocity and fails. Kept as a flat reflection, a candidate whose apex keypoint
// lies near the board's edge is found at the middle of its top (the label's apex,
// ground_truth.h), unfitted, with no depth until a velocity is given; dropped, nothing is found.
TEST(FlatReflection, ABoardIsFoundAtTheMiddleOfItsTop) {
  const std::vector<LabelledLine> lines = loadLabelledLines(boardSurvey());
  ASSERT_EQ(lines.size(), 1u);
  const HyperbolaLabel& board = testing::labelOf(lines[0], "board");
  EXPECT_NEAR(board.x_m, 1.9 - 0.3, 0.03);  // the label: the top's middle

  const PreparedBscan b = prepareBscan(lines[0].radargram, prepOptions(lines[0]), "board line");
  // The label's keypoints, its apex moved 20 cm towards the board's left edge.
  Candidate c = testing::candidateOf(board, 0.5);
  c.keypoints[1].trace -= 10.0;
  PhysicalFitOptions options;
  const std::optional<Detection> kept = fitDetection(b, c, options);
  ASSERT_TRUE(kept.has_value());
  std::cout << toJson(*kept).dump() << "\n";
  EXPECT_FALSE(kept->fitted);
  EXPECT_TRUE(kept->flat);
  EXPECT_NEAR(kept->apex_trace, board.apex.trace, 3.0);
  EXPECT_NEAR(kept->apex_time_ns, board.apex.time_ns, 0.5);
  options.velocity_m_per_ns = board.velocity_m_per_ns;
  const std::optional<Detection> deep = fitDetection(b, c, options);
  ASSERT_TRUE(deep.has_value());
  EXPECT_NEAR(deep->depth_m, board.depth_m, 0.02);
  options = PhysicalFitOptions{};
  options.flat_reflections = false;
  EXPECT_FALSE(fitDetection(b, c, options).has_value());

  // The detector gives it the line's velocity, the pipe's fit; alone on a line, no velocity, no
  // depth: dropped.
  DetectorOptions detector_options;
  detector_options.method = DetectMethod::kClassical;
  detector_options.classify_apexes = false;
  const HyperbolaDetector detector(detector_options);
  EXPECT_TRUE(detector.fitCandidates(b, {c}).empty());
  const Candidate p = testing::candidateOf(testing::labelOf(lines[0], "pipe"), 0.9);
  const std::vector<Detection> both = detector.fitCandidates(b, {p, c});
  ASSERT_EQ(both.size(), 2u);
  const Detection& flat = both[1];  // by apex trace
  EXPECT_FALSE(flat.fitted);
  EXPECT_EQ(flat.velocity_source, VelocitySource::kLine);
  EXPECT_EQ(flat.velocity_m_per_ns, both[0].velocity_m_per_ns);
  EXPECT_NEAR(flat.depth_m,
              depthFromApexTime(b, flat.x_m, flat.apex_time_ns * 1e-9, flat.velocity_m_per_ns),
              1e-9);

  // Alone on a line of a survey, it waits for the survey's velocity: another line's pipe gives
  // it (here the same B-scan stands for that line); a survey without any fit drops it.
  detector_options.defer_to_survey_velocity = true;
  const HyperbolaDetector surveying(detector_options);
  DetectionResult alone{b, {c}, surveying.fitCandidates(b, {c})};
  ASSERT_EQ(alone.detections.size(), 1u);
  EXPECT_EQ(alone.detections[0].velocity_source, VelocitySource::kNone);
  DetectionResult other{b, {p}, surveying.fitCandidates(b, {p})};
  ASSERT_EQ(other.detections.size(), 1u);
  EXPECT_TRUE(other.detections[0].fitted);
  DetectionResult unplaced = alone;
  const std::optional<double> v = surveying.applySurveyVelocity({&alone, &other});
  ASSERT_TRUE(v.has_value());
  ASSERT_EQ(alone.detections.size(), 1u);
  const Detection& placed = alone.detections[0];
  EXPECT_EQ(placed.velocity_source, VelocitySource::kSurvey);
  EXPECT_EQ(placed.velocity_m_per_ns, *v);
  // Measured 3.2 cm shallow: the pipe's own fit, 2 cm above loamy sand, is 13 % slow (0.092
  // against 0.106 m/ns; the refracted air-gap model, models/parnet.md "Envelope lag").
  EXPECT_NEAR(placed.depth_m, board.depth_m, 0.035);
  EXPECT_FALSE(surveying.applySurveyVelocity({&unplaced}).has_value());
  EXPECT_TRUE(unplaced.detections.empty());
}

/// One line over two steel pipes in loamy sand, fast mode at 800 MHz: one 4 cm from the line's
/// start, one in mid-line; written once per process.
std::filesystem::path pipeNearTheStartSurvey() {
  return testing::fastSurveyOf("pipe_near_start", R"({
    "name": "a pipe near the line's start", "extent": {"x_m": 3.0, "y_m": 2.0, "depth_m": 1.0},
    "ground": {"type": "flat"}, "soil": {"preset": "loamy_sand"},
    "objects": [
      {"id": "edge", "class": "pipe", "shape": "cylinder", "p1_m": [0.34, 0.2, -0.45],
       "p2_m": [0.34, 1.8, -0.45], "radius_m": 0.03, "material": "steel"},
      {"id": "middle", "class": "pipe", "shape": "cylinder", "p1_m": [2.1, 0.2, -0.3],
       "p2_m": [2.1, 1.8, -0.3], "radius_m": 0.03, "material": "steel"}]})",
                               testing::oneLinePlan({0.3, 1.0}, {2.7, 1.0}, 20));
}

// A pipe 2 traces inside the line: the fit from its label's keypoints has picks on one flank
// only, its apex extrapolated. Refused, the detector keeps the confident candidate unfitted at
// its own apex, its depth from the line's velocity (the other pipe's fit, both flanks picked).
// Measured: the one-sided fit's apex 2.45 (label 2.50), its velocity 0.088 m/ns (label 0.106).
TEST(OneSidedFit, AnApexNearTheLinesEndRestsOnTheCandidate) {
  const std::vector<LabelledLine> lines = loadLabelledLines(pipeNearTheStartSurvey());
  ASSERT_EQ(lines.size(), 1u);
  const HyperbolaLabel& edge = testing::labelOf(lines[0], "edge");
  const HyperbolaLabel& middle = testing::labelOf(lines[0], "middle");
  const Candidate edge_candidate = testing::candidateOf(edge, 0.95);
  const Candidate middle_candidate = testing::candidateOf(middle, 0.95);
  EXPECT_NEAR(edge.apex.trace, 2.0, 1.0);
  const PreparedBscan b = prepareBscan(lines[0].radargram, prepOptions(lines[0]), "edge line");
  PhysicalFitOptions options;
  EXPECT_FALSE(fitDetection(b, edge_candidate, options).has_value());
  const std::optional<Detection> mid = fitDetection(b, middle_candidate, options);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->apex_trace, middle.apex.trace, 1.0);
  options.min_picks_each_side = 0;
  const std::optional<Detection> extrapolated = fitDetection(b, edge_candidate, options);
  ASSERT_TRUE(extrapolated.has_value());
  std::cout << "one-sided fit: apex trace " << extrapolated->apex_trace << " (label "
            << edge.apex.trace << "), velocity " << extrapolated->apparent_velocity_m_per_ns
            << " (label " << edge.velocity_m_per_ns << ")\n";

  DetectorOptions detector_options;
  detector_options.method = DetectMethod::kClassical;
  detector_options.classify_apexes = false;
  const HyperbolaDetector detector(detector_options);
  const std::vector<Detection> found =
      detector.fitCandidates(b, {edge_candidate, middle_candidate});
  ASSERT_EQ(found.size(), 2u);
  const Detection& kept = found[0];  // by apex trace
  EXPECT_FALSE(kept.fitted);
  EXPECT_EQ(kept.apex_trace, edge.apex.trace);
  EXPECT_EQ(kept.velocity_source, VelocitySource::kLine);
  EXPECT_EQ(kept.velocity_m_per_ns, found[1].velocity_m_per_ns);
  EXPECT_NEAR(kept.depth_m,
              depthFromApexTime(b, kept.x_m, kept.apex_time_ns * 1e-9, kept.velocity_m_per_ns),
              1e-9);
}

// A label whose apex lies at or beyond the line's end (its flank alone is in the data) is left
// out of the score like a faint one: missing it is no miss, a detection matched to it neither a
// hit nor a false alarm; `score_apexes_outside_line` scores it as before.
TEST(Evaluation, ApexesBeyondTheLineAreLeftOutUnlessAsked) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  std::vector<LabelledLine> lines = loadLabelledLines(folder);
  DetectorOptions options;
  options.method = DetectMethod::kClassical;
  options.classify_apexes = false;
  const HyperbolaDetector detector(options);
  EvaluationOptions every;
  every.score_apexes_outside_line = true;
  const DetectionScores before = evaluateDetector(detector, lines, every);
  ASSERT_GE(before.hits, 1u);
  // Flag one label that a detection hits as if its apex lay beyond the line.
  bool flagged = false;
  for (LabelledLine& line : lines) {
    const DetectionResult r = detector.detect(line.radargram, prepOptions(line), "");
    for (HyperbolaLabel& h : line.hyperbolas)
      for (const Detection& d : r.detections)
        if (!flagged && std::abs(d.apex_trace - h.apex.trace) <= 1.0 &&
            std::abs(d.apex_time_ns - h.apex.time_ns) <= 0.3)
          h.apex_in_line = false, flagged = true;
  }
  ASSERT_TRUE(flagged);
  const DetectionScores scored = evaluateDetector(detector, lines, every);
  const DetectionScores left_out = evaluateDetector(detector, lines);
  EXPECT_EQ(scored.hits, before.hits);
  EXPECT_EQ(scored.labels, before.labels);
  EXPECT_EQ(left_out.outside_labels, 1u);
  EXPECT_EQ(left_out.labels, before.labels - 1);
  EXPECT_EQ(left_out.hits, before.hits - 1);
  EXPECT_EQ(left_out.detections, before.detections - 1);
  EXPECT_EQ(toJson(left_out).at("apex_outside_line_labels_left_out"), 1);
}

}  // namespace
}  // namespace gprmap::detect
