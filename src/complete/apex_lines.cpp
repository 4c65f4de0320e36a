#include "apex_lines.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>

#include "gprmap/complete/gprnet.h"
#include "gprmap/core/units.h"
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
      for (int k : inliers.indices) {
        const std::size_t i = left[static_cast<std::size_t>(k)];
        lo = std::min(lo, (points[i] - p0).dot(d)), hi = std::max(hi, (points[i] - p0).dot(d));
        used[static_cast<std::size_t>(k)] = true;
      }
      if (hi - lo < o.min_line_length_m) break;
      groups.lines.push_back({p0 + lo * d, p0 + hi * d});
      std::vector<std::size_t> rest;
      for (std::size_t k = 0; k < left.size(); ++k)
        if (!used[k]) rest.push_back(left[k]);
      left.swap(rest);
    }
    groups.rest.push_back(std::move(left));
  }
  return groups;
}

namespace {

struct PlanLine {
  Eigen::Vector2d start, direction;
  double length, z_start, z_end;
};

/// A line reaches a point whose projection lies within its segment or up to the support radius
/// beyond its ends (where its apexes still support points), and within kHeight_m in height.
constexpr double kBeyondEnds_m = kSupportRadius_m, kHeight_m = 0.5;
/// Shorter in plan than this, a line is steep: no plan direction to speak of.
constexpr double kMinPlanLength_m = 0.1;

/// Horizontal distance from p to each line that reaches it, -1 for the others.
void planDistances(const Eigen::Vector3d& p, const std::vector<PlanLine>& plan,
                   std::vector<double>& distance) {
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const PlanLine& l = plan[k];
    const Eigen::Vector2d q = p.head<2>() - l.start;
    const double t = q.dot(l.direction);
    const double z = l.z_start + std::clamp(t / l.length, 0.0, 1.0) * (l.z_end - l.z_start);
    const bool reaches =
        t > -kBeyondEnds_m && t < l.length + kBeyondEnds_m && std::fabs(p.z() - z) <= kHeight_m;
    distance[k] = reaches ? std::fabs(l.direction.x() * q.y() - l.direction.y() * q.x()) : -1.0;
  }
}

/// The nearest line of `distance` (-1: none reaches) and, where p is in the middle of the gap
/// between it and a line `open` pairs it with, that line; plan.size() for none.
std::pair<std::size_t, std::size_t> gapAt(const std::vector<double>& distance,
                                          const std::vector<std::vector<bool>>& open) {
  const std::size_t none = distance.size();
  std::size_t nearest = none;
  for (std::size_t k = 0; k < distance.size(); ++k)
    if (distance[k] >= 0.0 && (nearest == none || distance[k] < distance[nearest])) nearest = k;
  if (nearest == none) return {none, none};
  for (std::size_t k = 0; k < distance.size(); ++k) {
    if (distance[k] < 0.0 || !open[nearest][k]) continue;
    if (distance[nearest] > kGapShare * (distance[nearest] + distance[k])) return {nearest, k};
  }
  return {nearest, none};
}

}  // namespace

void clearGapsBetweenLines(DenseCloud& cloud, const std::vector<ApexLine>& lines,
                           const std::vector<Eigen::Vector3d>& apexes) {
  std::vector<PlanLine> plan;
  for (const ApexLine& l : lines) {
    const Eigen::Vector2d along = (l.end - l.start).head<2>();
    if (along.norm() < kMinPlanLength_m) continue;
    plan.push_back({l.start.head<2>(), along.normalized(), along.norm(), l.start.z(), l.end.z()});
  }
  if (plan.size() < 2) return;
  // The pairs of lines side by side whose gap can be cleared; a gap with an apex in its middle is
  // no gap (the rows of apexes of a board or a slab).
  const double parallel = std::cos(kSideBySideAngle_deg * units::kPi / 180.0);
  std::vector<std::vector<bool>> open(plan.size(), std::vector<bool>(plan.size(), false));
  for (std::size_t i = 0; i < plan.size(); ++i)
    for (std::size_t j = 0; j < plan.size(); ++j)
      open[i][j] = i != j && std::fabs(plan[i].direction.dot(plan[j].direction)) >= parallel;
  std::vector<double> distance(plan.size());
  for (const Eigen::Vector3d& a : apexes) {
    planDistances(a, plan, distance);
    for (auto g = gapAt(distance, open); g.second < plan.size(); g = gapAt(distance, open))
      open[g.first][g.second] = open[g.second][g.first] = false;
  }
  DenseCloud kept;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    planDistances(cloud.positions[i], plan, distance);
    if (gapAt(distance, open).second == plan.size())
      kept.add(cloud.positions[i], cloud.class_id[i], cloud.confidence[i]);
  }
  cloud = std::move(kept);
}

}  // namespace gprmap::complete
