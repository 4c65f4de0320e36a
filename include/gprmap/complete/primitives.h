#pragma once
/// \file
/// The primitive-fitting baseline of completion (PCL): the sparse apexes are grouped by Euclidean
/// clustering; in each group a RANSAC 3D line through at least three apexes becomes a pipe (a
/// cylinder of `pipe_radius_m` whose top runs along the line, between the extreme apexes), a group
/// spread in two horizontal directions becomes a board (its RANSAC plane's rectangle), and every
/// apex left becomes a stone (a sphere of `stone_radius_m` whose top is the apex; an apex that no
/// other within `corroboration_radius_m` corroborates, a sphere reaching kUncorroboratedExtent_m
/// below it, as GPRNet keeps it: corroboration.h). Apexes carry no radius here, so the radii are
/// the typical ones of utility scenes. Surfaces are sampled kDenseSpacing_m apart
/// (sparse_synthesis.h).

#include <vector>

#include "gprmap/complete/corroboration.h"
#include "gprmap/complete/dense_cloud.h"

namespace gprmap::complete {

struct PrimitiveOptions {
  double cluster_tolerance_m = 0.4;  ///< above a survey's line spacing
  double line_inlier_m = 0.05;
  int min_line_points = 3;
  double min_line_length_m = 0.3;
  double pipe_radius_m = 0.06;
  double stone_radius_m = 0.06;
  double board_min_spread_m = 0.15;  ///< both horizontal standard deviations above this
  double corroboration_radius_m = kCorroborationRadius_m;  ///< 0: every apex left is a stone
  void validate() const;                                   ///< throws ConfigError
};

DenseCloud completeWithPrimitives(const std::vector<SparseApex>& sparse,
                                  const PrimitiveOptions& options = {});

}  // namespace gprmap::complete
