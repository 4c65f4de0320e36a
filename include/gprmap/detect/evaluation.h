#pragma once
/// \file
/// Scoring a detector on labelled lines (`gprmap eval detect`). A hit is a detection whose apex
/// lies within `max_trace_error` traces and `max_time_error_ns` of a labelled apex, matched one to
/// one (closest pairs first). Errors are taken over the hits. Labels fainter than
/// `min_label_contrast` (label_contrast.h), and labels whose apex lies at or beyond the line's
/// end (HyperbolaLabel::apex_in_line), are left out: missing one is no miss, and a detection
/// matched to one is neither a hit nor a false alarm.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/detect/apex_classifier.h"
#include "gprmap/detect/detector.h"
#include "gprmap/detect/labelled_lines.h"

namespace gprmap::detect {

struct EvaluationOptions {
  double max_trace_error = 3.0;
  double max_time_error_ns = 1.0;
  /// Score the physical fit alone: the candidates are the labels' own keypoints and boxes
  /// (method "fit-only"), so that its errors are seen apart from the detector's.
  bool labelled_candidates = false;
  /// Score the detector's candidates before the physical fit (apex = the candidate's apex
  /// keypoint; no depth or velocity), so that the detector is seen apart from the fit.
  bool raw_candidates = false;
  double min_label_contrast = 0.0;  ///< 0: every label counts
  /// Score the labels whose apex lies at or beyond the line's end as well (a detector sees only
  /// their flank).
  bool score_apexes_outside_line = false;
  bool details = false;  ///< keep every line's misses and false alarms
  /// Depths from the survey's velocity (detector.h, applySurveyVelocity, with the detector's
  /// options) instead of each line's: the lines of one folder are one survey.
  bool survey_velocity = true;
  /// Every line prepared with this envelope lag (BscanPrepOptions::pick_lag_periods).
  double pick_lag_periods = BscanPrepOptions{}.pick_lag_periods;
};

/// One survey's velocity (EvaluationOptions::survey_velocity: the lines of one folder) against
/// its labels': the error that every depth of the survey shares.
struct SurveyVelocityOutcome {
  std::string survey;                       ///< the folder
  std::optional<double> velocity_m_per_ns;  ///< none where no fit gave evidence
  std::size_t evidence = 0;                 ///< fits pooled (physical_fit.h, velocityEvidence)
  std::size_t labels = 0;                   ///< scored labels of its lines
  double label_median_m_per_ns = 0;         ///< their true velocities' median
  /// |velocity - median| / median; 0 without a velocity or labels.
  double relativeError() const;
};

/// What a detector got wrong on one line (EvaluationOptions::details).
struct LineOutcome {
  std::string bscan;
  struct Miss {
    ImagePoint apex;
    int class_id = 0;
    double contrast = 0.0;  ///< label_contrast.h
  };
  std::vector<Miss> missed;
  std::vector<Detection> false_alarms;
};

struct DetectionScores {
  std::string method;
  std::size_t lines = 0, labels = 0, detections = 0, hits = 0;
  std::size_t faint_labels = 0;    ///< left out (below min_label_contrast)
  std::size_t outside_labels = 0;  ///< left out (apex at or beyond the line's end)
  /// Lines whose every sample is zero, scored without detections: their labels are misses, or
  /// faint ones left out where min_label_contrast is set (the data shows none of them).
  std::size_t silent_lines = 0;
  double min_label_contrast = 0.0;
  double precision = 0, recall = 0, f1 = 0;
  double median_horizontal_error_cm = 0, median_depth_error_cm = 0;
  double median_apex_time_bias_ns = 0;  ///< signed: detection minus label
  double p95_depth_error_cm = 0;
  double p95_relative_depth_error = 0;    ///< 95th percentile of |error| / true depth
  double fraction_within_15_percent = 0;  ///< of hits with depth error within 15 % of depth
  double median_velocity_error = 0;       ///< relative, |v - v_true| / v_true
  double median_velocity_bias = 0;        ///< signed, (v - v_true) / v_true
  double median_depth_bias_cm = 0;        ///< signed: detection minus label (+: too deep)
  double p95_velocity_error = 0;
  /// Median over the surveys with a velocity and labels of SurveyVelocityOutcome::relativeError:
  /// how far the surveys' own velocities are from their soils', apart from each object's.
  double median_survey_velocity_error = 0;
  std::size_t surveys_with_velocity = 0, surveys_without_velocity = 0;
  double seconds_per_bscan = 0;
  /// Labelled class against the apex classifier's (apex_classifier.h) over the hits it classed.
  ClassConfusion classes;
  std::vector<LineOutcome> outcomes;  ///< lines with a miss or a false alarm (details only)
  std::vector<SurveyVelocityOutcome> surveys;  ///< with survey_velocity, one a folder
};

/// Runs `detector` on every line (with the line's known time zero and antenna height).
DetectionScores evaluateDetector(const HyperbolaDetector& detector,
                                 const std::vector<LabelledLine>& lines,
                                 const EvaluationOptions& options = {});

nlohmann::json toJson(const DetectionScores& scores);

}  // namespace gprmap::detect
