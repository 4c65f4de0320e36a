// gprmap process IN --chain CHAIN.json -o OUT   (also --list, --schema)

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/proc/chain.h"

namespace gprmap::cli {
namespace {

struct ProcessArgs {
  std::string input;
  std::string chain;
  std::string output;
  std::size_t channel = 0;
  bool list = false;
  bool schema = false;
};

void listSteps() {
  for (const proc::StepInfo& s : proc::registeredSteps()) {
    fmt::print("{}\n    {}\n", s.name, s.description);
    for (const proc::OptionSpec& o : s.options) {
      fmt::print(
          "    {:<18} {}{}\n", o.name, o.description,
          o.default_value.is_null() ? " (required)" : " (default " + o.default_value.dump() + ")");
    }
  }
}

void runProcess(const ProcessArgs& a) {
  if (a.list) return listSteps();
  if (a.schema) return fmt::print("{}\n", proc::chainSchema().dump(2));
  if (a.input.empty() || a.chain.empty() || a.output.empty()) {
    throw ConfigError("process needs an input file, --chain CHAIN.json and -o OUT");
  }
  const io::GprFormat out_format = io::formatFromExtension(a.output);
  if (out_format != io::GprFormat::kGprMax && out_format != io::GprFormat::kSegy) {
    throw ConfigError(
        fmt::format("{}: process writes gprMax HDF5 (.out, .h5) or SEG-Y (.sgy)", a.output));
  }
  requireOutputFolder(a.output);
  const proc::Chain chain = proc::Chain::load(a.chain);
  io::GprFile file = io::readGprFile(a.input);
  Radargram rg = takeChannel(file, a.channel, a.input);
  chain.apply(rg);
  io::writeGprFile(rg, a.output, out_format);
  fmt::print("wrote {}: {} traces x {} samples after {} step(s): {}\n", a.output, rg.traces(),
             rg.samples(), chain.size(), fmt::join(chain.names(), ", "));
}

}  // namespace

void registerProcess(CLI::App& app) {
  auto args = std::make_shared<ProcessArgs>();
  CLI::App* cmd = app.add_subcommand("process", "Apply a processing chain (JSON) to a GPR file");
  cmd->add_option("input", args->input, "GPR file in any readable format");
  cmd->add_option("--chain", args->chain, "processing chain (JSON list of steps)");
  cmd->add_option("-o,--output", args->output, "output: .out/.h5 (gprMax HDF5) or .sgy/.segy");
  addChannelOption(cmd, args->channel);
  cmd->add_flag("--list", args->list, "list the steps and their options");
  cmd->add_flag("--schema", args->schema, "print the JSON Schema of chain files");
  cmd->callback([args] { runProcess(*args); });
}

}  // namespace gprmap::cli
