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
};

struct ApexGroups {
  std::vector<ApexLine> lines;
  std::vector<std::vector<std::size_t>> rest;  ///< per cluster, the apexes on no line
};

/// Lines of `options.min_line_points` or more apexes within `options.line_inlier_m`, at least
/// `options.min_line_length_m` long, inside clusters of `options.cluster_tolerance_m`. The points
/// must be finite.
ApexGroups groupApexes(const std::vector<Eigen::Vector3d>& points, const PrimitiveOptions& options);

/// Apex lines at most this far from parallel in plan run side by side [deg].
inline constexpr double kSideBySideAngle_deg = 20.0;
/// The share of the gap between two lines side by side that belongs to neither: with d1 a point's
/// horizontal distance to the nearer line and d2 to the other, it is dropped where d1 > kGapShare
/// (d1 + d2), the middle third of the gap.
inline constexpr double kGapShare = 1.0 / 3.0;

/// Drops the points of `cloud` in the middle of the gap between two apex lines side by side, both
/// reaching the point (its projection within their segments or kSupportRadius_m beyond their ends,
/// neither more than 0.5 m above or below it), unless one of `apexes` lies in that middle. Two
/// lines of apexes with none between them are two objects: whatever their radii, each surface stays
/// on its side, and the middle of the gap is soil. (A grid of apexes at one depth would be cut into
/// strips; a flat slab gives no hyperbola at every line crossing, so none is expected.)
void clearGapsBetweenLines(DenseCloud& cloud, const std::vector<ApexLine>& lines,
                           const std::vector<Eigen::Vector3d>& apexes);

}  // namespace gprmap::complete
