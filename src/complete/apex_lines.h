#pragma once
// Apexes grouped into objects the way the primitive baseline sees them (private to complete; no
// PCL in this header): Euclidean clusters, and in each the RANSAC lines through enough apexes,
// taken out one after another (pipes and cables seen by several survey lines).

#include <Eigen/Core>
#include <vector>

#include "gprmap/complete/primitives.h"

namespace gprmap::complete {

/// A line of apexes: the segment between its extreme inliers, projected onto the fitted line.
struct ApexLine {
  Eigen::Vector3d start, end;
  std::vector<std::size_t> apexes;  ///< indices of its inliers
};

struct ApexGroups {
  std::vector<ApexLine> lines;
  std::vector<std::vector<std::size_t>> rest;  ///< per cluster, the apexes on no line
};

/// Lines of `options.min_line_points` or more apexes within `options.line_inlier_m`, at least
/// `options.min_line_length_m` long, inside clusters of `options.cluster_tolerance_m`. The points
/// must be finite.
ApexGroups groupApexes(const std::vector<Eigen::Vector3d>& points, const PrimitiveOptions& options);

}  // namespace gprmap::complete
