// gprmap simulate MODEL.in -o OUT.out [-n N] [--threads N] [--png OUT.png]

#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/radargram_image.h"
#include "gprmap/sim/gprmax_input.h"
#include "gprmap/sim/simulation.h"
#include "progress_bar.h"

namespace gprmap::cli {
namespace {

struct SimulateArgs {
  std::string model;
  std::string output;
  std::string png;
  int traces = 1;
  sim::SimulationOptions options;
};

void runSimulate(const SimulateArgs& a) {
  requireOutputFolder(a.output);
  if (!a.png.empty()) requireOutputFolder(a.png);
  const sim::ModelSpec spec = sim::parseGprMaxInput(a.model);
  const sim::FdtdModel model = sim::FdtdModel::build(spec, a.traces);
  ProgressBar bar("simulate");
  Progress progress("simulate", static_cast<std::size_t>(a.traces) * model.iterations(),
                    [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  const sim::SimulationResult result = sim::simulate(model, a.options, &progress);
  const io::GprMaxOutput out = sim::toGprMaxOutput(model, result);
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
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a gprMax input file (2D TMz) and write gprMax's HDF5 output layout");
  cmd->add_option("model", args->model, "gprMax input file (.in)")->required();
  cmd->add_option("-o,--output", args->output, "output file (.out, HDF5)")->required();
  cmd->add_option("-n,--traces", args->traces,
                  "number of model runs, as gprMax's -n: a B-scan with #src_steps/#rx_steps")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--png", args->png, "also write a picture of the Ez B-scan");
  cmd->callback([args] { runSimulate(*args); });
}

}  // namespace gprmap::cli
