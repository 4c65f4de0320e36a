#include "gprmap/complete/corroboration.h"

#include <array>
#include <cmath>
#include <map>

namespace gprmap::complete {

std::vector<bool> uncorroboratedPoints(const std::vector<Eigen::Vector3d>& points,
                                       double radius_m) {
  std::vector<bool> alone(points.size(), false);
  if (!(radius_m > 0.0)) return alone;
  // Points bucketed in cubes of the radius: a neighbour within it lies in one of 27 cubes.
  using Cell = std::array<std::int64_t, 3>;
  auto cellOf = [radius_m](const Eigen::Vector3d& p) {
    return Cell{static_cast<std::int64_t>(std::floor(p.x() / radius_m)),
                static_cast<std::int64_t>(std::floor(p.y() / radius_m)),
                static_cast<std::int64_t>(std::floor(p.z() / radius_m))};
  };
  std::map<Cell, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite()) cells[cellOf(points[i])].push_back(i);
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Cell c = cellOf(points[i]);
    bool found = false;
    for (std::int64_t dx = -1; dx <= 1 && !found; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && !found; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (std::size_t j : it->second)
            if (j != i && (points[j] - points[i]).squaredNorm() < r2) {
              found = true;
              break;
            }
        }
    alone[i] = !found;
  }
  return alone;
}

}  // namespace gprmap::complete
