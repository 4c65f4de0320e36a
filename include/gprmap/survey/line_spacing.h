#pragma once
/// \file
/// How far apart a survey's parallel lines run: what decides whether an object crossed by the
/// survey must have been seen by more than one line (complete/corroboration.h).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace gprmap::survey {

/// A survey line in plan: its first and last antenna positions.
struct PlanSegment {
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();
};

/// Lines at most this far from parallel count as one set [deg].
inline constexpr double kParallelLinesAngle_deg = 20.0;

/// The median, over the lines that have one, of the distance from a line to the nearest other
/// line parallel to it (kParallelLinesAngle_deg) whose extent overlaps its own: the distance of
/// that line's points in the overlap from this line's axis, on average [m]. nullopt where no two
/// lines are parallel and overlap (a single line, a star of lines); lines shorter than 1 cm are
/// ignored.
std::optional<double> parallelLineSpacing_m(const std::vector<PlanSegment>& lines);

}  // namespace gprmap::survey
