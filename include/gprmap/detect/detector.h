#pragma once
/// \file
/// Hyperbola detection from end to end: prepare the B-scan (bscan_prep.h), propose candidates
/// with ParNet or the classical detector, fit each physically (physical_fit.h), keep the best
/// of detections that describe the same reflection and classify each (apex_classifier.h).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gprmap/detect/apex_classifier.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/classical_detector.h"
#include "gprmap/detect/detection.h"
#include "gprmap/detect/parnet.h"
#include "gprmap/detect/physical_fit.h"

namespace gprmap::detect {

enum class DetectMethod { kParNet, kClassical };
DetectMethod detectMethodFromName(const std::string& name);  ///< "parnet" | "classical"
const char* detectMethodName(DetectMethod method);

struct DetectorOptions {
  DetectMethod method = DetectMethod::kParNet;
  std::filesystem::path parnet_weights;  ///< empty = defaultParNetWeights()
  ParNetOptions parnet;
  /// Give every detection its class probabilities (apex_classifier.h).
  bool classify_apexes = true;
  std::filesystem::path apex_classifier_weights;  ///< empty = defaultApexClassifierWeights()
  ClassicalOptions classical;
  PhysicalFitOptions fit;
  /// Fitted detections closer than this many traces and half a period are the same reflection.
  double duplicate_traces = 3.0;
  /// Depths from the line's velocity (lineVelocity) rather than each hyperbola's own fit.
  bool use_line_velocity = true;
  /// How a survey's velocity is taken from the fits of all its lines (applySurveyVelocity): a
  /// higher quantile than one line's, chosen on training scenes 0-11 (models/parnet.md).
  LineVelocityOptions survey_velocity = {0.35};
  /// A candidate at least this confident whose physical fit fails (too few picks along a faint
  /// or crowded flank) stays a detection, unfitted: its apex where the detector put it, its depth
  /// from the given or the line's velocity (none: it is dropped). Above 1: never. 0.9, chosen with
  /// ParNetOptions::score_threshold (models/parnet.md).
  double unfitted_min_score = 0.9;
  /// A reflection beneath another (apexes this many traces apart or closer, at least two periods
  /// later) that curves about as sharply as a repeat of the upper one's curve would is its echo
  /// (a multiple, ringing): it is dropped. A deeper object at the same velocity curves less and
  /// stays (detector.cpp, echoBeneath, has the test). Where either is unfitted the curvature
  /// cannot tell, and the lower one is dropped. 0: keep every reflection.
  double echo_traces = 3.0;
  /// The caller gives the survey's velocity afterwards (HyperbolaDetector::applySurveyVelocity):
  /// on a line whose own fits give no velocity, flat reflections and confident unfitted
  /// candidates are kept without a depth (VelocitySource::kNone) for the survey's to place, not
  /// dropped. Off (a single B-scan): they are dropped.
  bool defer_to_survey_velocity = false;
};

struct DetectionResult {
  PreparedBscan bscan;
  std::vector<Candidate> candidates;  ///< before the fit
  std::vector<Detection> detections;  ///< by apex trace
};

class HyperbolaDetector {
 public:
  explicit HyperbolaDetector(const DetectorOptions& options);
  ~HyperbolaDetector();
  HyperbolaDetector(HyperbolaDetector&&) noexcept;

  DetectionResult detect(const Radargram& radargram, const BscanPrepOptions& prep,
                         const std::string& what) const;
  /// The physical fits of `candidates` (physical_fit.h), one detection per reflection, depths from
  /// one velocity (see DetectorOptions), sorted by apex trace; confident candidates the fit
  /// cannot confirm are kept unfitted (DetectorOptions::unfitted_min_score).
  std::vector<Detection> fitCandidates(const PreparedBscan& bscan,
                                       const std::vector<Candidate>& candidates) const;
  /// Gives every detection of a survey's `lines` the survey's velocity (the free
  /// applySurveyVelocity below, with DetectorOptions::survey_velocity) and classes the detections
  /// that waited for it (DetectorOptions::defer_to_survey_velocity); where the survey has no
  /// velocity, those are dropped.
  std::optional<double> applySurveyVelocity(const std::vector<DetectionResult*>& lines) const;
  const DetectorOptions& options() const { return options_; }

 private:
  DetectorOptions options_;
  std::unique_ptr<ParNetDetector> parnet_;
  std::unique_ptr<ApexClassifier> classifier_;
};

/// Gives every detection of a survey's `lines` the survey's velocity (applyLineVelocity,
/// VelocitySource::kSurvey) and returns it: the quantile (LineVelocityOptions) of the
/// well-determined fits of all its lines, which cross the same soil; pooled, the few fits of each
/// line steady each other. nullopt, and nothing changed, where no line has such a fit.
std::optional<double> applySurveyVelocity(const std::vector<DetectionResult*>& lines,
                                          const LineVelocityOptions& options = {});

}  // namespace gprmap::detect
