#include "gprmap/detect/detector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/units.h"
#include "numeric.h"

namespace gprmap::detect {

DetectMethod detectMethodFromName(const std::string& name) {
  if (name == "parnet") return DetectMethod::kParNet;
  if (name == "classical") return DetectMethod::kClassical;
  throw ConfigError(fmt::format("unknown detection method '{}' (known: parnet, classical)", name));
}

const char* detectMethodName(DetectMethod method) {
  return method == DetectMethod::kParNet ? "parnet" : "classical";
}

HyperbolaDetector::HyperbolaDetector(const DetectorOptions& options) : options_(options) {
  options_.fit.validate();
  options_.classical.validate();
  options::requireNonNegative("detect", "unfitted_min_score", options_.unfitted_min_score);
  if (options_.method == DetectMethod::kParNet)
    parnet_ = std::make_unique<ParNetDetector>(
        options_.parnet_weights.empty() ? defaultParNetWeights() : options_.parnet_weights,
        options_.parnet);
  if (options_.classify_apexes)
    classifier_ = std::make_unique<ApexClassifier>(options_.apex_classifier_weights.empty()
                                                       ? defaultApexClassifierWeights()
                                                       : options_.apex_classifier_weights,
                                                   options_.parnet.threads);
}

HyperbolaDetector::~HyperbolaDetector() = default;
HyperbolaDetector::HyperbolaDetector(HyperbolaDetector&&) noexcept = default;

DetectionResult HyperbolaDetector::detect(const Radargram& radargram, const BscanPrepOptions& prep,
                                          const std::string& what) const {
  DetectionResult result;
  result.bscan = prepareBscan(radargram, prep, what);
  result.candidates =
      parnet_ ? parnet_->detect(result.bscan) : detectClassical(result.bscan, options_.classical);
  result.detections = fitCandidates(result.bscan, result.candidates);
  if (classifier_) classifier_->classify(result.bscan, result.detections);
  return result;
}

std::vector<Detection> HyperbolaDetector::fitCandidates(
    const PreparedBscan& bscan, const std::vector<Candidate>& candidates) const {
  std::vector<Detection> all;
  std::vector<Candidate> unfitted;
  for (const Candidate& c : candidates) {
    if (auto d = fitDetection(bscan, c, options_.fit))
      all.push_back(*d);
    else if (c.score >= options_.unfitted_min_score)
      unfitted.push_back(c);
  }
  // Candidates of one reflection fit to the same apex: keep the best-scoring one.
  std::stable_sort(all.begin(), all.end(), [](const Detection& a, const Detection& b) {
    return a.candidate.score > b.candidate.score;
  });
  std::vector<Detection> kept;
  const double half_period_ns = units::sToNs(0.5 / bscan.frequency_hz);
  const auto duplicate = [&](double apex_trace, double apex_time_ns) {
    return std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return std::abs(k.apex_trace - apex_trace) < options_.duplicate_traces &&
             std::abs(k.apex_time_ns - apex_time_ns) < half_period_ns;
    });
  };
  for (const Detection& d : all)
    if (!duplicate(d.apex_trace, d.apex_time_ns)) kept.push_back(d);
  // Depths from one velocity: a given one is in every fit already; else the line's, else each
  // fit's own.
  std::optional<double> velocity = options_.fit.velocity_m_per_ns;
  if (!velocity && options_.use_line_velocity) {
    velocity = lineVelocity(bscan, kept);
    if (velocity) applyLineVelocity(bscan, *velocity, kept);
  }
  // Flat reflections (physical_fit.h) take their depth from a velocity: none, no depth.
  if (!velocity)
    kept.erase(
        std::remove_if(kept.begin(), kept.end(), [](const Detection& d) { return !d.fitted; }),
        kept.end());
  if (velocity) {
    std::stable_sort(unfitted.begin(), unfitted.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    for (const Candidate& c : unfitted) {
      if (duplicate(c.apex().trace, c.apex().time_ns)) continue;
      Detection d;
      d.candidate = c;
      d.fitted = false;
      d.apex_trace = c.apex().trace;
      d.apex_time_ns = c.apex().time_ns;
      d.x_m = distanceAtTrace(bscan.x_m, d.apex_trace);
      d.depth_m = depthFromApexTime(bscan, d.x_m, units::nsToS(d.apex_time_ns), *velocity);
      d.velocity_m_per_ns = *velocity;
      d.velocity_source =
          options_.fit.velocity_m_per_ns ? VelocitySource::kGiven : VelocitySource::kLine;
      kept.push_back(d);
    }
  }
  std::sort(kept.begin(), kept.end(),
            [](const Detection& a, const Detection& b) { return a.apex_trace < b.apex_trace; });
  return kept;
}

std::optional<double> applySurveyVelocity(const std::vector<DetectionResult*>& lines,
                                          const LineVelocityOptions& options) {
  std::vector<double> v;
  for (const DetectionResult* line : lines) {
    const std::vector<double> own = velocityEvidence(line->bscan, line->detections, options);
    v.insert(v.end(), own.begin(), own.end());
  }
  if (v.empty()) return std::nullopt;
  const double velocity = quantile(std::move(v), options.quantile);
  for (DetectionResult* line : lines)
    applyLineVelocity(line->bscan, velocity, line->detections, VelocitySource::kSurvey);
  return velocity;
}

}  // namespace gprmap::detect
