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
#include <optional>
#include <string>
#include <vector>

#include "gprmap/localize/localizer.h"
#include "gprmap/localize/netvlad.h"
#include "gprmap/localize/scan_describer.h"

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
  /// The second pass's lines start up to this fraction of the trace spacing earlier or later: a
  /// small change, so that the database location nearest a query is never a near-tie with its
  /// neighbour (at 0.5 about one query in ten would be a coin toss for any method).
  double max_along_offset = 0.25;
  /// "netvlad" (the learned descriptor, single A-scans), "correlation" (the non-learned
  /// baseline, single A-scans), "sequence" (correlation descriptors of `sequence_length` traces
  /// matched jointly), "netvlad_sequence" (NetVLAD's descriptors of those traces matched jointly,
  /// whitened as single scans are, without the time search).
  std::vector<std::string> methods = {"netvlad", "correlation", "sequence", "netvlad_sequence"};
  std::filesystem::path netvlad_weights;  ///< empty: models/netvlad.pt
  /// How the store's descriptors are searched (localizer.h); kAuto is exact at this size.
  localize::DescriptorSearch search = localize::DescriptorSearch::kAuto;
  localize::DescriptorIndexOptions index;  ///< for kIndex
  bool whiten = true;  ///< NetVLAD's descriptors whitened with the map's statistics (localizer.h)
  /// NetVLAD's queries also described with the time zero this much earlier and later (the
  /// query's alternatives, scan_describer.h): what the correlation's lags do; 0 = not.
  double netvlad_time_search_ns = localize::kDefaultNetVladTimeSearch_ns;
  std::filesystem::path work;  ///< where the surveys and the store go; empty: a temporary folder
  /// Read the passes an earlier run simulated into `work` from the same plans (the simulation is
  /// deterministic) instead of simulating them again: for comparing descriptors on the same
  /// surveys.
  bool reuse_simulations = false;
  void validate() const;  ///< throws ConfigError
};

/// How well two signals flag doubtful answers (localizer.h): the margin (the answer's score less
/// its runner-up's) and the score itself. Answers are right (recall@1's), near (wrong, but within
/// `LocalizeOptions::distinct_m` of the truth: a neighbouring trace) or far (another place, what a
/// flag is for); per kind, how many fall below each threshold of either signal, and how many the
/// localizer flagged (`LocalizeResult::doubtful`). An answer without a runner-up (nothing
/// scored far enough away) is never below a margin.
inline const std::vector<double> kMarginThresholds = {0.001, 0.002, 0.005, 0.01,
                                                      0.02,  0.03,  0.05,  0.1};
inline const std::vector<double> kScoreThresholds = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
enum class AnswerKind { kRight, kNear, kFar };
struct DoubtCounts {
  struct Answers {
    int count = 0, flagged = 0;
    std::vector<int> margin_below = std::vector<int>(kMarginThresholds.size(), 0);
    std::vector<int> score_below = std::vector<int>(kScoreThresholds.size(), 0);
  };
  Answers right, near, far;
  void add(AnswerKind kind, const localize::LocalizeResult& result);
  DoubtCounts& operator+=(const DoubtCounts& other);
  nlohmann::json toJson() const;
};

struct LocalizationScore {
  double recall_at_1 = 0.0, recall_at_5 = 0.0;
  double median_error_cm = 0.0, p95_error_cm = 0.0;
  double query_ms = 0.0;
  DoubtCounts doubts;
};

/// Two methods on the same queries (McNemar's exact test): the queries only one of them placed
/// right (recall@1), and the two-sided probability of a split at least this uneven if both were
/// equally good.
struct PairedComparison {
  int first_only = 0, second_only = 0;
  double p_value = 1.0;
};
/// Two-sided exact binomial test of `first_only` against `second_only` at one half.
PairedComparison mcNemar(int first_only, int second_only);

struct LocalizationEvalReport {
  std::string soil;
  std::uint64_t seed = 0;
  int database = 0, queries = 0;
  std::string search;  ///< how the descriptors were searched (auto, index, exact)
  std::map<std::string, LocalizationScore> methods;
  /// Every pair of the methods run, keyed "A_vs_B" (A before B in the options' order).
  std::map<std::string, PairedComparison> paired;
  nlohmann::json toJson() const;
};

LocalizationEvalReport evaluateLocalization(const LocalizationEvalOptions& options);

/// One soil's protocol over several scenes (evaluation seeds), pooled: a soil's recall is better
/// measured over many scenes than one, since a scene's texture moves every method's recall
/// (models/netvlad.md). Every scene has the same number of queries, so the pooled recalls are the
/// scenes' means; the paired splits are summed and tested again; the worst scene is kept beside.
struct PooledLocalizationScore {
  double recall_at_1 = 0.0, recall_at_5 = 0.0, query_ms = 0.0;
  double worst_recall_at_1 = 0.0;
  std::uint64_t worst_seed = 0;        ///< the scene of worst_recall_at_1
  double worst_median_error_cm = 0.0;  ///< the largest of the scenes' medians
  DoubtCounts doubts;                  ///< the scenes' summed
};

struct PooledLocalizationReport {
  std::string soil;
  std::vector<LocalizationEvalReport> scenes;
  std::map<std::string, PooledLocalizationScore> methods;
  std::map<std::string, PairedComparison> paired;
  nlohmann::json toJson() const;
};

/// Throws ConfigError when `scenes` is empty or its reports differ in soil, queries or methods.
PooledLocalizationReport poolLocalizationReports(std::vector<LocalizationEvalReport> scenes);

/// Training triplets for NetVLAD: the same passes as the evaluation, over `scenes_per_soil` random
/// scenes of each soil (seeds `seed`, `seed` + 1000, ...: keep them apart from evaluation seeds),
/// each database trace's image an anchor and the query pass's image of that place its positive.
struct NetVladDataOptions {
  std::vector<std::string> soils;
  int scenes_per_soil = 1;
  int traces_per_scene = 400;
  std::uint64_t seed = 100;
  std::filesystem::path work;  ///< the simulated surveys go here
  /// Read passes already simulated into `work` from the same plans by an earlier run (the
  /// simulation is deterministic) instead of simulating them again.
  bool reuse_simulations = false;
};
localize::NetVladTrainingSet netVladTrainingSet(const NetVladDataOptions& options);

}  // namespace gprmap::pipeline
