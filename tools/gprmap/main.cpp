// gprmap: command-line front end. Each subcommand lives in its own cmd_*.cpp file.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "gprmap/core/error.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/version.h"

namespace {
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;
constexpr int kExitCancelled = 130;

/// The innermost subcommand parsed (the app itself for none) and its path, "eval complete" for
/// `gprmap eval complete ...`.
std::pair<const CLI::App*, std::string> innermostCommand(const CLI::App& app) {
  const CLI::App* at = &app;
  std::string path;
  for (auto chosen = at->get_subcommands(); !chosen.empty(); chosen = at->get_subcommands()) {
    at = chosen.front();
    path += (path.empty() ? "" : " ") + at->get_name();
  }
  return {at, path};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gprmap: ground-penetrating radar surveys to georeferenced 3D underground maps"};
  app.name("gprmap");
  app.set_version_flag("--version", gprmap::versionString());
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "debug, info, warning, error or off")
      ->capture_default_str();
  app.parse_complete_callback([&] { gprmap::log::setLevel(gprmap::log::parseLevel(log_level)); });

  gprmap::cli::registerSimulate(app);
  gprmap::cli::registerPlot(app);
  gprmap::cli::registerInfo(app);
  gprmap::cli::registerConvert(app);
  gprmap::cli::registerProcess(app);
  gprmap::cli::registerScene(app);
  gprmap::cli::registerDataset(app);
  gprmap::cli::registerDetect(app);
  gprmap::cli::registerTrain(app);
  gprmap::cli::registerEval(app);
  gprmap::cli::registerRun(app);
  gprmap::cli::registerLocalize(app);
  gprmap::cli::registerStoreCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end parsing too, and print what was asked for.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    // A usage error: one line, with where to read the command's usage.
    const auto [command, where] = innermostCommand(app);
    const std::string see = where.empty() ? "gprmap --help" : "gprmap " + where + " --help";
    // A word where a subcommand belongs is a command that does not exist.
    if (!command->get_subcommands({}).empty() && !command->remaining().empty())
      fmt::print(stderr, "gprmap: error: unknown command '{}{}' (see {})\n",
                 where.empty() ? "" : where + " ", command->remaining().front(), see);
    else
      fmt::print(stderr, "gprmap: error: {}{} (see {})\n", where.empty() ? "" : where + ": ",
                 e.what(), see);
    return kExitUsage;
  } catch (const gprmap::CancelledError& e) {
    fmt::print(stderr, "gprmap: {}\n", e.what());
    return kExitCancelled;
  } catch (const gprmap::Error& e) {
    fmt::print(stderr, "gprmap: error: {}\n", e.what());
    return kExitError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gprmap: internal error: {}\n", e.what());
    return kExitError;
  }
  return 0;
}
