#pragma once
/// \file
/// Training the apex classifier (apex_classifier.h; `gprmap train apex-classifier`) on labelled
/// simulated lines, and scoring it at labelled apexes. The first round takes every line as
/// simulated, each further round augments it once (augmentation.h, seeded); each round prepares
/// the lines as detection does and cuts the patch of each visible
/// label (label_contrast.h) around its apex, moved by up to `jitter_columns` image columns and
/// `jitter_rows` rows as a detector's apex is, its point-scatterer channel at the label's velocity
/// off by `velocity_jitter`; the steps then draw batches from all rounds' patches (half of them
/// mirrored along the line) and take Adam steps on the class-weighted, label-smoothed
/// cross-entropy (weights: inverse class frequency, normalized), with the learning rate on a
/// cosine from `learning_rate` to 5 % of it.
/// The weights are written atomically at the end.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gprmap/detect/apex_classifier.h"
#include "gprmap/detect/labelled_lines.h"

namespace gprmap::detect {

struct ApexClassifierTrainingOptions {
  std::vector<std::filesystem::path> data;  ///< data set or survey folders
  std::filesystem::path output;             ///< weights file to write
  int rounds = 4;                           ///< augmented copies of every line
  int steps = 3000;
  int batch = 64;
  double learning_rate = 2e-3;
  std::uint64_t seed = 1;
  int threads = 0;
  bool augment = true;
  double min_label_contrast = 2.0;  ///< fainter labels are not seen, so not learnt
  int jitter_columns = 2;
  int jitter_rows = 2;
  /// The point-scatterer channel's velocity: the label's times 1 + a normal jitter of this
  /// standard deviation (a survey's velocity is known to a few per cent).
  double velocity_jitter = 0.05;
  double label_smoothing = 0.1;  ///< of the cross-entropy, so that votes stay calibrated
  void validate() const;
};

struct ApexClassifierTrainingReport {
  std::size_t lines = 0, patches = 0;
  std::array<std::size_t, kApexClasses> patches_per_class{};
  std::vector<double> step_loss;
  double seconds = 0.0;
};

/// `log`, if given, receives a line every few hundred steps.
ApexClassifierTrainingReport trainApexClassifier(
    const ApexClassifierTrainingOptions& options,
    const std::function<void(const std::string&)>& log = {});

struct ApexClassifierScores {
  ClassConfusion apexes;  ///< every visible labelled apex on its own
  /// Every scene object (a survey folder's object id) by the summed log probabilities of its
  /// visible apexes over the lines that cross it, as a linked run is classed (survey/classify.h).
  ClassConfusion objects;
};

/// The classifier at the labelled apexes of `lines` (labels at least `min_label_contrast`
/// visible), unaugmented.
ApexClassifierScores scoreApexClassifier(const ApexClassifier& classifier,
                                         const std::vector<LabelledLine>& lines,
                                         double min_label_contrast);

}  // namespace gprmap::detect
