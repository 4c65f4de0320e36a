#include "gprmap/complete/dense_cloud.h"

#include "pcl_points.h"

namespace gprmap::complete {

std::vector<std::size_t> nearestApex(const DenseCloud& dense,
                                     const std::vector<SparseApex>& apexes) {
  if (apexes.empty()) return {};
  std::vector<Eigen::Vector3d> positions;
  for (const SparseApex& a : apexes) positions.push_back(a.position);
  const NearestIndex index(positions);
  std::vector<std::size_t> out;
  out.reserve(dense.size());
  for (const Eigen::Vector3d& p : dense.positions)
    out.push_back(static_cast<std::size_t>(index.nearest(p).first));
  return out;
}

}  // namespace gprmap::complete
