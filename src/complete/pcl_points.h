#pragma once
// Points in PCL's terms (private to complete; includes PCL): a cloud stored relative to an origin,
// since PCL's float coordinates would lose the millimetres of projected CRS coordinates, and
// Euclidean clustering over it.

#include <pcl/PointIndices.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace gprmap::complete {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

/// p - origin for every point, as floats.
PclCloud::Ptr toPclCloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin);
pcl::PointXYZ toPclPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& origin);

/// A k-d tree over points given in doubles (stored relative to the first point).
class NearestIndex {
 public:
  explicit NearestIndex(const std::vector<Eigen::Vector3d>& points);
  bool empty() const { return cloud_->empty(); }
  /// Index and squared distance of the nearest point (not for an empty index).
  std::pair<int, double> nearest(const Eigen::Vector3d& p) const;

 private:
  Eigen::Vector3d origin_;
  PclCloud::Ptr cloud_;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
};

/// Connected components of points closer than `tolerance_m` (PCL's EuclideanClusterExtraction),
/// components of fewer than `min_points` left out.
std::vector<pcl::PointIndices> euclideanClusters(const PclCloud::Ptr& cloud, double tolerance_m,
                                                 int min_points);

}  // namespace gprmap::complete
