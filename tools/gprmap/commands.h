#pragma once
// The subcommands of the gprmap CLI: each registers itself on the app and runs library calls.

#include <CLI/CLI.hpp>

namespace gprmap::cli {

void registerSimulate(CLI::App& app);
void registerPlot(CLI::App& app);
void registerInfo(CLI::App& app);
void registerConvert(CLI::App& app);
void registerProcess(CLI::App& app);

}  // namespace gprmap::cli
