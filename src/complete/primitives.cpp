#include "gprmap/complete/primitives.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "apex_lines.h"
#include "gprmap/complete/sparse_synthesis.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/options.h"
#include "gprmap/sim/ground_truth.h"

namespace gprmap::complete {
namespace {

/// Surface points of primitives, sampled as the dense truth is (sim::objectSurfacePoints).
void addSurface(DenseCloud& out, const sim::SceneObject& object) {
  sim::Scene scene;
  scene.objects = {object};
  for (const io::LabelledPoint& p : sim::objectSurfacePoints(scene, kDenseSpacing_m))
    out.add(p.position_m.cast<double>(), static_cast<std::uint8_t>(object.class_id), 1.0f);
}

void addCylinder(DenseCloud& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                 int class_id) {
  sim::SceneObject o;
  o.shape = sim::SceneObject::Shape::kCylinder;
  o.class_id = class_id;
  o.p1_m = a, o.p2_m = b, o.radius_m = r;
  addSurface(out, o);
}

void addSphere(DenseCloud& out, const Eigen::Vector3d& centre, double r, int class_id) {
  sim::SceneObject o;
  o.shape = sim::SceneObject::Shape::kSphere;
  o.class_id = class_id;
  o.centre_m = centre, o.radius_m = r;
  addSurface(out, o);
}

/// A rectangle in the plane of `points` covering them (principal axes), sampled on a grid.
void addBoard(DenseCloud& out, const std::vector<Eigen::Vector3d>& points, std::uint8_t class_id) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d e1 = eig.eigenvectors().col(2), e2 = eig.eigenvectors().col(1);
  double lo1 = 1e9, hi1 = -1e9, lo2 = 1e9, hi2 = -1e9;
  for (const auto& p : points) {
    lo1 = std::min(lo1, (p - mean).dot(e1)), hi1 = std::max(hi1, (p - mean).dot(e1));
    lo2 = std::min(lo2, (p - mean).dot(e2)), hi2 = std::max(hi2, (p - mean).dot(e2));
  }
  for (double s = lo1; s <= hi1 + 1e-9; s += kDenseSpacing_m)
    for (double t = lo2; t <= hi2 + 1e-9; t += kDenseSpacing_m)
      out.add(mean + s * e1 + t * e2, class_id, 1.0f);
}

}  // namespace

void PrimitiveOptions::validate() const {
  const char* owner = "primitive completion";
  options::requireInRange(owner, "cluster tolerance", cluster_tolerance_m, 0.01, 10.0);
  options::requireInRange(owner, "line inlier distance", line_inlier_m, 0.001, 1.0);
  options::requireInRange(owner, "line points", min_line_points, 2, 1000);
  options::requireInRange(owner, "line length", min_line_length_m, 0.0, 100.0);
  options::requireInRange(owner, "pipe radius", pipe_radius_m, 0.001, 2.0);
  options::requireInRange(owner, "stone radius", stone_radius_m, 0.001, 2.0);
  options::requireInRange(owner, "board spread", board_min_spread_m, 0.01, 10.0);
  options::requireInRange(owner, "corroboration radius", corroboration_radius_m, 0.0, 100.0);
}

DenseCloud completeWithPrimitives(const std::vector<SparseApex>& input, const PrimitiveOptions& o) {
  o.validate();
  DenseCloud out;
  std::vector<Eigen::Vector3d> points;
  for (const SparseApex& a : input)
    if (a.position.allFinite()) points.push_back(a.position);
  if (points.empty()) return out;
  const std::vector<bool> alone = uncorroboratedPoints(points, o.corroboration_radius_m);
  const ApexGroups groups = groupApexes(points, o);

  const int pipe = classId("pipe"), stone = classId("stone");
  const auto board = static_cast<std::uint8_t>(classId("board"));
  // Pipes: each line a cylinder whose top runs along it (the apexes are the tops).
  const Eigen::Vector3d down(0.0, 0.0, -o.pipe_radius_m);
  for (const ApexLine& line : groups.lines)
    addCylinder(out, line.start + down, line.end + down, o.pipe_radius_m, pipe);
  for (const std::vector<std::size_t>& left : groups.rest) {
    // Boards: what is left of a cluster spreads in both horizontal directions.
    if (left.size() >= 3) {
      std::vector<Eigen::Vector3d> group;
      for (std::size_t i : left) group.push_back(points[i]);
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& p : group) mean += p.head<2>();
      mean /= static_cast<double>(group.size());
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (const auto& p : group) cov += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
      cov /= static_cast<double>(group.size());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      if (std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > o.board_min_spread_m) {
        addBoard(out, group, board);
        continue;
      }
    }
    for (std::size_t k : left) {
      const double r = alone[k] ? 0.5 * kUncorroboratedExtent_m : o.stone_radius_m;
      addSphere(out, points[k] - Eigen::Vector3d(0, 0, r), r, stone);
    }
  }
  return out;
}

}  // namespace gprmap::complete
