#include "pcl_points.h"

#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace gprmap::complete {

pcl::PointXYZ toPclPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& origin) {
  const Eigen::Vector3d q = p - origin;
  return pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                       static_cast<float>(q.z()));
}

PclCloud::Ptr toPclCloud(const std::vector<Eigen::Vector3d>& points,
                         const Eigen::Vector3d& origin) {
  PclCloud::Ptr cloud(new PclCloud);
  for (const Eigen::Vector3d& p : points) cloud->push_back(toPclPoint(p, origin));
  return cloud;
}

NearestIndex::NearestIndex(const std::vector<Eigen::Vector3d>& points)
    : origin_(points.empty() ? Eigen::Vector3d::Zero() : points.front()),
      cloud_(toPclCloud(points, origin_)) {
  if (!points.empty()) tree_.setInputCloud(cloud_);
}

std::pair<int, double> NearestIndex::nearest(const Eigen::Vector3d& p) const {
  std::vector<int> index(1);
  std::vector<float> d2(1);
  tree_.nearestKSearch(toPclPoint(p, origin_), 1, index, d2);
  return {index[0], static_cast<double>(d2[0])};
}

std::vector<pcl::PointIndices> euclideanClusters(const PclCloud::Ptr& cloud, double tolerance_m,
                                                 int min_points) {
  std::vector<pcl::PointIndices> clusters;
  if (cloud->empty()) return clusters;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(min_points);
  ec.setMaxClusterSize(static_cast<int>(cloud->size()));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  return clusters;
}

}  // namespace gprmap::complete
