#include "gprmap/detect/detector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"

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
  if (options_.method == DetectMethod::kParNet)
    parnet_ = std::make_unique<ParNetDetector>(
        options_.parnet_weights.empty() ? defaultParNetWeights() : options_.parnet_weights,
        options_.parnet);
}

HyperbolaDetector::~HyperbolaDetector() = default;
HyperbolaDetector::HyperbolaDetector(HyperbolaDetector&&) noexcept = default;

DetectionResult HyperbolaDetector::detect(const Radargram& radargram, const BscanPrepOptions& prep,
                                          const std::string& what) const {
  DetectionResult result;
  result.bscan = prepareBscan(radargram, prep, what);
  result.candidates =
      parnet_ ? parnet_->detect(result.bscan) : detectClassical(result.bscan, options_.classical);
  std::vector<Detection> fitted;
  for (const Candidate& c : result.candidates)
    if (auto d = fitDetection(result.bscan, c, options_.fit)) fitted.push_back(*d);
  // Candidates of one reflection fit to the same apex: keep the best-scoring one.
  std::stable_sort(fitted.begin(), fitted.end(), [](const Detection& a, const Detection& b) {
    return a.candidate.score > b.candidate.score;
  });
  const double half_period_ns = units::sToNs(0.5 / result.bscan.frequency_hz);
  for (const Detection& d : fitted) {
    const bool duplicate =
        std::any_of(result.detections.begin(), result.detections.end(), [&](const Detection& k) {
          return std::abs(k.apex_trace - d.apex_trace) < options_.duplicate_traces &&
                 std::abs(k.apex_time_ns - d.apex_time_ns) < half_period_ns;
        });
    if (!duplicate) result.detections.push_back(d);
  }
  if (!options_.fit.velocity_m_per_ns && options_.use_line_velocity)
    if (const auto v = lineVelocity(result.detections))
      applyLineVelocity(result.bscan, *v, result.detections);
  std::sort(result.detections.begin(), result.detections.end(),
            [](const Detection& a, const Detection& b) { return a.apex_trace < b.apex_trace; });
  return result;
}

}  // namespace gprmap::detect
