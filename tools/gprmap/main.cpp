// gprmap: command-line front end. Each subcommand lives in its own cmd_*.cpp file.

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/version.h"

namespace {
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;
constexpr int kExitCancelled = 130;

/// Ctrl-C or SIGTERM: the work stops at its next check and unwinds, removing staged outputs; a
/// second signal ends the process at once.
extern "C" void onInterrupt(int signal_number) {
  if (gprmap::interruptRequested()) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  const int saved_errno = errno;
  gprmap::requestInterrupt(signal_number);
  constexpr char kMessage[] = "\ngprmap: interrupting (cleaning up; again to stop at once)\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  errno = saved_errno;
}

void installInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// Refuses a number that is not finite (nan, inf, 1e309) in a numeric option, or in a list given
/// to a text option ("1,2,nan", "5:inf"): no option of gprmap means anything with one. A text
/// option's single word ("--survey-id inf") is a name, not a number.
void requireFiniteNumbers(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() == 0 || option->get_positional()) continue;
    const bool text = option->get_type_name().rfind("TEXT", 0) == 0;
    for (const std::string& value : option->results()) {
      if (text && value.find_first_of(",:") == std::string::npos) continue;
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t end = std::min(value.find_first_of(",:", start), value.size());
        const std::string token = value.substr(start, end - start);
        char* parsed_to = nullptr;
        const double number = std::strtod(token.c_str(), &parsed_to);
        if (!token.empty() && *parsed_to == '\0' && !std::isfinite(number))
          throw CLI::ValidationError(option->get_name(), "'" + token + "' is not a finite number");
        start = end + 1;
      }
    }
  }
  for (const CLI::App* sub : command.get_subcommands()) requireFiniteNumbers(*sub);
}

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
  installInterruptHandlers();
  gprmap::startInterruptWatchdog(10.0);
  CLI::App app{"gprmap: ground-penetrating radar surveys to georeferenced 3D underground maps"};
  app.name("gprmap");
  app.set_version_flag("--version", gprmap::versionString());
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "debug, info, warning, error or off")
      ->check(CLI::IsMember({"debug", "info", "warning", "error", "off"}))
      ->capture_default_str();
  app.parse_complete_callback([&] {
    requireFiniteNumbers(app);
    gprmap::log::setLevel(gprmap::log::parseLevel(log_level));
  });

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
  gprmap::cli::registerStoreMaintenance(app);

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
    return gprmap::interruptRequested() ? gprmap::interruptExitCode() : kExitCancelled;
  } catch (const gprmap::Error& e) {
    fmt::print(stderr, "gprmap: error: {}\n", e.what());
    return kExitError;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "gprmap: error: out of memory: the work needs more than this machine gives it (a "
               "model domain, scene extent, file or image too large?)\n");
    return kExitError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gprmap: internal error: {}\n", e.what());
    return kExitError;
  }
  return 0;
}
