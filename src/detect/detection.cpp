#include "gprmap/detect/detection.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "gprmap/core/classes.h"
#include "gprmap/detect/apex_classifier.h"

namespace gprmap::detect {

double TraceTimeBox::iou(const TraceTimeBox& o) const {
  const double w = std::min(trace_max, o.trace_max) - std::max(trace_min, o.trace_min);
  const double h = std::min(time_max_ns, o.time_max_ns) - std::max(time_min_ns, o.time_min_ns);
  if (w <= 0 || h <= 0) return 0.0;
  const double inter = w * h;
  const double a = (trace_max - trace_min) * (time_max_ns - time_min_ns);
  const double b = (o.trace_max - o.trace_min) * (o.time_max_ns - o.time_min_ns);
  return inter / std::max(a + b - inter, 1e-12);
}

std::vector<Candidate> suppressOverlaps(std::vector<Candidate> candidates, double iou_threshold) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Candidate> kept;
  for (const Candidate& c : candidates) {
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Candidate& k) {
      return k.box.iou(c.box) > iou_threshold;
    });
    if (!overlaps) kept.push_back(c);
  }
  return kept;
}

const char* velocitySourceName(VelocitySource source) {
  switch (source) {
    case VelocitySource::kOwnFit:
      return "own_fit";
    case VelocitySource::kLine:
      return "line";
    case VelocitySource::kSurvey:
      return "survey";
    case VelocitySource::kGiven:
      return "given";
    case VelocitySource::kNone:
      return "none";
  }
  return "own_fit";
}

nlohmann::json toJson(const Detection& d) {
  const Candidate& c = d.candidate;
  nlohmann::json keypoints = nlohmann::json::array();
  for (const ImagePoint& p : c.keypoints) keypoints.push_back({p.trace, p.time_ns});
  nlohmann::json classes = nullptr, probability = nullptr;
  if (!d.class_probability.empty()) {
    probability = nlohmann::json::object();
    for (std::size_t k = 0; k < d.class_probability.size(); ++k)
      probability[className(static_cast<int>(k) + 1)] = d.class_probability[k];
    classes = className(static_cast<int>(mostProbableIndex(d.class_probability)) + 1);
  }
  // An unfitted detection has no fit of its own: no apparent velocity and no uncertainties.
  const auto ownFit = [&](double value) {
    return d.fitted ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  return {{"apex_trace", d.apex_trace},
          {"apex_time_ns", d.apex_time_ns},
          {"x_m", d.x_m},
          {"depth_m", d.depth_m},
          {"depth_sigma_m", ownFit(d.depth_sigma_m)},
          {"velocity_m_per_ns", d.velocity_m_per_ns},
          {"velocity_sigma_m_per_ns", ownFit(d.velocity_sigma_m_per_ns)},
          {"apparent_velocity_m_per_ns", ownFit(d.apparent_velocity_m_per_ns)},
          {"velocity_source", velocitySourceName(d.velocity_source)},
          {"radius_m", d.radius_m ? nlohmann::json(*d.radius_m) : nlohmann::json(nullptr)},
          {"score", c.score},
          {"fitted", d.fitted},
          {"flat", d.flat},
          {"picked_traces", d.picked_traces},
          {"box", {c.box.trace_min, c.box.trace_max, c.box.time_min_ns, c.box.time_max_ns}},
          {"keypoints", keypoints},
          {"class", classes},
          {"class_probability", probability}};
}

nlohmann::json toJson(const std::vector<Detection>& detections) {
  nlohmann::json out = nlohmann::json::array();
  for (const Detection& d : detections) out.push_back(toJson(d));
  return out;
}

}  // namespace gprmap::detect
