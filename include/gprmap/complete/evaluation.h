#pragma once
/// \file
/// `gprmap eval complete`: every method on every example of a completion data set, in the same
/// run: GPRNet and its ablations (any weights files), the primitive-fitting baseline and the sparse
/// input itself. The truth of an example is the dense surface of the objects its sparse input saw
/// (at least one apex; an object no line detected cannot be completed). Metrics (metrics.h) are
/// averaged over the examples; time per tile is the time per square metre of the examples times
/// a default tile's area (25.6 m x 25.6 m).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/metrics.h"
#include "gprmap/complete/sparse_synthesis.h"

namespace gprmap::complete {

struct CompletionEvalOptions {
  double threshold_m = 0.02;
  /// Networks by name ("gprnet", "no_tnet", ...) and weights file.
  std::vector<std::pair<std::string, std::filesystem::path>> networks;
  bool primitives = true, sparse = true;
  int threads = 1;
  double support_radius_m = kSupportRadius_m;  ///< the networks' (gprnet.h)
  /// Networks' and primitives' (corroboration.h); 0: no rule.
  double corroboration_radius_m = kCorroborationRadius_m;
  /// Non-empty: every method's completion of every example written there as labelled PLY
  /// (METHOD/EXAMPLE.ply, scene frame, each file atomic), with predictions.json (the methods and
  /// examples) last. The folder must not exist yet; method names must be plain file names.
  std::filesystem::path predictions;
  void validate() const;  ///< throws ConfigError
};

struct MethodResult {
  std::string name;
  CompletionMetrics mean;
  /// Each example's metrics against its whole truth, in the data set's order (where a mean's
  /// error comes from: CD follows a few scenes' far points).
  std::vector<CloudMetrics> per_example;
  double ms_per_example = 0.0, ms_per_tile = 0.0;
};

struct CompletionEvaluation {
  double threshold_m = 0.0;
  int examples = 0;
  std::vector<std::string> example_names;  ///< CompletionExample::name, in order
  std::vector<MethodResult> methods;
};

/// The example's sparse points as apexes (depth below the scene's ground surface).
std::vector<SparseApex> sparseApexes(const CompletionExample& example);
/// Dense truth of the objects that have a point in `sparse` (by instance).
std::vector<io::LabelledPoint> seenTruth(const CompletionExample& example);

CompletionEvaluation evaluateCompletion(const std::vector<CompletionExample>& data,
                                        const CompletionEvalOptions& options);

/// {"threshold_m", "examples", "units", "methods": {name: {"cd_l2", "pred_gt", "gt_pred",
/// "f_score", "precision", "recall", "miou", "missing": {...}, "ms_per_tile", ...,
/// "per_example": [{"example": name, "cd_l2", ...}, ...]}}}
nlohmann::json toJson(const CompletionEvaluation& evaluation);

}  // namespace gprmap::complete
