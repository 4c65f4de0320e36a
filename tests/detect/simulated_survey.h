#pragma once
// Test helper: a random scene's fast-mode survey written to a temporary folder, as
// `gprmap dataset make` writes one, for the detectors' training and inference tests.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/temp_folder.h"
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

}  // namespace gprmap::detect::testing
