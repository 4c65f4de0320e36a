#include "run_tracking.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace gprmap::survey {
namespace {

/// A run's least-squares plan line (principal direction through the mean) and its depth, linear
/// in the distance along that line.
struct RunFit {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();
  double mean_z = 0.0, slope = 0.0;  ///< z at the mean, dz per metre along

  /// (along, across) of a plan position, from the mean.
  Eigen::Vector2d local(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d d = p.head<2>() - mean;
    return {d.dot(along), along.x() * d.y() - along.y() * d.x()};
  }
  double zAt(double u) const { return mean_z + slope * u; }
};

RunFit fitRun(const std::vector<SparsePoint>& points, const std::vector<std::size_t>& run) {
  RunFit f;
  const double n = static_cast<double>(run.size());
  for (std::size_t i : run) f.mean += points[i].position_P.head<2>();
  f.mean /= n;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i : run) {
    const Eigen::Vector2d d = points[i].position_P.head<2>() - f.mean;
    sxx += d.x() * d.x();
    syy += d.y() * d.y();
    sxy += d.x() * d.y();
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  f.along = {std::cos(angle), std::sin(angle)};
  double suu = 0.0, suz = 0.0, sz = 0.0;
  for (std::size_t i : run) sz += points[i].position_P.z();
  f.mean_z = sz / n;
  for (std::size_t i : run) {
    const double u = f.local(points[i].position_P).x();  // the mean of u is 0
    suu += u * u;
    suz += u * (points[i].position_P.z() - f.mean_z);
  }
  f.slope = suu > 1e-12 ? suz / suu : 0.0;
  return f;
}

/// Apexes bucketed by plan position in square cells, for the search along a run's corridor.
class PlanGrid {
 public:
  PlanGrid(const std::vector<SparsePoint>& points, double cell_m) : cell_m_(cell_m) {
    for (std::size_t i = 0; i < points.size(); ++i)  // a point without a place is in no run
      if (points[i].position_P.allFinite())
        cells_[key(points[i].position_P.head<2>())].push_back(i);
  }
  /// Every apex in the cells within `reach_m` of the segment from `a` to `b`, each once.
  std::vector<std::size_t> near(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                double reach_m) const {
    std::vector<std::int64_t> keys;
    const int steps = 1 + static_cast<int>((b - a).norm() / (0.5 * cell_m_));
    const int ring = 1 + static_cast<int>(reach_m / cell_m_);
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (double(s) / steps);
      const auto [cx, cy] = cellOf(p);
      for (int dx = -ring; dx <= ring; ++dx)
        for (int dy = -ring; dy <= ring; ++dy) keys.push_back(pack(cx + dx, cy + dy));
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<std::size_t> out;
    for (std::int64_t k : keys) {
      const auto it = cells_.find(k);
      if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    return out;
  }

 private:
  std::pair<std::int64_t, std::int64_t> cellOf(const Eigen::Vector2d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_m_)),
            static_cast<std::int64_t>(std::floor(p.y() / cell_m_))};
  }
  static std::int64_t pack(std::int64_t x, std::int64_t y) { return (x << 32) ^ (y & 0xffffffff); }
  std::int64_t key(const Eigen::Vector2d& p) const {
    const auto [x, y] = cellOf(p);
    return pack(x, y);
  }
  double cell_m_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

bool seedPair(const SparsePoint& a, const SparsePoint& b, const RunTrackingOptions& o) {
  if (a.line == b.line) return false;
  const double d = (a.position_P - b.position_P).head<2>().norm();
  const double dz = std::abs(a.position_P.z() - b.position_P.z());
  return d <= o.link_distance_m && dz <= o.depth_tolerance_m + 0.1 * d;
}

/// The run grown from a seed pair among the apexes still free: at each step the free apex of a
/// line not in the run, within the run's width and depth, that is nearest beyond (or between) its
/// ends, ties by distance from its line.
std::vector<std::size_t> growRun(const std::vector<SparsePoint>& points,
                                 const std::vector<bool>& taken, const PlanGrid& grid,
                                 std::size_t i, std::size_t j, const RunTrackingOptions& o) {
  std::vector<std::size_t> run{i, j};
  for (;;) {
    const RunFit f = fitRun(points, run);
    double lo = 0.0, hi = 0.0;
    std::set<int> lines;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const double u = f.local(points[run[k]].position_P).x();
      lo = k == 0 ? u : std::min(lo, u);
      hi = k == 0 ? u : std::max(hi, u);
      lines.insert(points[run[k]].line);
    }
    const Eigen::Vector2d a = f.mean + (lo - o.link_distance_m) * f.along;
    const Eigen::Vector2d b = f.mean + (hi + o.link_distance_m) * f.along;
    std::tuple<double, double, std::size_t> best{0.0, 0.0, points.size()};
    for (std::size_t k : grid.near(a, b, o.width_m)) {
      if (taken[k] || lines.count(points[k].line) > 0) continue;
      const Eigen::Vector2d uv = f.local(points[k].position_P);
      if (std::abs(uv.y()) > o.width_m) continue;
      if (std::abs(points[k].position_P.z() - f.zAt(uv.x())) > o.depth_tolerance_m) continue;
      const double gap = std::max({0.0, uv.x() - hi, lo - uv.x()});
      if (gap > o.link_distance_m) continue;
      const std::tuple<double, double, std::size_t> candidate{gap, std::abs(uv.y()), k};
      if (std::get<2>(best) == points.size() || candidate < best) best = candidate;
    }
    if (std::get<2>(best) == points.size()) return run;
    run.push_back(std::get<2>(best));
  }
}

/// Sum of squared distances of a run's apexes from its plan line.
double acrossResidual(const std::vector<SparsePoint>& points, const std::vector<std::size_t>& run) {
  const RunFit f = fitRun(points, run);
  double sum = 0.0;
  for (std::size_t k : run) sum += std::pow(f.local(points[k].position_P).y(), 2);
  return sum;
}

}  // namespace

std::vector<std::vector<std::size_t>> trackStraightRuns(const std::vector<SparsePoint>& points,
                                                        const RunTrackingOptions& options) {
  const PlanGrid grid(points, options.link_distance_m);
  std::vector<bool> taken(points.size(), false);
  // The seed pairs' runs, the longest (then the straightest) first. A run taken makes the runs
  // that share an apex with it stale: they are grown again from their seed, if it is still free,
  // and queued anew; a run that shares none would grow the same, since each step takes the best
  // free apex and those it took are still free.
  struct Candidate {
    std::vector<std::size_t> run;
    double residual = 0.0;
    std::size_t i = 0, j = 0;
    bool operator<(const Candidate& o) const {  // priority_queue pops the largest
      return std::make_tuple(run.size(), -residual, -double(i), -double(j)) <
             std::make_tuple(o.run.size(), -o.residual, -double(o.i), -double(o.j));
    }
  };
  std::priority_queue<Candidate> queue;
  const auto grownFrom = [&](std::size_t i, std::size_t j) {
    Candidate c;
    c.run = growRun(points, taken, grid, i, j, options);
    c.residual = acrossResidual(points, c.run);
    c.i = i;
    c.j = j;
    return c;
  };
  const auto queueIfLong = [&](Candidate c) {
    if (c.run.size() >= options.min_points) queue.push(std::move(c));
  };
  // A seed pair both of whose apexes lie in a run grown before would mostly grow that run again:
  // a utility crossing many lines is grown a few times, not once a pair of its apexes.
  std::unordered_set<std::uint64_t> grown_pairs;
  const auto pairKey = [&](std::size_t a, std::size_t b) {
    return static_cast<std::uint64_t>(std::min(a, b)) * points.size() + std::max(a, b);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d p = points[i].position_P.head<2>();
    if (!p.allFinite()) continue;
    for (std::size_t j : grid.near(p, p, options.link_distance_m)) {
      if (j <= i || !seedPair(points[i], points[j], options) || grown_pairs.count(pairKey(i, j)))
        continue;
      Candidate c = grownFrom(i, j);
      for (std::size_t a = 0; a < c.run.size(); ++a)
        for (std::size_t b = a + 1; b < c.run.size(); ++b)
          grown_pairs.insert(pairKey(c.run[a], c.run[b]));
      queueIfLong(std::move(c));
    }
  }
  std::vector<std::vector<std::size_t>> runs;
  while (!queue.empty()) {
    Candidate c = queue.top();
    queue.pop();
    const bool stale =
        std::any_of(c.run.begin(), c.run.end(), [&](std::size_t k) { return taken[k]; });
    if (stale) {
      if (!taken[c.i] && !taken[c.j]) queueIfLong(grownFrom(c.i, c.j));
      continue;
    }
    for (std::size_t k : c.run) taken[k] = true;
    runs.push_back(std::move(c.run));
  }
  return runs;
}

}  // namespace gprmap::survey
