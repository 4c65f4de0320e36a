// gprmap dataset make --scenes N --seed S -o DIR [--soil NAME] [--objects MIN:MAX] [--lines K]
//                     [--heterogeneity-percent MIN:MAX] [--threads N]
// Random scenes and their simulated surveys for training: DIR/scene_NNNN/ holds each survey folder
// (survey.h), DIR/dataset.json lists them with the seeds that reproduce them.
// gprmap dataset relabel DIR: the ground truth of a data set (or of one survey folder) written
// again from its scenes and plans, without simulating.

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <tuple>
#include <vector>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/version.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"
#include "progress_bar.h"

namespace gprmap::cli {
namespace {

struct DatasetArgs {
  int scenes = 10;
  std::uint64_t seed = 1;
  std::string soil;
  std::string objects = "2:6";
  std::string heterogeneity_percent = "5:15";
  int lines_per_direction = 2;
  double frequency_mhz = 800.0;
  double extent_m = 3.0;
  int threads = 0;
  std::string mode = "full";
  std::string output;
};

void runDataset(const DatasetArgs& a) {
  sim::RandomSceneOptions scene_options;
  scene_options.soil = a.soil;
  scene_options.extent_m = {a.extent_m, a.extent_m, 1.0};
  std::tie(scene_options.min_objects, scene_options.max_objects) =
      parseMinMax(a.objects, "--objects");
  const auto [h_lo, h_hi] = parseMinMax(a.heterogeneity_percent, "--heterogeneity-percent");
  scene_options.min_heterogeneity = h_lo / 100.0;
  scene_options.max_heterogeneity = h_hi / 100.0;
  scene_options.validate();
  // Written in a staging folder that replaces the target (or an earlier data set there) when done.
  StagedFolder staged(a.output, "dataset.json");
  const std::filesystem::path& folder = staged.path();

  ProgressBar bar("dataset");
  nlohmann::json index = {{"writer", fmt::format("gprmap {}", versionString())},
                          {"seed", a.seed},
                          {"mode", a.mode},
                          {"heterogeneity_percent", {h_lo, h_hi}},
                          {"scenes", nlohmann::json::array()}};
  std::size_t traces = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < a.scenes; ++k) {
    scene_options.seed = a.seed * 1000003ull + static_cast<std::uint64_t>(k);  // one seed per scene
    const sim::Scene scene = sim::randomScene(scene_options);
    nlohmann::json plan_json =
        sim::SurveyPlan::defaultPlanJson(scene, (a.extent_m - 0.4) / (a.lines_per_direction - 1));
    plan_json["frequency_mhz"] = a.frequency_mhz;
    const sim::SurveyPlan plan = sim::SurveyPlan::fromJson(plan_json, scene, "default plan");
    sim::SurveySimulationOptions sim_options;
    sim_options.threads = a.threads;
    sim_options.mode = a.mode == "fast" ? sim::SurveySimulationOptions::Mode::kFast
                                        : sim::SurveySimulationOptions::Mode::kFull;
    const std::string name = fmt::format("scene_{:04d}", k);
    traces += sim::simulateSurvey(scene, plan, plan_json, folder / name, sim_options);
    index["scenes"].push_back({{"folder", name},
                               {"seed", scene_options.seed},
                               {"objects", scene.objects.size()},
                               {"soil", scene.soil.preset}});
    bar.update(static_cast<std::size_t>(k + 1), static_cast<std::size_t>(a.scenes));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  index["traces"] = traces;
  index["seconds"] = seconds;
  validateJson(index, embeddedSchema("dataset.schema.json"), a.output + "/dataset.json");
  writeFileAtomically(folder / "dataset.json", index.dump(2) + "\n");
  staged.commit();
  fmt::print("wrote {}: {} scene(s), {} traces in {:.1f} s ({:.1f} traces/s)\n", a.output, a.scenes,
             traces, seconds, traces / seconds);
}

void runRelabel(const std::string& dir) {
  // Every survey's truth first, so that a survey that disagrees with its plan leaves all as they
  // were.
  std::vector<sim::SurveyTruth> truths;
  std::size_t hyperbolas = 0;
  for (const detect::DatasetSurvey& survey : detect::datasetSurveys(dir)) {
    truths.push_back(sim::surveyTruth(survey.folder));
    hyperbolas += truths.back().hyperbolas();
  }
  for (const sim::SurveyTruth& t : truths) sim::writeSurveyTruth(t);
  const std::size_t surveys = truths.size();
  fmt::print("relabelled {}: {} survey(s), {} hyperbolas\n", dir, surveys, hyperbolas);
}

}  // namespace

void registerDataset(CLI::App& app) {
  CLI::App* dataset = app.add_subcommand("dataset", "Make training data sets of simulated surveys");
  dataset->require_subcommand(1);
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* make = dataset->add_subcommand(
      "make", "Random scenes and their simulated surveys with ground truth");
  make->add_option("--scenes", args->scenes, "number of scenes")
      ->required()
      ->check(CLI::Range(1, 1000000));
  make->add_option("--seed", args->seed, "seed of the whole data set")->required()->check(kSeed);
  make->add_option("-o,--output", args->output, "folder to write")->required();
  make->add_option("--soil", args->soil, "soil preset (default: drawn per scene)")
      ->check(kSoilPreset);
  make->add_option("--objects", args->objects, "objects per scene, MIN:MAX")->capture_default_str();
  make->add_option("--heterogeneity-percent", args->heterogeneity_percent,
                   "soil permittivity std in per cent of it, MIN:MAX (drawn per soil)")
      ->capture_default_str();
  make->add_option("--lines", args->lines_per_direction,
                   "lines each way, evenly from 0.2 m inside one edge to 0.2 m inside the other")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  make->add_option("--frequency-mhz", args->frequency_mhz, "antenna centre frequency")
      ->check(numberIn(10.0, 10000.0))
      ->capture_default_str();
  make->add_option("--extent-m", args->extent_m, "scene size (square, 1 m deep)")
      ->check(numberIn(1.0, 100.0))
      ->capture_default_str();
  make->add_option("--threads", args->threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  make->add_option("--mode", args->mode,
                   "full (one FDTD run per trace) or fast (exploding reflector)")
      ->check(CLI::IsMember({"full", "fast"}))
      ->capture_default_str();
  make->callback([args] { runDataset(*args); });
  auto relabel_dir = std::make_shared<std::string>();
  CLI::App* relabel = dataset->add_subcommand(
      "relabel", "Write a data set's ground truth again from its scenes and plans (no simulation)");
  relabel->add_option("DIR", *relabel_dir, "data set (dataset.json) or survey folder")->required();
  relabel->callback([relabel_dir] { runRelabel(*relabel_dir); });
  registerDatasetCompletion(dataset);
}

}  // namespace gprmap::cli
