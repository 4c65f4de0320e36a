#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <utility>

#include "commands.h"
#include "gprmap/core/error.h"
#include "gprmap/sim/soil.h"

namespace gprmap::cli {

namespace {
CLI::Validator numberCheck(std::string description, std::function<bool(double)> accept,
                           std::string rule) {
  return CLI::Validator(
      [accept, rule](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(value)) return "'" + text + "' is not a finite number";
        if (!accept(value)) return "must be " + rule + ", got " + text;
        return {};
      },
      std::move(description));
}
}  // namespace

const CLI::Validator kPositiveNumber = numberCheck(
    "POSITIVE", [](double v) { return v > 0; }, "> 0");
const CLI::Validator kNonNegativeNumber = numberCheck(
    "NONNEGATIVE", [](double v) { return v >= 0; }, ">= 0");
const CLI::Validator kTraceSpacing = numberCheck(
    "METRES", [](double v) { return v >= 1e-5 && v <= 100.0; }, "in [1e-05, 100] m");

CLI::Validator numberIn(double low, double high) {
  return numberCheck(
      fmt::format("NUMBER in [{:g}, {:g}]", low, high),
      [low, high](double v) { return v >= low && v <= high; },
      fmt::format("in [{:g}, {:g}]", low, high));
}

std::optional<std::uint64_t> parseSeed(const std::string& text) {
  if (text.empty() || text.size() > 20 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return static_cast<std::uint64_t>(value);
}

const CLI::Validator kSeed = CLI::Validator(
    [](std::string& text) -> std::string {
      if (parseSeed(text)) return {};
      return "must be an integer from 0 to 18446744073709551615, got " + text;
    },
    "SEED");

const CLI::Validator kSoilPreset = CLI::Validator(
    [](std::string& name) -> std::string {
      std::string known;
      for (const sim::SoilPreset& p : sim::soilPresets()) {
        if (p.name == name) return {};
        known += (known.empty() ? "" : ", ") + p.name;
      }
      return "unknown soil '" + name + "' (known: " + known + ")";
    },
    "SOIL");

const CLI::Validator kWorkFolder = CLI::Validator(
    [](std::string& path) -> std::string {
      std::error_code ec;
      if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
        return "'" + path + "' exists and is not a folder";
      return {};
    },
    "FOLDER");

void addChannelOption(CLI::App* cmd, std::size_t& channel) {
  cmd->add_option("--channel", channel, "channel of a multi-channel file (from 0)")
      ->check(CLI::Range(0, 1023))
      ->capture_default_str();
}

Radargram takeChannel(io::GprFile& file, std::size_t channel, const std::string& path) {
  if (channel >= file.channels.size()) {
    throw ConfigError(fmt::format("{}: has {} channel(s), --channel {} requested", path,
                                  file.channels.size(), channel));
  }
  file.channels[channel].requireFiniteSamples(path);
  return std::move(file.channels[channel]);
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    parts.push_back(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) return parts;
    pos = comma + 1;
  }
}

void inStoreCrs(const char* flag, const std::string& text, const std::string& store,
                const std::function<void()>& project) {
  try {
    project();
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{} {} lies outside store {}: {}", flag, text, store, e.what()));
  }
}

std::pair<int, int> parseMinMax(const std::string& text, const std::string& flag) {
  const auto whole = [&](const std::string& part) {
    std::size_t used = 0;
    const int value = std::stoi(part, &used);
    if (used != part.size()) throw std::invalid_argument(part);
    return value;
  };
  const auto colon = text.find(':');
  try {
    const int lo = whole(text.substr(0, colon));
    const int hi = colon == std::string::npos ? lo : whole(text.substr(colon + 1));
    return {lo, hi};
  } catch (const std::exception&) {
    throw CLI::ValidationError(flag, fmt::format("must be MIN:MAX, got '{}'", text));
  }
}

void addApexClassifierOptions(CLI::App* cmd, std::string& weights, bool& no_classes) {
  cmd->add_option("--classifier-weights", weights,
                  "apex classifier weights (default: models/apex_classifier.pt)");
  cmd->add_flag("--no-classes", no_classes, "do not class the detections (no apex classifier)");
}

void addKeepEchoesFlag(CLI::App* cmd, bool& keep_echoes) {
  cmd->add_flag("--keep-echoes", keep_echoes,
                "keep reflections that repeat the curve of one above them (multiples, ringing)");
}

}  // namespace gprmap::cli
