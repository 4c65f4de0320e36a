#include "gprmap/detect/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/detect/label_contrast.h"
#include "numeric.h"

namespace gprmap::detect {
namespace {

/// The lines of one survey (one folder) get the survey's velocity; one outcome a survey, in
/// folder order, without its labels yet.
std::vector<SurveyVelocityOutcome> applySurveyVelocities(const HyperbolaDetector& detector,
                                                         const std::vector<LabelledLine>& lines,
                                                         std::vector<DetectionResult>& results) {
  std::map<std::filesystem::path, std::vector<DetectionResult*>> surveys;
  for (std::size_t i = 0; i < lines.size(); ++i)
    surveys[lines[i].bscan.parent_path()].push_back(&results[i]);
  std::vector<SurveyVelocityOutcome> outcomes;
  for (const auto& [folder, members] : surveys) {
    SurveyVelocityOutcome o;
    o.survey = folder.string();
    for (const DetectionResult* r : members)
      o.evidence +=
          velocityEvidence(r->bscan, r->detections, detector.options().survey_velocity).size();
    o.velocity_m_per_ns = detector.applySurveyVelocity(members);
    outcomes.push_back(std::move(o));
  }
  return outcomes;
}

/// Each survey's scored labels' median velocity, and the surveys' median error.
void scoreSurveyVelocities(const std::map<std::string, std::vector<double>>& label_velocities,
                           DetectionScores& s) {
  std::vector<double> errors;
  for (SurveyVelocityOutcome& o : s.surveys) {
    const auto found = label_velocities.find(o.survey);
    if (found != label_velocities.end() && !found->second.empty()) {
      o.labels = found->second.size();
      o.label_median_m_per_ns = quantile(found->second, 0.5);
    }
    if (!o.velocity_m_per_ns) {
      ++s.surveys_without_velocity;
      continue;
    }
    ++s.surveys_with_velocity;
    if (o.labels) errors.push_back(o.relativeError());
  }
  s.median_survey_velocity_error = quantile(errors, 0.5);
}

}  // namespace

double SurveyVelocityOutcome::relativeError() const {
  if (!velocity_m_per_ns || labels == 0 || label_median_m_per_ns <= 0) return 0.0;
  return std::abs(*velocity_m_per_ns - label_median_m_per_ns) / label_median_m_per_ns;
}

DetectionScores evaluateDetector(const HyperbolaDetector& detector,
                                 const std::vector<LabelledLine>& lines,
                                 const EvaluationOptions& options) {
  DetectionScores s;
  s.method = options.labelled_candidates ? "fit-only" : detectMethodName(detector.options().method);
  if (options.raw_candidates) s.method += "-candidates";
  s.min_label_contrast = options.min_label_contrast;
  std::vector<double> horizontal, depth, relative_depth, velocity, time_bias, velocity_bias,
      depth_bias;
  double seconds = 0.0;
  std::vector<DetectionResult> results;
  for (const LabelledLine& line : lines) {
    throwIfInterrupted("eval detect");
    BscanPrepOptions prep = prepOptions(line);
    prep.pick_lag_periods = options.pick_lag_periods;
    const auto start = std::chrono::steady_clock::now();
    DetectionResult r;
    if (!hasSignal(line.radargram)) {  // recorded nothing: no detections, as in the run
      ++s.silent_lines;
      results.push_back(std::move(r));
      continue;
    }
    if (options.labelled_candidates) {
      r.bscan = prepareBscan(line.radargram, prep, line.bscan.string());
      for (const HyperbolaLabel& h : line.hyperbolas) {
        Candidate c;
        c.keypoints = {h.left, h.apex, h.right};
        c.box = h.box;
        c.score = 1.0;
        r.candidates.push_back(c);
      }
      r.detections = detector.fitCandidates(r.bscan, r.candidates);
    } else {
      r = detector.detect(line.radargram, prep, line.bscan.string());
      if (options.raw_candidates) {
        r.detections.clear();
        for (const Candidate& c : r.candidates) {
          Detection d;
          d.candidate = c;
          d.fitted = false;
          d.apex_trace = c.apex().trace;
          d.apex_time_ns = c.apex().time_ns;
          d.x_m = distanceAtTrace(r.bscan.x_m, d.apex_trace);
          r.detections.push_back(d);
        }
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    results.push_back(std::move(r));
  }
  if (!options.raw_candidates && !detector.options().fit.velocity_m_per_ns) {
    if (options.survey_velocity)
      s.surveys = applySurveyVelocities(detector, lines, results);
    else if (detector.options().defer_to_survey_velocity)
      throw ConfigError(
          "eval detect: the detector leaves depths to the survey's velocity, which is off");
  }
  std::map<std::string, std::vector<double>> label_velocities;  // scored labels, by survey
  for (std::size_t line_index = 0; line_index < lines.size(); ++line_index) {
    const LabelledLine& line = lines[line_index];
    const DetectionResult& r = results[line_index];
    ++s.lines;
    // Each label's contrast, where the threshold or the details need it.
    std::vector<double> contrast(line.hyperbolas.size(), 0.0);  // 0 on a silent line
    if ((options.min_label_contrast > 0 || options.details) && !r.bscan.x_m.empty())
      for (std::size_t i = 0; i < contrast.size(); ++i)
        contrast[i] = labelContrast(r.bscan, line.hyperbolas[i]);
    std::vector<bool> left_out(line.hyperbolas.size());
    for (std::size_t i = 0; i < left_out.size(); ++i) {
      if (!options.score_apexes_outside_line && !line.hyperbolas[i].apex_in_line) {
        left_out[i] = true;
        ++s.outside_labels;
      } else if (options.min_label_contrast > 0 && contrast[i] < options.min_label_contrast) {
        left_out[i] = true;
        ++s.faint_labels;
      }
    }
    s.labels += line.hyperbolas.size() -
                static_cast<std::size_t>(std::count(left_out.begin(), left_out.end(), true));
    for (std::size_t i = 0; i < left_out.size(); ++i)
      if (!left_out[i])
        label_velocities[line.bscan.parent_path().string()].push_back(
            line.hyperbolas[i].velocity_m_per_ns);
    s.detections += r.detections.size();
    // Closest pairs first, one to one.
    struct Pair {
      double distance;
      std::size_t label, detection;
    };
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < line.hyperbolas.size(); ++i)
      for (std::size_t j = 0; j < r.detections.size(); ++j) {
        const double dtr = std::abs(r.detections[j].apex_trace - line.hyperbolas[i].apex.trace);
        const double dti = std::abs(r.detections[j].apex_time_ns - line.hyperbolas[i].apex.time_ns);
        if (dtr <= options.max_trace_error && dti <= options.max_time_error_ns)
          pairs.push_back({dtr / options.max_trace_error + dti / options.max_time_error_ns, i, j});
      }
    std::sort(pairs.begin(), pairs.end(),
              [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
    std::vector<bool> label_used(line.hyperbolas.size()), detection_used(r.detections.size());
    for (const Pair& p : pairs) {
      if (label_used[p.label] || detection_used[p.detection]) continue;
      label_used[p.label] = detection_used[p.detection] = true;
      if (left_out[p.label]) {
        --s.detections;  // neither a hit nor a false alarm
        continue;
      }
      ++s.hits;
      const HyperbolaLabel& h = line.hyperbolas[p.label];
      const Detection& d = r.detections[p.detection];
      if (!d.class_probability.empty() && h.class_id >= 1 && h.class_id <= kApexClasses)
        ++s.classes.counts[h.class_id - 1][mostProbableIndex(d.class_probability)];
      horizontal.push_back(std::abs(d.x_m - h.x_m) * 100.0);
      time_bias.push_back(d.apex_time_ns - h.apex.time_ns);
      if (options.raw_candidates) continue;  // no depth or velocity
      depth.push_back(std::abs(d.depth_m - h.depth_m) * 100.0);
      relative_depth.push_back(std::abs(d.depth_m - h.depth_m) / std::max(h.depth_m, 1e-3));
      velocity_bias.push_back((d.velocity_m_per_ns - h.velocity_m_per_ns) / h.velocity_m_per_ns);
      velocity.push_back(std::abs(velocity_bias.back()));
      depth_bias.push_back((d.depth_m - h.depth_m) * 100.0);
    }
    if (options.details) {
      LineOutcome outcome;
      outcome.bscan = line.bscan.string();
      for (std::size_t i = 0; i < label_used.size(); ++i)
        if (!label_used[i] && !left_out[i])
          outcome.missed.push_back(
              {line.hyperbolas[i].apex, line.hyperbolas[i].class_id, contrast[i]});
      for (std::size_t j = 0; j < detection_used.size(); ++j)
        if (!detection_used[j]) outcome.false_alarms.push_back(r.detections[j]);
      if (!outcome.missed.empty() || !outcome.false_alarms.empty())
        s.outcomes.push_back(std::move(outcome));
    }
  }
  s.precision = s.detections ? double(s.hits) / double(s.detections) : 0.0;
  s.recall = s.labels ? double(s.hits) / double(s.labels) : 0.0;
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  s.median_horizontal_error_cm = quantile(horizontal, 0.5);
  s.median_depth_error_cm = quantile(depth, 0.5);
  s.median_apex_time_bias_ns = quantile(time_bias, 0.5);
  s.p95_depth_error_cm = quantile(depth, 0.95);
  s.p95_relative_depth_error = quantile(relative_depth, 0.95);
  s.fraction_within_15_percent =
      relative_depth.empty() ? 0.0
                             : double(std::count_if(relative_depth.begin(), relative_depth.end(),
                                                    [](double e) { return e <= 0.15; })) /
                                   double(relative_depth.size());
  s.median_velocity_error = quantile(velocity, 0.5);
  s.median_velocity_bias = quantile(velocity_bias, 0.5);
  s.median_depth_bias_cm = quantile(depth_bias, 0.5);
  s.p95_velocity_error = quantile(velocity, 0.95);
  scoreSurveyVelocities(label_velocities, s);
  const std::size_t timed = s.lines - s.silent_lines;
  s.seconds_per_bscan = timed ? seconds / double(timed) : 0.0;
  return s;
}

nlohmann::json toJson(const DetectionScores& s) {
  nlohmann::json out = {{"method", s.method},
                        {"lines", s.lines},
                        {"labels", s.labels},
                        {"detections", s.detections},
                        {"hits", s.hits},
                        {"faint_labels_left_out", s.faint_labels},
                        {"apex_outside_line_labels_left_out", s.outside_labels},
                        {"silent_lines", s.silent_lines},
                        {"min_label_contrast", s.min_label_contrast},
                        {"precision", s.precision},
                        {"recall", s.recall},
                        {"f1", s.f1},
                        {"median_horizontal_error_cm", s.median_horizontal_error_cm},
                        {"median_depth_error_cm", s.median_depth_error_cm},
                        {"median_apex_time_bias_ns", s.median_apex_time_bias_ns},
                        {"p95_depth_error_cm", s.p95_depth_error_cm},
                        {"p95_relative_depth_error", s.p95_relative_depth_error},
                        {"fraction_depth_within_15_percent", s.fraction_within_15_percent},
                        {"median_velocity_error", s.median_velocity_error},
                        {"median_velocity_bias", s.median_velocity_bias},
                        {"median_depth_bias_cm", s.median_depth_bias_cm},
                        {"p95_velocity_error", s.p95_velocity_error},
                        {"median_survey_velocity_error", s.median_survey_velocity_error},
                        {"surveys_with_velocity", s.surveys_with_velocity},
                        {"surveys_without_velocity", s.surveys_without_velocity},
                        {"seconds_per_bscan", s.seconds_per_bscan}};
  if (s.classes.total() > 0) out["classes"] = toJson(s.classes);
  if (!s.surveys.empty()) {
    nlohmann::json surveys = nlohmann::json::array();
    for (const SurveyVelocityOutcome& o : s.surveys)
      surveys.push_back(
          {{"survey", o.survey},
           {"velocity_m_per_ns",
            o.velocity_m_per_ns ? nlohmann::json(*o.velocity_m_per_ns) : nlohmann::json(nullptr)},
           {"evidence", o.evidence},
           {"labels", o.labels},
           {"label_median_velocity_m_per_ns", o.label_median_m_per_ns},
           {"relative_error", o.relativeError()}});
    out["surveys"] = surveys;
  }
  if (s.outcomes.empty()) return out;
  nlohmann::json lines = nlohmann::json::array();
  for (const LineOutcome& o : s.outcomes) {
    nlohmann::json missed = nlohmann::json::array(), false_alarms = nlohmann::json::array();
    for (const LineOutcome::Miss& m : o.missed)
      missed.push_back({{"apex_trace", m.apex.trace},
                        {"apex_time_ns", m.apex.time_ns},
                        {"class", className(m.class_id)},
                        {"contrast", m.contrast}});
    for (const Detection& d : o.false_alarms)
      false_alarms.push_back({{"apex_trace", d.apex_trace},
                              {"apex_time_ns", d.apex_time_ns},
                              {"score", d.candidate.score}});
    lines.push_back({{"bscan", o.bscan}, {"missed", missed}, {"false_alarms", false_alarms}});
  }
  out["lines_with_errors"] = lines;
  return out;
}

}  // namespace gprmap::detect
