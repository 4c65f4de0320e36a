// Reflections beneath another (DetectorOptions::echo_traces): one that repeats the upper one's
// curve later (a multiple) is dropped; a stone beneath a pipe curves less and stays.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "gprmap/detect/detector.h"
#include "gprmap/detect/labelled_lines.h"
#include "simulated_survey.h"

namespace gprmap::detect {
namespace {

/// One line across a steel pipe with a stone 40 cm beneath it in loamy sand (v 0.106 m/ns), fast
/// mode at 800 MHz, written once per process.
std::filesystem::path echoSurvey() {
  return testing::fastSurveyOf("echo_line", R"({
    "name": "echoes", "extent": {"x_m": 2.0, "y_m": 2.0, "depth_m": 1.2},
    "ground": {"type": "flat"}, "soil": {"preset": "loamy_sand"},
    "objects": [
      {"id": "steel", "class": "pipe", "shape": "cylinder", "p1_m": [0.9, 0.2, -0.35],
       "p2_m": [0.9, 1.8, -0.35], "radius_m": 0.05, "material": "steel"},
      {"id": "stone", "class": "stone", "shape": "sphere", "centre_m": [0.9, 1.0, -0.8],
       "radius_m": 0.05, "material": "stone"}]})",
                               testing::oneLinePlan({0.3, 1.0}, {1.7, 1.0}, 25));
}

/// A candidate on the label's near-apex part (three periods of moveout at 800 MHz), delayed.
Candidate candidateAt(const HyperbolaLabel& label, double delay_ns, double score) {
  Candidate c = testing::candidateOf(nearApexPart(label, 3.75), score);
  for (ImagePoint& k : c.keypoints) k.time_ns += delay_ns;
  c.box.time_min_ns += delay_ns;
  c.box.time_max_ns += delay_ns;
  return c;
}

const Detection* detectionNear(const std::vector<Detection>& detections, double trace,
                               double time_ns) {
  for (const Detection& d : detections)
    if (std::abs(d.apex_trace - trace) <= 3.0 && std::abs(d.apex_time_ns - time_ns) <= 1.0)
      return &d;
  return nullptr;
}

// The line with an echo added: the whole B-scan repeated 3.5 ns later at half its amplitude (a
// multiple repeats every reflection's curve a delay later). The steel pipe's echo is found with
// echo_traces 0 and dropped by default; the stone 40 cm beneath the pipe, which curves less than
// the pipe's echo would, stays.
TEST(Echoes, ARepeatedCurveIsDroppedAndAStoneBeneathAPipeStays) {
  const std::vector<LabelledLine> lines = loadLabelledLines(echoSurvey());
  ASSERT_EQ(lines.size(), 1u);
  const LabelledLine& line = lines[0];
  const HyperbolaLabel &steel = testing::labelOf(line, "steel"),
                       &stone = testing::labelOf(line, "stone");
  const double delay_ns = 3.5;
  Radargram echoed = line.radargram;
  const auto delay = static_cast<std::size_t>(std::lround(delay_ns * 1e-9 / echoed.dt_s()));
  for (std::size_t t = 0; t < echoed.traces(); ++t)
    for (std::size_t s = echoed.samples() - 1; s >= delay; --s)
      echoed.at(s, t) += 0.5f * line.radargram.at(s - delay, t);
  const PreparedBscan b = prepareBscan(echoed, prepOptions(line), "echo line");

  DetectorOptions options;
  options.method = DetectMethod::kClassical;
  options.classify_apexes = false;
  const std::vector<Candidate> candidates = {candidateAt(steel, 0.0, 0.9),
                                             candidateAt(stone, 0.0, 0.8),
                                             candidateAt(steel, delay_ns, 0.8)};
  options.echo_traces = 0.0;
  const std::vector<Detection> all = HyperbolaDetector(options).fitCandidates(b, candidates);
  for (const Detection& d : all) std::cout << toJson(d).dump() << "\n";
  ASSERT_EQ(all.size(), 3u);
  const Detection* echo = detectionNear(all, steel.apex.trace, steel.apex.time_ns + delay_ns);
  ASSERT_NE(echo, nullptr);
  EXPECT_TRUE(echo->fitted);
  const Detection* below = detectionNear(all, stone.apex.trace, stone.apex.time_ns);
  ASSERT_NE(below, nullptr);
  EXPECT_TRUE(below->fitted);

  options.echo_traces = 3.0;
  const std::vector<Detection> kept = HyperbolaDetector(options).fitCandidates(b, candidates);
  EXPECT_EQ(kept.size(), 2u);
  EXPECT_NE(detectionNear(kept, steel.apex.trace, steel.apex.time_ns), nullptr);
  EXPECT_NE(detectionNear(kept, stone.apex.trace, stone.apex.time_ns), nullptr);
  EXPECT_EQ(detectionNear(kept, steel.apex.trace, steel.apex.time_ns + delay_ns), nullptr);
}

}  // namespace
}  // namespace gprmap::detect
