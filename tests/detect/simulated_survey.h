#pragma once
// Test helper: a random scene's fast-mode survey written to a temporary folder, as
// `gprmap dataset make` writes one, for the detectors' training and inference tests; a given
// scene along one line; its labels as candidates.

#include <algorithm>
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "../support/temp_folder.h"
#include "gprmap/detect/detection.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"

namespace gprmap::detect::testing {

/// Simulates (once per process and folder name) a `extent_m` square scene with `seed`, lines
/// `line_spacing_m` apart both ways, and returns the survey folder (removed at exit).
inline std::filesystem::path simulatedSurvey(const std::string& name, std::uint64_t seed,
                                             const std::string& soil, double extent_m = 2.0,
                                             double line_spacing_m = 0.8, int min_objects = 3,
                                             int max_objects = 6) {
  const auto folder = gprmap::testing::processTempFolder("gprmap_test_" + name);
  if (std::filesystem::exists(folder / "manifest.json")) return folder;
  sim::RandomSceneOptions o;
  o.seed = seed;
  o.soil = soil;
  o.extent_m = {extent_m, extent_m, 1.0};
  o.min_objects = min_objects;
  o.max_objects = max_objects;
  const sim::Scene scene = sim::randomScene(o);
  const nlohmann::json plan_json = sim::SurveyPlan::defaultPlanJson(scene, line_spacing_m);
  const sim::SurveyPlan plan = sim::SurveyPlan::fromJson(plan_json, scene, "test plan");
  sim::SurveySimulationOptions sim_options;
  sim_options.mode = sim::SurveySimulationOptions::Mode::kFast;
  sim::simulateSurvey(scene, plan, plan_json, folder, sim_options);
  return folder;
}

/// Simulates (once per process and folder name) `scene_json` along `plan_json` in fast mode and
/// returns the survey folder (removed at exit).
inline std::filesystem::path fastSurveyOf(const std::string& name, const std::string& scene_json,
                                          const std::string& plan_json) {
  const auto folder = gprmap::testing::processTempFolder("gprmap_test_" + name);
  if (std::filesystem::exists(folder / "manifest.json")) return folder;
  const sim::Scene scene = sim::Scene::fromJson(nlohmann::json::parse(scene_json), name);
  const nlohmann::json plan = nlohmann::json::parse(plan_json);
  sim::SurveySimulationOptions options;
  options.mode = sim::SurveySimulationOptions::Mode::kFast;
  sim::simulateSurvey(scene, sim::SurveyPlan::fromJson(plan, scene, name), plan, folder, options);
  return folder;
}

/// The plan of one line from `start_m` to `end_m` (scene x, y), traces 2 cm apart at 800 MHz,
/// antennas 5 cm apart and 2 cm above the ground, `time_window_ns` long, for fastSurveyOf.
inline std::string oneLinePlan(std::array<double, 2> start_m, std::array<double, 2> end_m,
                               double time_window_ns) {
  return nlohmann::json{
      {"lines", {{{"start_m", start_m}, {"end_m", end_m}}}},
      {"trace_spacing_m", 0.02},
      {"frequency_mhz", 800},
      {"offset_m", 0.05},
      {"height_m", 0.02},
      {"time_window_ns", time_window_ns},
      {"anchor",
       {{"latitude_deg", 52.0}, {"longitude_deg", 4.37}, {"height_m", 45.0}, {"heading_deg", 0.0}}}}
      .dump();
}

/// The label of `object` on `line`; std::runtime_error when it has none.
inline const HyperbolaLabel& labelOf(const LabelledLine& line, const std::string& object) {
  const auto h = std::find_if(line.hyperbolas.begin(), line.hyperbolas.end(),
                              [&](const HyperbolaLabel& l) { return l.object == object; });
  if (h == line.hyperbolas.end()) throw std::runtime_error("no label for " + object);
  return *h;
}

/// A candidate with the label's keypoints and box.
inline Candidate candidateOf(const HyperbolaLabel& label, double score) {
  Candidate c;
  c.keypoints = {label.left, label.apex, label.right};
  c.box = label.box;
  c.score = score;
  return c;
}

}  // namespace gprmap::detect::testing
