// The apex classifier: its patch geometry, the shipped weights on a held-out scene and on
// gprMax's own B-scans, its training, and bad input.

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../support/silent_line.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/apex_classifier.h"
#include "gprmap/detect/apex_classifier_training.h"
#include "gprmap/detect/detector.h"
#include "gprmap/detect/evaluation.h"
#include "simulated_survey.h"

namespace gprmap::detect {
namespace {

// An image of 100 rows x 80 columns, 0.2 ns rows, two traces 1 cm apart per column, time zero at
// 1 ns, whose pixels hold their own coordinates (row in the amplitude channel, column in the
// envelope's).
PreparedBscan coordinateImage() {
  PreparedBscan b;
  b.trace_spacing_m = 0.01;
  b.time_zero_s = 1e-9;
  b.rows = 100;
  b.cols = 80;
  b.row_dt_s = 0.2e-9;
  b.column_traces = 2.0;
  b.image.resize(2u * 100u * 80u);
  for (int r = 0; r < b.rows; ++r)
    for (int c = 0; c < b.cols; ++c) {
      b.image[std::size_t(r) * 80 + c] = float(r);
      b.image[8000 + std::size_t(r) * 80 + c] = float(c);
    }
  return b;
}

float patchAt(const ApexPatch& p, int channel, int row, int col) {
  return p.values[(std::size_t(channel) * kPatchRows + row) * kPatchCols + col];
}

TEST(ApexPatch, TheApexFallsOnItsRowAndColumnAndTheOutsideIsZero) {
  const PreparedBscan b = coordinateImage();
  // Apex at trace 60 (column 30), 6 ns (row 30; 5 ns two-way), 0.1 m/ns.
  const ApexPatch p = apexPatch(b, {60.0, 6.0}, 0.1);
  ASSERT_EQ(p.values.size(), std::size_t(kPatchChannels) * kPatchRows * kPatchCols);
  EXPECT_EQ(patchAt(p, 0, kPatchRowsAbove, kPatchCols / 2), 30.0f);
  EXPECT_EQ(patchAt(p, 1, kPatchRowsAbove, kPatchCols / 2), 30.0f);
  EXPECT_EQ(patchAt(p, 0, kPatchRowsAbove + 10, kPatchCols / 2 + 5), 40.0f);
  EXPECT_EQ(patchAt(p, 1, kPatchRowsAbove + 10, kPatchCols / 2 + 5), 35.0f);
  // The point scatterer's curve: on the apex's row at its column, and 10 columns (0.2 m) away at
  // sqrt(5^2 + 4^2) = 6.40 ns two-way, 1.40 ns later: row 7.02 below.
  EXPECT_FLOAT_EQ(patchAt(p, 2, kPatchRowsAbove, kPatchCols / 2), 1.0f);
  EXPECT_LT(patchAt(p, 2, kPatchRowsAbove + 1, kPatchCols / 2), 0.4f);
  EXPECT_GT(patchAt(p, 2, kPatchRowsAbove + 7, kPatchCols / 2 + 10), 0.99f);
  EXPECT_GT(patchAt(p, 2, kPatchRowsAbove + 7, kPatchCols / 2 - 10), 0.99f);
  EXPECT_LT(patchAt(p, 2, kPatchRowsAbove + 6, kPatchCols / 2 + 10), 0.4f);
  // Near the image's corner the patch runs out of it on both axes: zeros there.
  const ApexPatch corner = apexPatch(b, {2.0, 0.4}, 0.1);                    // column 1, row 2
  EXPECT_EQ(patchAt(corner, 0, 0, 0), 0.0f);                                 // row -10, column -23
  EXPECT_EQ(patchAt(corner, 1, kPatchRowsAbove, kPatchCols / 2 - 2), 0.0f);  // column -1
  EXPECT_EQ(patchAt(corner, 0, kPatchRowsAbove + 3, kPatchCols / 2 + 4), 5.0f);
  EXPECT_EQ(patchAt(corner, 1, kPatchRowsAbove + 3, kPatchCols / 2 + 4), 5.0f);
}

TEST(ApexClassifier, MissingOrForeignWeightsAreOneLineErrors) {
  EXPECT_THROW(ApexClassifier{"/nonexistent/apex_classifier.pt"}, IoError);
  const auto bogus = std::filesystem::temp_directory_path() /
                     ("gprmap_bogus_apex_" + std::to_string(::getpid()) + ".pt");
  { std::ofstream(bogus) << "not a checkpoint"; }
  EXPECT_THROW(ApexClassifier{bogus}, FormatError);
  // ParNet's weights are another architecture.
  EXPECT_THROW(ApexClassifier{defaultParNetWeights()}, FormatError);
  std::filesystem::remove(bogus);
  DetectorOptions options;
  options.apex_classifier_weights = "/nonexistent/apex_classifier.pt";
  EXPECT_THROW(HyperbolaDetector{options}, IoError);
  options.classify_apexes = false;
  EXPECT_NO_THROW(HyperbolaDetector{options});
}

// The shipped weights on a scene they never saw: scene_0003 of the held-out set (`dataset make
// --seed 901`, loamy sand; a pipe and a cable among its objects), rebuilt with the same seed and
// plan as test_detectors.cpp's held-out test. At the labelled apexes, and at ParNet's hits with
// the velocities the detector estimates.
TEST(ShippedApexClassifier, ClassesTheUtilitiesOfAHeldOutScene) {
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  const std::vector<LabelledLine> lines = loadLabelledLines(folder);
  const ApexClassifier classifier(defaultApexClassifierWeights());
  const ApexClassifierScores s = scoreApexClassifier(classifier, lines, 2.0);
  const DetectionScores parnet = evaluateDetector(HyperbolaDetector(DetectorOptions{}), lines);
  std::cout << "labelled apexes " << toJson(s.apexes).dump() << "\nobjects "
            << toJson(s.objects).dump() << "\nparnet hits " << toJson(parnet.classes).dump()
            << "\n";
  // Measured: 12 of the 13 visible apexes right (a pipe's called a void), every pipe and cable
  // among them (12 of 12); the three objects (a pipe, two cables) right by their votes; ParNet's
  // 10 hits all right (5 pipes, 5 cables).
  EXPECT_EQ(s.apexes.total(), 13u);
  EXPECT_GE(s.apexes.accuracy(), 0.84);
  EXPECT_GE(s.apexes.pipeCableAccuracy(), 0.9);
  EXPECT_EQ(s.objects.total(), 3u);
  EXPECT_EQ(s.objects.accuracy(), 1.0);
  EXPECT_EQ(parnet.classes.total(), parnet.hits);
  EXPECT_GE(parnet.classes.pipeCableAccuracy(), 0.9);

  // A line that recorded nothing is passed over: the other lines' apexes are scored as before.
  std::vector<LabelledLine> with_silent = lines;
  const std::size_t k = gprmap::testing::silenceFirstLabelledLine(with_silent);
  ASSERT_LT(k, with_silent.size());
  const ApexClassifierScores alone =
      scoreApexClassifier(classifier, std::vector<LabelledLine>{lines[k]}, 2.0);
  const ApexClassifierScores rest = scoreApexClassifier(classifier, with_silent, 2.0);
  EXPECT_EQ(rest.apexes.total(), s.apexes.total() - alone.apexes.total());
}

TEST(ApexClassifierTraining, LossFallsInAFewSteps) {
  // A smoke test, not a training: the scene with the most objects the other tests simulate.
  const auto folder =
      testing::simulatedSurvey("heldout", 901002706, "", 3.0, (3.0 - 0.4) / 3, 3, 10);
  ApexClassifierTrainingOptions o;
  o.data = {folder};
  o.output = std::filesystem::temp_directory_path() /
             ("gprmap_apex_smoke_" + std::to_string(::getpid()) + ".pt");
  o.rounds = 2;
  o.steps = 60;
  o.batch = 16;
  o.threads = 1;
  o.seed = 3;
  const ApexClassifierTrainingReport r = trainApexClassifier(o);
  ASSERT_EQ(r.step_loss.size(), 60u);
  EXPECT_EQ(r.patches, 26u);  // 13 visible labels, twice
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) {
    first += r.step_loss[static_cast<std::size_t>(i)];
    last += r.step_loss[r.step_loss.size() - 1 - static_cast<std::size_t>(i)];
  }
  EXPECT_LT(last, 0.8 * first);
  // The weights it wrote load back and class the scene's own apexes mostly right.
  const ApexClassifier trained(o.output);
  const ApexClassifierScores s = scoreApexClassifier(trained, loadLabelledLines(folder), 2.0);
  EXPECT_GT(s.apexes.total(), 5u);
  EXPECT_GE(s.apexes.accuracy(), 0.6);
  EXPECT_GT(s.objects.total(), 1u);
  EXPECT_LT(s.objects.total(), s.apexes.total());  // objects are crossed by several lines
  std::filesystem::remove(o.output);
}

TEST(ApexClassifierTraining, ImpossibleOptionsAreRejectedBeforeAnyWork) {
  ApexClassifierTrainingOptions o;
  EXPECT_THROW(trainApexClassifier(o), ConfigError);
  o.data = {"/nonexistent"};
  o.output = "/tmp/x.pt";
  o.batch = 1;
  EXPECT_THROW(trainApexClassifier(o), ConfigError);
  o.batch = 16;
  o.jitter_rows = 100;
  EXPECT_THROW(trainApexClassifier(o), ConfigError);
  o.jitter_rows = 2;
  EXPECT_THROW(trainApexClassifier(o), IoError);  // the data folder is not there
}

}  // namespace
}  // namespace gprmap::detect
