#pragma once
/// \file
/// Processing chains: a JSON list of steps with parameters, e.g.
///   [{"step": "time_zero", "method": "peak"}, {"step": "dewow"},
///    {"step": "bandpass", "low_mhz": 100, "high_mhz": 800}]
/// Every step is registered once (name, description, options with types, defaults and bounds),
/// as PDAL registers its stages; the schema `schemas/processing_chain.schema.json` is generated
/// from that registry (and a test keeps the file equal to it), and every chain is validated
/// against it on read.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gprmap/core/progress.h"
#include "gprmap/core/radargram.h"

namespace gprmap::proc {

/// One option of a step, as chain files spell it.
struct OptionSpec {
  enum class Type { kNumber, kInteger, kString };
  std::string name;
  Type type = Type::kNumber;
  std::string description;
  nlohmann::json default_value;  ///< null: the option is required
  std::optional<double> minimum, exclusive_minimum, maximum;
  std::vector<std::string> choices;  ///< allowed strings
};

/// A registered step: what it does, its options, and how to run it with given parameters
/// (validated and completed with defaults).
struct StepInfo {
  std::string name;
  std::string description;
  std::vector<OptionSpec> options;
  std::function<void(Radargram&, const nlohmann::json&)> run;
};

/// Every step gprmap knows, in a stable order.
const std::vector<StepInfo>& registeredSteps();

/// The JSON Schema of chain files, generated from the registry.
nlohmann::json chainSchema();

class Chain {
 public:
  /// Builds a chain from a parsed document; `what` names it in messages. Throws FormatError
  /// ("<what>: /2/high_mhz: must be > 0, got -1") when the document breaks the schema and
  /// ConfigError when parameters are inconsistent (e.g. high below low).
  static Chain fromJson(const nlohmann::json& document, const std::string& what);
  /// Reads and validates a chain file. Throws IoError, FormatError or ConfigError.
  static Chain load(const std::filesystem::path& path);

  /// Runs the steps in order. `progress`, if given, advances once per step and may cancel.
  void apply(Radargram& radargram, Progress* progress = nullptr) const;

  std::size_t size() const { return steps_.size(); }
  /// Step names in order.
  std::vector<std::string> names() const;

 private:
  struct Entry {
    const StepInfo* info;
    nlohmann::json params;
  };
  std::vector<Entry> steps_;
  std::string what_;
};

}  // namespace gprmap::proc
