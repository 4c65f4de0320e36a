#include "gprmap/survey/line_spacing.h"

#include <algorithm>
#include <cmath>

#include "gprmap/core/units.h"

namespace gprmap::survey {

std::optional<double> parallelLineSpacing_m(const std::vector<PlanSegment>& lines) {
  constexpr double kShortest_m = 0.01;
  const double parallel = std::cos(kParallelLinesAngle_deg * units::kPi / 180.0);
  std::vector<double> nearest;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Eigen::Vector2d along = lines[i].end - lines[i].start;
    const double length = along.norm();
    if (!(length >= kShortest_m)) continue;
    const Eigen::Vector2d u = along / length, n(-u.y(), u.x());
    std::optional<double> best;
    for (std::size_t j = 0; j < lines.size(); ++j) {
      const Eigen::Vector2d other = lines[j].end - lines[j].start;
      if (j == i || !(other.norm() >= kShortest_m)) continue;
      if (std::fabs(u.dot(other.normalized())) < parallel) continue;
      // The other line's extent along this one, clipped to this one's.
      const double a = (lines[j].start - lines[i].start).dot(u);
      const double b = (lines[j].end - lines[i].start).dot(u);
      const double lo = std::max(0.0, std::min(a, b)), hi = std::min(length, std::max(a, b));
      if (hi <= lo) continue;
      // Its mean distance from this axis over the overlap: the distance at the overlap's middle.
      const double t = std::fabs(b - a) > 1e-12 ? (0.5 * (lo + hi) - a) / (b - a) : 0.5;
      const Eigen::Vector2d mid = lines[j].start + t * other;
      const double d = std::fabs((mid - lines[i].start).dot(n));
      if (d > 1e-6 && (!best || d < *best)) best = d;
    }
    if (best) nearest.push_back(*best);
  }
  if (nearest.empty()) return std::nullopt;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

}  // namespace gprmap::survey
