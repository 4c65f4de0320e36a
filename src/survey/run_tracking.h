#pragma once
/// \file
/// Straight runs of apexes tracked from line to line, the way an interpreter follows a utility
/// across a survey: from two apexes of different lines, the run's plan line and its depth along it
/// predict where the utility crosses the next line; the apex found there (on a line the run has
/// not crossed yet) joins, and the prediction is made again. Runs are taken greedily, the longest
/// first, each apex in at most one. Used by classifyByLinking (classify.h) before it links the
/// apexes left over; internal to the survey module.

#include <cstddef>
#include <vector>

#include "gprmap/survey/sparse_cloud.h"

namespace gprmap::survey {

struct RunTrackingOptions {
  double link_distance_m = 1.0;  ///< farthest seed pair, and farthest step beyond a run's end
  /// Depth tolerance of a seed pair (plus 10 % of its length) and of an apex against the run's
  /// depth, linear along it.
  double depth_tolerance_m = 0.15;
  double width_m = 0.15;  ///< farthest an apex may lie from the run's plan line
  std::size_t min_points = 3;
};

/// The runs of `points` (indices into it, one apex per survey line each) with at least
/// `min_points` apexes, in the order they were taken.
std::vector<std::vector<std::size_t>> trackStraightRuns(const std::vector<SparsePoint>& points,
                                                        const RunTrackingOptions& options);

}  // namespace gprmap::survey
