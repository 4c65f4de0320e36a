// Completion data sets from simulated surveys (pipeline/detected_completion.h): the sparse cloud
// the method makes (ParNet's apexes at the survey's velocity, placed with the poses) against the
// survey's labelled apexes, on the four-line survey of examples/scenes/street_crossing.json.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/silent_line.h"
#include "../support/temp_folder.h"
#include "gprmap/complete/evaluation.h"
#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/sparse_synthesis.h"
#include "gprmap/core/error.h"
#include "gprmap/pipeline/detected_completion.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"

namespace gprmap::pipeline {
namespace {

namespace fs = std::filesystem;
const fs::path kExamples = fs::path(GPRMAP_SOURCE_DIR) / "examples";

const fs::path& streetCrossingSurvey() {
  static const fs::path folder = [] {
    const sim::Scene scene = sim::Scene::load(kExamples / "scenes" / "street_crossing.json");
    nlohmann::json plan_json;
    std::ifstream(kExamples / "surveys" / "street_crossing_grid.json") >> plan_json;
    const sim::SurveyPlan plan =
        sim::SurveyPlan::fromJson(plan_json, scene, "street_crossing_grid.json");
    const fs::path out = gprmap::testing::processTempFolder("gprmap_detected_completion_survey");
    sim::SurveySimulationOptions o;
    o.mode = sim::SurveySimulationOptions::Mode::kFast;
    sim::simulateSurvey(scene, plan, plan_json, out, o);
    return out;
  }();
  return folder;
}

TEST(DetectedCompletion, ParNetApexesLieOnTheObjectsTheySaw) {
  const fs::path out = gprmap::testing::processTempFolder("gprmap_detected_completion_parnet");
  const fs::path truth_out = gprmap::testing::processTempFolder("gprmap_detected_completion_truth");
  DetectedCompletionOptions o;
  const DetectedCompletionSummary s =
      writeDetectedCompletionDataset(streetCrossingSurvey(), out, o);
  o.truth_apexes = true;
  const DetectedCompletionSummary t =
      writeDetectedCompletionDataset(streetCrossingSurvey(), truth_out, o);
  EXPECT_EQ(s.scenes, 1);
  EXPECT_EQ(s.lines, 4);
  // Three objects under four lines; ParNet maps the main and the PVC pipe on every line and the
  // cable on three (models/parnet.md).
  EXPECT_EQ(t.apexes, 12);
  EXPECT_EQ(t.matched, t.apexes);
  EXPECT_GE(s.apexes, 10);
  EXPECT_LE(s.apexes, 13);
  EXPECT_GE(s.matched, s.apexes - 1);

  const auto detected = complete::readCompletionDataset(out);
  const auto labelled = complete::readCompletionDataset(truth_out);
  ASSERT_EQ(detected.size(), 1u);
  ASSERT_EQ(labelled.size(), 1u);
  EXPECT_EQ(detected[0].dense.size(), labelled[0].dense.size());
  EXPECT_GT(detected[0].dense.size(), 1000u);
  // Each detected apex of an object lies near one of that object's labelled apexes: the
  // detector's errors along the line and in depth (survey velocity) are a few centimetres, the
  // cable's the largest (its fit is unresolved; measured 5.3 and 8.0 cm, the pipes' 1.0-5.4 cm).
  std::vector<double> offsets;
  for (const io::LabelledPoint& p : detected[0].sparse) {
    if (p.instance < 0) continue;
    double best = 1e9;
    for (const io::LabelledPoint& q : labelled[0].sparse)
      if (q.instance == p.instance)
        best = std::min(best, double((q.position_m - p.position_m).norm()));
    offsets.push_back(best);
  }
  ASSERT_GE(offsets.size(), 9u);
  std::sort(offsets.begin(), offsets.end());
  EXPECT_LT(offsets.back(), 0.1);
  EXPECT_LT(offsets[offsets.size() / 2], 0.04);

  // Both complete into a cloud nearer the truth than the apexes alone.
  complete::CompletionEvalOptions eval;
  eval.networks = {{"gprnet", complete::defaultGprNetWeights()}};
  eval.threshold_m = 0.05;
  for (const auto* data : {&detected, &labelled}) {
    const complete::CompletionEvaluation e = complete::evaluateCompletion(*data, eval);
    const complete::CloudMetrics& net = e.methods[0].mean.all;
    const complete::CloudMetrics& sparse = e.methods[2].mean.all;
    EXPECT_LT(net.gt_pred_cm2, sparse.gt_pred_cm2);
    EXPECT_GT(net.f_score, sparse.f_score);
  }
}

TEST(DetectedCompletion, ASilentLineGivesNoApexesAndTheOthersTheirs) {
  const fs::path dir = gprmap::testing::processTempFolder("gprmap_detected_completion_silent");
  fs::copy(streetCrossingSurvey(), dir / "survey", fs::copy_options::recursive);
  gprmap::testing::silenceGprMaxFile(dir / "survey" / "line_001.out");
  DetectedCompletionOptions o;
  o.detector.method = detect::DetectMethod::kClassical;
  const DetectedCompletionSummary full =
      writeDetectedCompletionDataset(streetCrossingSurvey(), dir / "full", o);
  const DetectedCompletionSummary s =
      writeDetectedCompletionDataset(dir / "survey", dir / "silent", o);
  EXPECT_EQ(s.lines, 4);
  EXPECT_EQ(full.silent_lines, 0);
  EXPECT_EQ(s.silent_lines, 1);
  EXPECT_GT(s.apexes, 0);
  EXPECT_LT(s.apexes, full.apexes);
  ASSERT_EQ(complete::readCompletionDataset(dir / "silent").size(), 1u);
}

TEST(DetectedCompletion, BadSurveysAreOneLineErrorsAndWriteNothing) {
  const fs::path bad = gprmap::testing::processTempFolder("gprmap_detected_completion_bad");
  fs::copy(streetCrossingSurvey(), bad, fs::copy_options::recursive);
  DetectedCompletionOptions o;
  const fs::path out = bad / "out";
  // A trajectory without the scene frame's columns.
  {
    std::ifstream in(bad / "line_002.csv");
    std::string header, rest, line;
    std::getline(in, header);
    while (std::getline(in, line)) rest += line + "\n";
    in.close();
    header.replace(header.find("x_m"), 3, "u_m");
    std::ofstream(bad / "line_002.csv") << header << "\n" << rest;
  }
  try {
    writeDetectedCompletionDataset(bad, out, o);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line_002.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x_m"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  // Neither a data set nor a survey.
  EXPECT_THROW(writeDetectedCompletionDataset(bad / "nowhere", out, o), IoError);
  o.instance_match_m = -1.0;
  EXPECT_THROW(writeDetectedCompletionDataset(streetCrossingSurvey(), out, o), ConfigError);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace gprmap::pipeline
