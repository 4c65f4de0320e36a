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

namespace {

/// DetectorOptions::echo_traces: whether `lower` is an echo of `upper`. An echo repeats the
/// upper reflection's curve a delay later: the same moveout, a curvature 2 / (v^2 t) (apparent
/// velocity v, apex time t after time zero) equal to the upper one's; a deeper object at the same
/// velocity curves less, by t_upper / t_lower. The test is the geometric middle of the two.
bool echoBeneath(const Detection& lower, const Detection& upper, double echo_traces,
                 double period_ns, double time_zero_ns) {
  if (std::abs(lower.apex_trace - upper.apex_trace) > echo_traces ||
      lower.apex_time_ns < upper.apex_time_ns + 2.0 * period_ns)
    return false;
  if (!lower.fitted || !upper.fitted) return true;
  const double t_upper = std::max(upper.apex_time_ns - time_zero_ns, 1e-3);
  const double t_lower = std::max(lower.apex_time_ns - time_zero_ns, 1e-3);
  // Echo: v_lower = v_upper sqrt(t_upper / t_lower); deeper object: v_lower = v_upper.
  return lower.apparent_velocity_m_per_ns <
         upper.apparent_velocity_m_per_ns * std::pow(t_upper / t_lower, 0.25);
}

}  // namespace

HyperbolaDetector::HyperbolaDetector(const DetectorOptions& options) : options_(options) {
  options_.fit.validate();
  options_.classical.validate();
  options::requireNonNegative("detect", "unfitted_min_score", options_.unfitted_min_score);
  options::requireNonNegative("detect", "echo_traces", options_.echo_traces);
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
  // Flat reflections (physical_fit.h) and unfitted candidates take their depth from a velocity:
  // with none, they wait for the survey's (DetectorOptions::defer_to_survey_velocity) or go.
  const bool keep_unfitted = velocity || options_.defer_to_survey_velocity;
  if (!keep_unfitted)
    kept.erase(
        std::remove_if(kept.begin(), kept.end(), [](const Detection& d) { return !d.fitted; }),
        kept.end());
  if (!velocity)
    for (Detection& d : kept)
      if (!d.fitted) d.velocity_source = VelocitySource::kNone;
  if (keep_unfitted) {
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
      if (velocity) {
        d.depth_m = depthFromApexTime(bscan, d.x_m, units::nsToS(d.apex_time_ns), *velocity);
        d.velocity_m_per_ns = *velocity;
        d.velocity_source =
            options_.fit.velocity_m_per_ns ? VelocitySource::kGiven : VelocitySource::kLine;
      } else {
        d.velocity_source = VelocitySource::kNone;
      }
      kept.push_back(d);
    }
  }
  if (options_.echo_traces > 0) {
    const double period_ns = units::sToNs(1.0 / bscan.frequency_hz);
    const double time_zero_ns = units::sToNs(bscan.time_zero_s);
    std::vector<Detection> without_echoes;
    for (const Detection& d : kept)
      if (std::none_of(kept.begin(), kept.end(), [&](const Detection& upper) {
            return echoBeneath(d, upper, options_.echo_traces, period_ns, time_zero_ns);
          }))
        without_echoes.push_back(d);
    kept = std::move(without_echoes);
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

std::optional<double> HyperbolaDetector::applySurveyVelocity(
    const std::vector<DetectionResult*>& lines) const {
  const std::optional<double> velocity =
      detect::applySurveyVelocity(lines, options_.survey_velocity);
  for (DetectionResult* line : lines) {
    auto& d = line->detections;
    d.erase(std::remove_if(
                d.begin(), d.end(),
                [](const Detection& x) { return x.velocity_source == VelocitySource::kNone; }),
            d.end());
    if (classifier_ && !line->bscan.image.empty()) classifier_->classify(line->bscan, d);
  }
  return velocity;
}

}  // namespace gprmap::detect
