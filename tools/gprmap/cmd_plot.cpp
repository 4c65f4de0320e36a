// gprmap plot IN.out -o OUT.png [--component Ez]

#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/radargram_image.h"

namespace gprmap::cli {
namespace {

struct PlotArgs {
  std::string input;
  std::string output;
  std::string component = "Ez";
  std::size_t channel = 0;
  io::RadargramImageOptions image;
};

void runPlot(const PlotArgs& a) {
  requireOutputFolder(a.output);
  Radargram rg;
  if (io::formatFromExtension(a.input) == io::GprFormat::kGprMax) {
    rg = io::toRadargram(io::readGprMaxOutput(a.input), a.input, a.component);
  } else {
    io::GprFile file = io::readGprFile(a.input);
    if (a.channel >= file.channels.size()) {
      throw ConfigError(fmt::format("{}: has {} channel(s), --channel {} requested", a.input,
                                    file.channels.size(), a.channel));
    }
    rg = std::move(file.channels[a.channel]);
  }
  io::writeRadargramPng(rg, a.output, a.image);
  fmt::print("wrote {}: {} traces x {} samples\n", a.output, rg.traces(), rg.samples());
}

}  // namespace

void registerPlot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw a radargram (any readable GPR file) as a PNG");
  cmd->add_option("input", args->input, "GPR file: .dzt, .dt1, .rd3, .rd7, .sgy, gprMax .out")->required();
  cmd->add_option("-o,--output", args->output, "picture to write (.png)")->required();
  cmd->add_option("--component", args->component, "field component of a gprMax file")
      ->capture_default_str();
  cmd->add_option("--channel", args->channel, "channel of a multi-channel file (from 0)")
      ->capture_default_str();
  cmd->add_option("--clip-percentile", args->image.clip_percentile,
                  "clip amplitudes at this percentile of |value|")
      ->capture_default_str();
  cmd->callback([args] { runPlot(*args); });
}

}  // namespace gprmap::cli
