#pragma once
/// \file
/// The paper's localization protocol on simulated surveys (`gprmap eval localize`): a random
/// scene of one soil (heterogeneous, with a few objects) is surveyed by parallel lines whose traces
/// are the database's known locations (their descriptors kept in a tile store, as `gprmap run`
/// keeps them); the same lines are surveyed again with the antennas moved a little (across the
/// line, along it by a random fraction of the trace spacing, up or down) and each query A-scan
/// gets its own noise. A query succeeds when the localizer's position is nearest the database
/// location nearest the query's true position.

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "gprmap/localize/localizer.h"

namespace gprmap::pipeline {

struct LocalizationEvalOptions {
  std::string soil = "dry_sand";  ///< a preset of sim/soil.h
  int database = 2000;            ///< database locations (traces)
  int queries = 200;
  std::uint64_t seed = 1;
  double frequency_mhz = 400.0;
  double trace_spacing_m = 0.05;
  int traces_per_line = 100;
  double line_spacing_m = 0.5;
  int sequence_length = 8;      ///< traces of a sequence query
  double prior_offset_m = 2.0;  ///< the prior lies this far (at most) from the truth ...
  double prior_radius_m = 5.0;  ///< ... and the localizer searches this far around it
  double noise = 0.2;           ///< query noise RMS, relative to the line's RMS
  double max_height_change_m = 0.005;
  double max_lateral_offset_m = 0.01;
  std::vector<localize::LocalizeMethod> methods = {localize::LocalizeMethod::kCorrelation,
                                                   localize::LocalizeMethod::kSequence};
  std::filesystem::path work;  ///< where the surveys and the store go; empty: a temporary folder
  void validate() const;       ///< throws ConfigError
};

struct LocalizationScore {
  double recall_at_1 = 0.0, recall_at_5 = 0.0;
  double median_error_cm = 0.0, p95_error_cm = 0.0;
  double query_ms = 0.0;
};

struct LocalizationEvalReport {
  std::string soil;
  std::uint64_t seed = 0;
  int database = 0, queries = 0;
  std::map<std::string, LocalizationScore> methods;
  nlohmann::json toJson() const;
};

LocalizationEvalReport evaluateLocalization(const LocalizationEvalOptions& options);

}  // namespace gprmap::pipeline
