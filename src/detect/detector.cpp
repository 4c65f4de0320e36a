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
  result.detections = fitCandidates(result.bscan, result.candidates);
  return result;
}

std::vector<Detection> HyperbolaDetector::fitCandidates(
    const PreparedBscan& bscan, const std::vector<Candidate>& candidates) const {
  std::vector<Detection> all;
  for (const Candidate& c : candidates)
    if (auto d = fitDetection(bscan, c, options_.fit)) all.push_back(*d);
  // Candidates of one reflection fit to the same apex: keep the best-scoring one.
  std::stable_sort(all.begin(), all.end(), [](const Detection& a, const Detection& b) {
    return a.candidate.score > b.candidate.score;
  });
  std::vector<Detection> kept;
  const double half_period_ns = units::sToNs(0.5 / bscan.frequency_hz);
  for (const Detection& d : all) {
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return std::abs(k.apex_trace - d.apex_trace) < options_.duplicate_traces &&
             std::abs(k.apex_time_ns - d.apex_time_ns) < half_period_ns;
    });
    if (!duplicate) kept.push_back(d);
  }
  // Depths from one velocity: a given one is in every fit already; else the line's, else each
  // fit's own.
  if (!options_.fit.velocity_m_per_ns && options_.use_line_velocity)
    if (const auto velocity = lineVelocity(bscan, kept)) applyLineVelocity(bscan, *velocity, kept);
  std::sort(kept.begin(), kept.end(),
            [](const Detection& a, const Detection& b) { return a.apex_trace < b.apex_trace; });
  return kept;
}

}  // namespace gprmap::detect
