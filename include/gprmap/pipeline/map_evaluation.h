#pragma once
/// \file
/// The whole job scored against the truth (`gprmap eval map`): every simulated survey of a data
/// set is run as `gprmap run` runs it (detection, georeferencing, classification, completion and
/// fusion) into a store of its own, once per completion method, and the store's occupied cells
/// are compared with the survey's dense truth (objects_dense.ply, every object of the scene,
/// seen by a line or not), put into the store's CRS through the plan's georeference. What is
/// scored is what a user of the store gets: the cells' positions and their fused classes.
///  - the cells against the truth: complete/metrics.h's Chamfer distance, F-score at
///    `threshold_m` and mIoU of the cells' classes (a cell's true class is its nearest truth
///    point's);
///  - objects: a scene object is found when a cell lies within `found_within_m` of its surface
///    (a cell counts for the object of its nearest truth point), and found with its class when the
///    classes of those cells are most often its own; objects seen: those with a labelled apex on
///    some line (what a perfect detector could find), and how many of them were found.

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "gprmap/complete/metrics.h"
#include "gprmap/core/progress.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/pipeline/run_survey.h"

namespace gprmap::pipeline {

struct MapEvalOptions {
  /// How each survey is run (the detector and its weights); `complete` is set from `completions`
  /// and no descriptors are kept (they do not change the cells).
  RunOptions run;
  std::vector<std::string> completions = {"gprnet", "primitives", "none"};
  double threshold_m = 0.05;
  double found_within_m = 0.1;
  /// Where the stores are made (each removed once scored); empty: a temporary folder.
  std::filesystem::path work;
  void validate() const;  ///< throws ConfigError
};

/// Scene objects of one true class: how many, how many found, and the class the map gave each
/// found one (its cells' most frequent).
struct ObjectCounts {
  int objects = 0, found = 0;
  std::map<int, int> mapped_as;
};

struct MapScore {
  complete::CloudMetrics cells;
  int objects = 0, found = 0, found_with_class = 0;
  /// Objects with a labelled apex on some line (the survey's apexes_sparse.ply), and how many of
  /// them were found: what the lines could show.
  int seen = 0, found_seen = 0;
  std::map<int, ObjectCounts> by_class;  ///< by true class id
  /// Surveys whose store holds no cell: their Chamfer distances are undefined and left out of
  /// the means (their F, 0, is not).
  int empty_maps = 0;
  double seconds = 0.0;  ///< the run's wall time
};

struct MapMethodResult {
  std::string completion;
  std::vector<MapScore> per_survey;
  /// Means over the surveys of the cell metrics and the time; sums of the object counts.
  MapScore total;
};

struct MapEvaluation {
  double threshold_m = 0.0, found_within_m = 0.0;
  std::vector<std::string> surveys;  ///< folder names, in the order of per_survey
  std::vector<MapMethodResult> methods;
};

/// The surveys of data sets of `gprmap dataset make` or survey folders of `gprmap simulate`
/// (detect::datasetSurveys of each, in order). Throws IoError / FormatError naming the folder.
std::vector<detect::DatasetSurvey> surveysToEvaluate(
    const std::vector<std::filesystem::path>& data);

/// Scores every survey, `options.completions.size()` runs each (what `progress` counts; it may
/// cancel). Throws IoError / FormatError naming the file for a survey that cannot be read or has
/// no dense truth, ConfigError for bad options or no survey.
MapEvaluation evaluateMaps(const std::vector<detect::DatasetSurvey>& surveys,
                           const MapEvalOptions& options, Progress* progress = nullptr);

/// `{"threshold_m", "found_within_m", "surveys", "units", "methods": {NAME: {"cd_l2", "pred_gt",
/// "gt_pred", "f_score", "precision", "recall", "miou", "cells", "truth_points", "objects",
/// "found", "found_with_class", "seen", "found_seen", "empty_maps", "by_class": {CLASS:
/// {"objects", "found", "mapped_as": {CLASS: n}}}, "seconds_per_survey", "per_survey": [...]}}}`
nlohmann::json toJson(const MapEvaluation& evaluation);

}  // namespace gprmap::pipeline
