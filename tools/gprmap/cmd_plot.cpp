// gprmap plot IN.out -o OUT.png [--component Ez]

#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/radargram_image.h"

namespace gprmap::cli {
namespace {

struct PlotArgs {
  std::string input;
  std::string output;
  std::string component = "Ez";
  io::RadargramImageOptions image;
};

void runPlot(const PlotArgs& a) {
  requireOutputFolder(a.output);
  const io::GprMaxOutput out = io::readGprMaxOutput(a.input);
  const Radargram rg = io::toRadargram(out, a.input, a.component);
  io::writeRadargramPng(rg, a.output, a.image);
  fmt::print("wrote {}: {} traces x {} samples of {}\n", a.output, rg.traces(), rg.samples(),
             a.component);
}

}  // namespace

void registerPlot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw a radargram (gprMax HDF5 output) as a PNG");
  cmd->add_option("input", args->input, "gprMax output file (.out)")->required();
  cmd->add_option("-o,--output", args->output, "picture to write (.png)")->required();
  cmd->add_option("--component", args->component, "field component")->capture_default_str();
  cmd->add_option("--clip-percentile", args->image.clip_percentile,
                  "clip amplitudes at this percentile of |value|")
      ->capture_default_str();
  cmd->callback([args] { runPlot(*args); });
}

}  // namespace gprmap::cli
