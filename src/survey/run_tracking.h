#pragma once
/// \file
/// Straight runs of apexes tracked from line to line, the way an interpreter follows a utility
/// across a survey: from two apexes of different lines, the run's fitted plan line and its depth
/// along it are extended, and the apex nearest along it (within `width_m` of the line and the depth
/// tolerance of the depth there, on a line the run has not crossed yet, no farther than the link
/// distance beyond the run's ends) joins; then the run is fitted again. Apexes between the run's
/// ends are taken before those beyond them. Runs are taken greedily, the longest (then the
/// straightest) first, each apex in at most one. Used by classifyByLinking (classify.h) before it
/// links the apexes left over; internal to the survey module.
///
/// Seeds: every apex with its two nearest linkable apexes on each other line. Cost: growing a run
/// of m apexes searches its whole corridor at each step, O(m^2) grid reads (one run over 2000
/// lines: 0.8 s); a seed whose apexes both lie in a run grown before is not grown unless that run
/// is broken by another taking one of its apexes (BENCHMARKS.md, "Linking apexes into objects").

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "gprmap/survey/sparse_cloud.h"

namespace gprmap::survey {

struct RunTrackingOptions {
  double link_distance_m = 1.0;  ///< farthest seed pair, and farthest step beyond a run's end
  /// Depth tolerance of a seed pair (plus 10 % of its length) and of an apex against the run's
  /// depth, linear along it.
  double depth_tolerance_m = 0.15;
  double width_m = 0.15;       ///< farthest an apex may lie from the run's plan line
  std::size_t min_points = 3;  ///< fewer than 3 are taken as 3: two apexes make no run to follow
  /// Half angle of the cone in which a left-over apex goes on from a run's end
  /// (TrackedRuns::continuations).
  double continuation_cone_deg = 35.0;
};

/// Whether two apexes may be linked: of different lines, at most `link_distance_m` apart
/// horizontally and `depth_tolerance_m` plus a tenth of that distance vertically (never where a
/// coordinate is NaN).
bool linkableApexes(const SparsePoint& a, const SparsePoint& b, double link_distance_m,
                    double depth_tolerance_m);

/// The principal horizontal axis of some apexes: their mean, the unit direction of the larger
/// spread, and the standard deviations along and across it.
struct PlanAxis {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
  double along_sd_m = 0.0, across_sd_m = 0.0;
};
PlanAxis planAxis(const std::vector<SparsePoint>& points, const std::vector<std::size_t>& members);

/// A left-over apex that goes on from a run's end: `apex` joins the object of `end`.
struct RunContinuation {
  std::size_t end = 0, apex = 0;
};

struct TrackedRuns {
  /// Indices into the points, one apex per survey line each, sorted along the run so that
  /// front() and back() are its ends; at least `min_points` apexes; in the order they were taken.
  std::vector<std::vector<std::size_t>> runs;
  /// Where a utility bends, its run stops and the apexes after the bend are left over. For each
  /// end of each run, the nearest left-over apex beyond it along the run (at most the link
  /// distance on), on a line the run has not crossed, within the depth tolerance of the end's
  /// depth and within the cone of `continuation_cone_deg` about the run's direction (widened by
  /// the run's width); each apex goes on from one end, the nearest.
  std::vector<RunContinuation> continuations;
};

/// The straight runs of `points` and the apexes that go on from their ends.
TrackedRuns trackRuns(const std::vector<SparsePoint>& points, const RunTrackingOptions& options);

}  // namespace gprmap::survey
