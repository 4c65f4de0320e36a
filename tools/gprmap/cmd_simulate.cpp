// gprmap simulate MODEL.in -o OUT.out [-n N] [--threads N] [--png OUT.png]
// gprmap simulate SCENE.json --plan PLAN.json -o SURVEY_DIR [--threads N]

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/radargram_image.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/simulation.h"
#include "gprmap/sim/survey.h"
#include "progress_bar.h"

namespace gprmap::cli {
namespace {

struct SimulateArgs {
  std::string model;
  std::string plan;
  std::string mode = "full";
  std::string output;
  std::string png;
  bool mode_given = false;  ///< --mode on the command line (a scene's choice, not an .in file's)
  int traces = 1;
  sim::SimulationOptions options;
};

void runSurvey(const SimulateArgs& a) {
  if (a.plan.empty())
    throw ConfigError(fmt::format("{}: simulating a scene needs --plan PLAN.json", a.model));
  const sim::Scene scene = sim::Scene::load(a.model);
  const nlohmann::json plan_json = readValidatedJson(a.plan, "survey_plan.schema.json");
  const sim::SurveyPlan plan = sim::SurveyPlan::fromJson(plan_json, scene, a.plan);
  ProgressBar bar("simulate");
  std::size_t planned = 0;
  for (const auto& line : plan.lines) planned += static_cast<std::size_t>(line.traces());
  Progress progress("simulate", planned,
                    [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  sim::SurveySimulationOptions options;
  options.threads = a.options.threads;
  if (a.mode == "fast") options.mode = sim::SurveySimulationOptions::Mode::kFast;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t traces =
      sim::simulateSurvey(scene, plan, plan_json, a.output, options, &progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("wrote {}: {} line(s), {} traces in {:.1f} s ({:.1f} traces/s)\n", a.output,
             plan.lines.size(), traces, seconds, traces / seconds);
}

void runSimulate(const SimulateArgs& a) {
  if (std::filesystem::path(a.model).extension() == ".json") {
    if (!a.png.empty())
      throw ConfigError("--png is for gprMax input files; draw a survey's lines with gprmap plot");
    return runSurvey(a);
  }
  if (!a.plan.empty())
    throw ConfigError("--plan is for scenes (scene.json), not gprMax input files");
  if (a.mode_given)
    throw ConfigError(
        "--mode is for scenes (scene.json); a gprMax input file is always solved "
        "in full");
  requireOutputFolder(a.output);
  if (io::formatFromExtension(a.output) != io::GprFormat::kGprMax)
    throw ConfigError(fmt::format("{}: simulate writes gprMax HDF5 (.out, .h5)", a.output));
  if (!a.png.empty()) {
    requireOutputFolder(a.png);
    io::requirePngName(a.png);
  }
  const sim::ModelSpec spec = sim::parseGprMaxInput(a.model);
  const sim::FdtdModel model = sim::FdtdModel::build(spec, a.traces);
  ProgressBar bar("simulate");
  Progress progress("simulate", static_cast<std::size_t>(a.traces) * model.iterations(),
                    [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  const sim::SimulationResult result = sim::simulate(model, a.options, &progress);
  const io::GprMaxOutput out = sim::toGprMaxOutput(model, result);
  // Values beyond single precision (an amplitude of 1e300, a permittivity of 1e300) overflow the
  // fields: such a B-scan is refused, not written.
  for (const io::GprMaxReceiver& rx : out.rxs)
    for (const auto& [component, samples] : rx.components)
      if (!std::all_of(samples.begin(), samples.end(), [](float v) { return std::isfinite(v); }))
        throw ConfigError(
            fmt::format("{}: the simulated {} at {} is not finite (values beyond "
                        "single precision in the model)",
                        a.model, component, rx.name));
  io::writeGprMaxOutput(out, a.output);
  fmt::print("wrote {}: {} trace(s) x {} iterations, grid {} x {} cells, dt {:.5g} ps\n", a.output,
             a.traces, model.iterations(), model.nx(), model.ny(), model.dt_s() * 1e12);
  fmt::print(
      "solved in {:.3f} s on {} thread(s): {:.0f} million cell updates/s, grid memory "
      "{:.1f} MiB\n",
      result.wall_s, result.threads_used, result.cell_updates / result.wall_s / 1e6,
      static_cast<double>(result.grid_bytes) / (1024.0 * 1024.0));
  if (!a.png.empty()) {
    io::writeRadargramPng(io::toRadargram(out, a.output), a.png);
    fmt::print("wrote {}: picture of Ez\n", a.png);
  }
}

}  // namespace

void registerSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate",
                                     "Simulate a gprMax input file (2D TMz) into gprMax's HDF5 "
                                     "layout, or a scene along a survey plan "
                                     "into a survey folder");
  cmd->add_option("model", args->model, "gprMax input file (.in) or scene (.json)")->required();
  cmd->add_option("--plan", args->plan, "survey plan (JSON), for scenes");
  cmd->add_option(
         "--mode", args->mode,
         "scenes: full (one FDTD run per trace) or fast (exploding reflector, one run per line)")
      ->check(CLI::IsMember({"full", "fast"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "output file (.out, HDF5), or folder for a survey")
      ->required();
  cmd->add_option("-n,--traces", args->traces,
                  "number of model runs, as gprMax's -n: a B-scan with #src_steps/#rx_steps")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--png", args->png, "also write a picture of the Ez B-scan");
  cmd->callback([args, cmd] {
    args->mode_given = cmd->count("--mode") > 0;
    runSimulate(*args);
  });
}

}  // namespace gprmap::cli
