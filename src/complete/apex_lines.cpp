#include "apex_lines.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "pcl_points.h"

namespace gprmap::complete {
namespace {

/// PCL's console verbosity lowered to its minimum for the lifetime of the object.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

}  // namespace

ApexGroups groupApexes(const std::vector<Eigen::Vector3d>& points, const PrimitiveOptions& o) {
  ApexGroups groups;
  if (points.empty()) return groups;
  // RANSAC's refinement reports lines through two points as errors on the console; they are
  // expected here (the line is then rejected by its length or point count), so PCL stays quiet
  // for the duration of the call.
  const QuietPcl quiet;
  const Eigen::Vector3d origin = points.front();
  const PclCloud::Ptr cloud = toPclCloud(points, origin);
  for (const pcl::PointIndices& cluster : euclideanClusters(cloud, o.cluster_tolerance_m, 1)) {
    std::vector<std::size_t> left(cluster.indices.begin(), cluster.indices.end());
    while (static_cast<int>(left.size()) >= o.min_line_points) {
      PclCloud::Ptr part(new PclCloud);
      for (std::size_t i : left) part->push_back((*cloud)[i]);
      pcl::SACSegmentation<pcl::PointXYZ> sac;
      sac.setModelType(pcl::SACMODEL_LINE);
      sac.setMethodType(pcl::SAC_RANSAC);
      sac.setDistanceThreshold(o.line_inlier_m);
      sac.setMaxIterations(200);
      sac.setInputCloud(part);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients line;
      sac.segment(inliers, line);
      if (static_cast<int>(inliers.indices.size()) < o.min_line_points || line.values.size() < 6)
        break;
      const Eigen::Vector3d p0 =
          origin + Eigen::Vector3d(line.values[0], line.values[1], line.values[2]);
      const Eigen::Vector3d d =
          Eigen::Vector3d(line.values[3], line.values[4], line.values[5]).normalized();
      double lo = 1e9, hi = -1e9;
      std::vector<bool> used(left.size(), false);
      ApexLine found;
      for (int k : inliers.indices) {
        const std::size_t i = left[static_cast<std::size_t>(k)];
        lo = std::min(lo, (points[i] - p0).dot(d)), hi = std::max(hi, (points[i] - p0).dot(d));
        used[static_cast<std::size_t>(k)] = true;
        found.apexes.push_back(i);
      }
      if (hi - lo < o.min_line_length_m) break;
      found.start = p0 + lo * d, found.end = p0 + hi * d;
      groups.lines.push_back(std::move(found));
      std::vector<std::size_t> rest;
      for (std::size_t k = 0; k < left.size(); ++k)
        if (!used[k]) rest.push_back(left[k]);
      left.swap(rest);
    }
    groups.rest.push_back(std::move(left));
  }
  return groups;
}

}  // namespace gprmap::complete
