// gprmap convert IN -o OUT [--channel N]: any readable GPR file to gprMax HDF5 or SEG-Y.

#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/io/gpr_file.h"

namespace gprmap::cli {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  std::size_t channel = 0;
};

void runConvert(const ConvertArgs& a) {
  const io::GprFormat out_format = io::formatFromExtension(a.output);
  if (out_format != io::GprFormat::kGprMax && out_format != io::GprFormat::kSegy) {
    throw ConfigError(
        fmt::format("{}: convert writes gprMax HDF5 (.out, .h5) or SEG-Y (.sgy), not {}", a.output,
                    io::formatName(out_format)));
  }
  requireOutputFolder(a.output);
  io::GprFile file = io::readGprFile(a.input);
  const io::GprFormat in_format = file.info.format;
  Radargram rg = takeChannel(file, a.channel, a.input);
  io::writeGprFile(rg, a.output, out_format);
  fmt::print("wrote {}: {} traces x {} samples, {} -> {}\n", a.output, rg.traces(), rg.samples(),
             io::formatName(in_format), io::formatName(out_format));
}

}  // namespace

void registerConvert(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd =
      app.add_subcommand("convert", "Convert a GPR file to gprMax HDF5 (.out) or SEG-Y (.sgy)");
  cmd->add_option("input", args->input, "GPR file in any readable format")->required();
  cmd->add_option("-o,--output", args->output, "output: .out/.h5 (gprMax HDF5) or .sgy/.segy")
      ->required();
  addChannelOption(cmd, args->channel);
  cmd->callback([args] { runConvert(*args); });
}

}  // namespace gprmap::cli
