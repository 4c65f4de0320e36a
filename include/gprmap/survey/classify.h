#pragma once
/// \file
/// Classes for sparse apex points before GPRNet segments them (complete module): the way a GPR
/// interpreter traces utilities, by linking the hyperbolas of neighbouring lines. Straight runs
/// are tracked first, line to line (the run's fitted plan line is extended and the apex nearest
/// along it, on a line not yet crossed, joins; survey/run_tracking.h), the longest first; an
/// apex left over that goes on from a run's end in its direction (a bend) joins its object; the
/// points left over are linked where they are mutual nearest neighbours of different lines
/// within `link_distance_m` (and at similar depth). A group whose points lie along a straight
/// run is a utility, unless it has three points or fewer and their apex classes vote against a
/// utility (as below). A utility is a pipe or a cable by its points' apex classes
/// (detect/apex_classifier.h: the larger product of the two probabilities over the run), or where
/// no point carries them by its median fitted radius (a cable when small; a pipe when unknown). Any other group is a stone, unless
/// its points' apex classes call it a utility (the product of p(pipe) + p(cable) over its points
/// beats that of p(stone) + p(board) + p(void)): a pipe or a cable as a run would be, crossed by
/// too few lines, or lines too far apart, to link into a run (models/apex_classifier.md, "Groups
/// that are no run"). Stones, boards and voids are taken from the classifier only with
/// `apex_classes_for_all` (surveys whose lines are far apart).

#include <vector>

#include "gprmap/survey/sparse_cloud.h"

namespace gprmap::survey {

struct LinkClassifierOptions {
  double link_distance_m = 1.0;     ///< farthest horizontal link between lines
  double depth_tolerance_m = 0.15;  ///< plus 10 % of the link's length
  int min_points_for_run = 3;       ///< points (of distinct lines) a utility run needs
  double min_run_length_m = 0.2;    ///< horizontal extent of a run
  /// Largest ratio of a run's spread across to its length along (principal axes).
  double max_run_width_ratio = 0.25;
  /// Runs whose median fitted radius is below this are cables [m].
  double cable_radius_m = 0.03;
  /// Straight runs are first tracked line to line (each next apex within `run_width_m` of the
  /// run's plan line and the depth tolerance of its depth), longest first, and continued past a
  /// bend; the apexes left over are then linked as mutual nearest neighbours.
  bool track_runs = true;
  double run_width_m = 0.15;
  /// A group that is no run takes the class of the largest product of its apexes' probabilities
  /// over all five classes (where they carry them), instead of being a utility or a stone.
  /// `gprmap run` sets it for surveys whose lines are far apart (pipeline/run_survey.cpp).
  bool apex_classes_for_all = false;
  void validate() const;  ///< throws ConfigError
};

/// Sets class_id (pipe, cable or stone; any class with apex_classes_for_all) and object (the linked
/// group, numbered from 0) of every point. Returns the number of utility runs found.
int classifyByLinking(std::vector<SparsePoint>& points, const LinkClassifierOptions& options);

}  // namespace gprmap::survey
