#pragma once
// The subcommands of the gprmap CLI: each registers itself on the app and runs library calls.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gprmap/io/gpr_file.h"

namespace gprmap::cli {

/// The radargram of `channel` in a file read from `path`; ConfigError if there is no such channel,
/// FormatError at its first sample that is not a finite number.
Radargram takeChannel(io::GprFile& file, std::size_t channel, const std::string& path);
/// The comma-separated parts of `text` ("a,b,,c" gives four, the third empty).
std::vector<std::string> splitCommas(const std::string& text);
/// "MIN:MAX" (or "N" for N:N) of option `flag`; ConfigError naming the flag otherwise.
std::pair<int, int> parseMinMax(const std::string& text, const std::string& flag);
/// Runs `project`, work that projects a place given by option `flag` (as `text`) into the CRS of
/// the store at `store`; its ConfigError (a place in another UTM zone) comes back naming the
/// option and the store.
void inStoreCrs(const char* flag, const std::string& text, const std::string& store,
                const std::function<void()>& project);
/// --classifier-weights W and --no-classes of the commands that detect: the apex classifier's
/// weights (detect/apex_classifier.h) and whether it runs.
void addApexClassifierOptions(CLI::App* cmd, std::string& weights, bool& no_classes);
/// --keep-echoes (detect::DetectorOptions::echo_traces 0 when set).
void addKeepEchoesFlag(CLI::App* cmd, bool& keep_echoes);

/// Checks for numeric options with short messages ("must be > 0, got 0"; "'abc' is not a
/// number"), where CLI11's own print the whole range of a double.
extern const CLI::Validator kPositiveNumber;
extern const CLI::Validator kNonNegativeNumber;
/// A finite number from LOW to HIGH, the bounds printed as %g (CLI::Range prints 1e-07 as
/// 0.000000).
CLI::Validator numberIn(double low, double high);
/// A seed: a decimal integer from 0 to 2^64 - 1 (CLI11 alone takes 2^64 and more as 2^64 - 1).
extern const CLI::Validator kSeed;
/// The seed TEXT names, or none when it is not a decimal integer below 2^64.
std::optional<std::uint64_t> parseSeed(const std::string& text);
/// A trace spacing: finite, 1e-05 to 100 m (what detection's options accept).
extern const CLI::Validator kTraceSpacing;
/// A working folder: made if missing, refused if the path is a file.
extern const CLI::Validator kWorkFolder;
/// A soil preset's name (sim/soil.h).
extern const CLI::Validator kSoilPreset;
/// --channel N of the commands that read one channel of a GPR file.
void addChannelOption(CLI::App* cmd, std::size_t& channel);

void registerSimulate(CLI::App& app);
void registerPlot(CLI::App& app);
void registerInfo(CLI::App& app);
void registerConvert(CLI::App& app);
void registerProcess(CLI::App& app);
void registerScene(CLI::App& app);
void registerDataset(CLI::App& app);
void registerDetect(CLI::App& app);
void registerTrain(CLI::App& app);
void registerEval(CLI::App& app);
void registerRun(CLI::App& app);
void registerLocalize(CLI::App& app);
/// `eval localize`, under the eval command.
void registerEvalLocalize(CLI::App* eval);
/// `train netvlad`, under the train command.
void registerTrainNetVlad(CLI::App* train);
/// `dataset completion`, `train gprnet` and `eval complete`, under their commands.
void registerDatasetCompletion(CLI::App* dataset);
void registerTrainGprNet(CLI::App* train);
void registerEvalComplete(CLI::App* eval);
/// `eval map`, under the eval command.
void registerEvalMap(CLI::App* eval);
/// merge, export and query.
void registerStoreCommands(CLI::App& app);
void registerStoreMaintenance(CLI::App& app);

}  // namespace gprmap::cli
