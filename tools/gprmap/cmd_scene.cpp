// gprmap scene random --seed S [--soil NAME] [--objects MIN:MAX] [--extent X,Y,DEPTH] -o scene.json
//                     [--plan-out PLAN.json]

#include <fmt/format.h>

#include <memory>
#include <tuple>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"

namespace gprmap::cli {
namespace {

struct SceneArgs {
  sim::RandomSceneOptions options;
  std::string objects = "2:6";
  std::vector<double> extent;
  std::string output;
  std::string plan_out;
};

void runRandom(SceneArgs a) {
  std::tie(a.options.min_objects, a.options.max_objects) = parseMinMax(a.objects, "--objects");
  if (!a.extent.empty()) {
    if (a.extent.size() != 3) throw CLI::ValidationError("--extent", "takes X,Y,DEPTH in metres");
    a.options.extent_m = {a.extent[0], a.extent[1], a.extent[2]};
  }
  requireOutputFolder(a.output);
  if (!a.plan_out.empty()) requireOutputFolder(a.plan_out);
  const sim::Scene scene = sim::randomScene(a.options);
  scene.save(a.output);
  fmt::print("wrote {}: {} object(s) in {} ({:g} x {:g} m, {:g} m deep)\n", a.output,
             scene.objects.size(), scene.soil.preset, scene.extent_m.x(), scene.extent_m.y(),
             scene.extent_m.z());
  if (!a.plan_out.empty()) {
    writeFileAtomically(a.plan_out, sim::SurveyPlan::defaultPlanJson(scene).dump(2) + "\n");
    fmt::print("wrote {}: a grid of lines both ways\n", a.plan_out);
  }
}

}  // namespace

void registerScene(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "Make underground scenes (scene.json)");
  scene->require_subcommand(1);
  auto args = std::make_shared<SceneArgs>();
  CLI::App* random = scene->add_subcommand("random", "Draw a reproducible random scene");
  random->add_option("--seed", args->options.seed, "random seed")->required()->check(kSeed);
  random
      ->add_option(
          "--soil", args->options.soil,
          "dry_sand, wet_sand, dry_clay, wet_clay, loamy_sand or wet_loamy_sand (default: drawn)")
      ->check(kSoilPreset);
  random->add_option("--objects", args->objects, "number of objects, MIN:MAX")
      ->capture_default_str();
  random->add_option("--extent", args->extent, "X,Y,DEPTH in metres (default 4,4,1.5)")
      ->delimiter(',');
  random->add_option("-o,--output", args->output, "scene file to write")->required();
  random->add_option("--plan-out", args->plan_out,
                     "also write a default survey plan covering the scene");
  random->callback([args] { runRandom(*args); });
}

}  // namespace gprmap::cli
