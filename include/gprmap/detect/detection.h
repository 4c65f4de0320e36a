#pragma once
/// \file
/// A detected reflection hyperbola. Traces are fractional indices from 0; times are on the data's
/// time axis (sample index times dt) in ns; distances along the line in metres.

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

namespace gprmap::detect {

struct ImagePoint {
  double trace = 0.0;
  double time_ns = 0.0;
};

struct TraceTimeBox {
  double trace_min = 0.0, trace_max = 0.0, time_min_ns = 0.0, time_max_ns = 0.0;
  double iou(const TraceTimeBox& other) const;
};

/// What a detector proposes before the physical fit: a box, three keypoints (left end, apex,
/// right end) and a score in [0, 1].
struct Candidate {
  TraceTimeBox box;
  std::array<ImagePoint, 3> keypoints;
  double score = 0.0;
  const ImagePoint& apex() const { return keypoints[1]; }
};

/// Where a detection's velocity (and hence its depth) comes from.
enum class VelocitySource {
  kOwnFit,  ///< its own hyperbola's fit
  kLine,    ///< the line's velocity from all its hyperbolas (physical_fit.h, lineVelocity)
  kSurvey,  ///< the survey's, from the hyperbolas of all its lines (detector.h,
            ///< applySurveyVelocity)
  kGiven,   ///< given by the user
  /// None yet, no depth: waits for the survey's (DetectorOptions::defer_to_survey_velocity)
  kNone,
};
const char* velocitySourceName(VelocitySource source);

/// A candidate after the physical fit (physical_fit.h).
struct Detection {
  Candidate candidate;
  double apex_trace = 0.0;  ///< of the fitted curve
  /// Of the fitted curve at its apex, a picked (envelope-peak) time: it lies about the envelope's
  /// lag (BscanPrepOptions::pick_lag_periods) after the reflection's arrival, where labels and
  /// ParNet's keypoints put it (0.23 ns at 800 MHz in the median; models/parnet.md). Depths take
  /// the lag out of it. An unfitted detection's is its keypoint's, already an arrival, yet its
  /// depth takes the lag out as well (lag * v / 2 shallow; models/parnet.md, "Apex times as
  /// arrivals").
  double apex_time_ns = 0.0;
  double x_m = 0.0;  ///< apex position along the line
  /// Of the object's top below the ground surface; below the antennas when the B-scan's antenna
  /// height (BscanPrepOptions::antenna_height_m) is 0.
  double depth_m = 0.0;
  double velocity_m_per_ns = 0.0;           ///< used for the depth
  double apparent_velocity_m_per_ns = 0.0;  ///< of its own fit (higher for oblique pipes)
  VelocitySource velocity_source = VelocitySource::kOwnFit;
  std::optional<double> radius_m;  ///< where the fit could resolve it
  double depth_sigma_m = 0.0, velocity_sigma_m_per_ns = 0.0;
  bool fitted = true;  ///< false: a candidate scored without the fit (eval detect --candidates)
  /// A flat reflection (physical_fit.h, PhysicalFitOptions::flat_reflections): flatter than any
  /// soil's hyperbola, a flat reflector's top such as a board's; unfitted.
  bool flat = false;
  int picked_traces = 0;  ///< traces whose reflection time entered the fit
  /// Probability of each object class from the B-scan around the apex (apex_classifier.h; index =
  /// class id - 1, soil excluded); empty where no classifier ran.
  std::vector<float> class_probability;
  std::vector<ImagePoint> curve;  ///< the fitted curve over the picked traces
};

/// Non-maximum suppression: keeps the best-scoring candidates whose boxes overlap no better one
/// by more than `iou_threshold`.
std::vector<Candidate> suppressOverlaps(std::vector<Candidate> candidates, double iou_threshold);

nlohmann::json toJson(const Detection& d);
nlohmann::json toJson(const std::vector<Detection>& detections);

}  // namespace gprmap::detect
