#include "run_tracking.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace gprmap::survey {

bool linkableApexes(const SparsePoint& a, const SparsePoint& b, double link_distance_m,
                    double depth_tolerance_m) {
  if (a.line == b.line) return false;
  const double d = (a.position_P - b.position_P).head<2>().norm();
  const double dz = std::abs(a.position_P.z() - b.position_P.z());
  return d <= link_distance_m && dz <= depth_tolerance_m + 0.1 * d;  // false for a NaN
}

PlanAxis planAxis(const std::vector<SparsePoint>& points, const std::vector<std::size_t>& members) {
  PlanAxis a;
  const double n = static_cast<double>(members.size());
  for (std::size_t i : members) a.mean += points[i].position_P.head<2>();
  a.mean /= n;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i : members) {
    const Eigen::Vector2d d = points[i].position_P.head<2>() - a.mean;
    sxx += d.x() * d.x() / n;
    syy += d.y() * d.y() / n;
    sxy += d.x() * d.y() / n;
  }
  // The 2 x 2 scatter's eigenvectors and eigenvalues in closed form.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  a.along = {std::cos(angle), std::sin(angle)};
  const double middle = 0.5 * (sxx + syy), half_gap = std::hypot(0.5 * (sxx - syy), sxy);
  a.along_sd_m = std::sqrt(std::max(middle + half_gap, 0.0));
  a.across_sd_m = std::sqrt(std::max(middle - half_gap, 0.0));
  return a;
}

namespace {

/// A run's plan axis and its depth, linear in the distance along that axis.
struct RunFit {
  PlanAxis axis;
  double mean_z = 0.0, slope = 0.0;  ///< z at the mean, dz per metre along

  /// (along, across) of a plan position, from the mean.
  Eigen::Vector2d local(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d d = p.head<2>() - axis.mean;
    const Eigen::Vector2d& u = axis.along;
    return {d.dot(u), u.x() * d.y() - u.y() * d.x()};
  }
  double zAt(double u) const { return mean_z + slope * u; }
};

RunFit fitRun(const std::vector<SparsePoint>& points, const std::vector<std::size_t>& run) {
  RunFit f;
  f.axis = planAxis(points, run);
  for (std::size_t i : run) f.mean_z += points[i].position_P.z() / static_cast<double>(run.size());
  double suu = 0.0, suz = 0.0;
  for (std::size_t i : run) {
    const double u = f.local(points[i].position_P).x();  // the mean of u is 0
    suu += u * u;
    suz += u * (points[i].position_P.z() - f.mean_z);
  }
  f.slope = suu > 1e-12 ? suz / suu : 0.0;
  return f;
}

/// Apexes bucketed by plan position in square cells (those without a place left out).
class PlanGrid {
 public:
  PlanGrid(const std::vector<SparsePoint>& points, double cell_m) : cell_m_(cell_m) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].position_P.allFinite())
        cells_[key(points[i].position_P.head<2>())].push_back(i);
  }
  /// Every apex in the cells within `reach_m` of `p`.
  std::vector<std::size_t> near(const Eigen::Vector2d& p, double reach_m) const {
    std::vector<std::uint64_t> keys;
    addCells(p, static_cast<int>(std::ceil(reach_m / cell_m_)), keys);
    return apexesIn(keys);
  }
  /// Every apex in the cells within `reach_m` of the segment from `a` to `b`, each once.
  std::vector<std::size_t> near(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                double reach_m) const {
    // Samples half a cell apart: a point within reach of the segment lies within reach plus a
    // quarter cell of a sample.
    const int steps = 1 + static_cast<int>((b - a).norm() / (0.5 * cell_m_));
    const int ring = static_cast<int>(std::ceil(reach_m / cell_m_ + 0.25));
    std::vector<std::uint64_t> keys;
    for (int s = 0; s <= steps; ++s) addCells(a + (b - a) * (double(s) / steps), ring, keys);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    return apexesIn(keys);
  }

 private:
  void addCells(const Eigen::Vector2d& p, int ring, std::vector<std::uint64_t>& keys) const {
    const std::int64_t cx = cellOf(p.x()), cy = cellOf(p.y());
    for (int dx = -ring; dx <= ring; ++dx)
      for (int dy = -ring; dy <= ring; ++dy) keys.push_back(pack(cx + dx, cy + dy));
  }
  std::vector<std::size_t> apexesIn(const std::vector<std::uint64_t>& keys) const {
    std::vector<std::size_t> out;
    for (std::uint64_t k : keys) {
      const auto it = cells_.find(k);
      if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    return out;
  }
  std::int64_t cellOf(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_m_)); }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(y) & 0xffffffffu);
  }
  std::uint64_t key(const Eigen::Vector2d& p) const { return pack(cellOf(p.x()), cellOf(p.y())); }
  double cell_m_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

/// The run grown from a seed pair among the apexes still free: at each step the free apex of a
/// line not in the run, within the run's width and depth, that is nearest beyond (or between) its
/// ends, ties by distance from its plan line.
std::vector<std::size_t> growRun(const std::vector<SparsePoint>& points,
                                 const std::vector<bool>& taken, const PlanGrid& grid,
                                 std::size_t i, std::size_t j, const RunTrackingOptions& o) {
  std::vector<std::size_t> run{i, j};
  std::vector<int> lines{points[i].line, points[j].line};
  for (;;) {
    const RunFit f = fitRun(points, run);
    double lo = 0.0, hi = 0.0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const double u = f.local(points[run[k]].position_P).x();
      lo = k == 0 ? u : std::min(lo, u);
      hi = k == 0 ? u : std::max(hi, u);
    }
    const Eigen::Vector2d a = f.axis.mean + (lo - o.link_distance_m) * f.axis.along;
    const Eigen::Vector2d b = f.axis.mean + (hi + o.link_distance_m) * f.axis.along;
    std::pair<double, double> best_key{0.0, 0.0};
    std::size_t best = points.size();
    for (std::size_t k : grid.near(a, b, o.width_m)) {
      if (taken[k] || std::find(lines.begin(), lines.end(), points[k].line) != lines.end())
        continue;
      const Eigen::Vector2d uv = f.local(points[k].position_P);
      if (!(std::abs(uv.y()) <= o.width_m)) continue;
      if (!(std::abs(points[k].position_P.z() - f.zAt(uv.x())) <= o.depth_tolerance_m)) continue;
      const double gap = std::max({0.0, uv.x() - hi, lo - uv.x()});
      if (gap > o.link_distance_m) continue;
      const std::pair<double, double> key{gap, std::abs(uv.y())};
      if (best == points.size() || key < best_key || (key == best_key && k < best)) {
        best_key = key;
        best = k;
      }
    }
    if (best == points.size()) return run;
    run.push_back(best);
    lines.push_back(points[best].line);
  }
}

using SeedPair = std::pair<std::size_t, std::size_t>;  ///< first < second

/// A grown run, with the seed pairs it stands for: its own first, then those of the pairs offered
/// with it whose apexes both lie in it, which would mostly grow it again and are not grown.
struct Candidate {
  std::vector<std::size_t> run;
  double residual = 0.0;  ///< sum of squared distances from its plan line
  std::vector<SeedPair> seeds;
  bool operator<(const Candidate& o) const {  // priority_queue pops the largest
    if (run.size() != o.run.size()) return run.size() < o.run.size();
    if (residual != o.residual) return residual > o.residual;
    return seeds.front() > o.seeds.front();
  }
};

std::vector<std::vector<std::size_t>> straightRuns(const std::vector<SparsePoint>& points,
                                                   const PlanGrid& grid,
                                                   const RunTrackingOptions& options) {
  const std::size_t min_points = std::max<std::size_t>(options.min_points, 3);
  std::vector<bool> taken(points.size(), false), in_run(points.size(), false);
  const auto pairKey = [&](std::size_t a, std::size_t b) {
    return static_cast<std::uint64_t>(std::min(a, b)) * points.size() + std::max(a, b);
  };
  std::priority_queue<Candidate> queue;
  // Grows the runs of `seeds` (in order, those with both apexes free): each one's run, unless a
  // run grown before from these seeds holds both its apexes; queues those long enough.
  const auto growRuns = [&](const std::vector<SeedPair>& seeds) {
    std::unordered_map<std::uint64_t, std::size_t> position;
    for (std::size_t s = 0; s < seeds.size(); ++s)
      position.emplace(pairKey(seeds[s].first, seeds[s].second), s);
    std::vector<bool> stood_for(seeds.size(), false);
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      const auto [i, j] = seeds[s];
      if (stood_for[s] || taken[i] || taken[j]) continue;
      Candidate c;
      c.run = growRun(points, taken, grid, i, j, options);
      c.seeds.push_back(seeds[s]);
      stood_for[s] = true;
      for (std::size_t k : c.run) in_run[k] = true;
      for (std::size_t a : c.run)
        for (std::size_t b : grid.near(points[a].position_P.head<2>(), options.link_distance_m)) {
          if (b <= a || !in_run[b]) continue;
          const auto it = position.find(pairKey(a, b));
          if (it == position.end() || stood_for[it->second]) continue;
          stood_for[it->second] = true;
          c.seeds.push_back(seeds[it->second]);
        }
      for (std::size_t k : c.run) in_run[k] = false;
      if (c.run.size() < min_points) continue;
      c.residual =
          static_cast<double>(c.run.size()) * std::pow(planAxis(points, c.run).across_sd_m, 2);
      queue.push(std::move(c));
    }
  };
  // Seed pairs: each apex with its two nearest linkable apexes on every other line (all pairs
  // would be quadratic in cluttered ground; on the choice sets one, two, three or all give the
  // same objects).
  constexpr int kSeedsPerLine = 2;
  std::vector<SeedPair> seeds;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].position_P.allFinite()) continue;
    std::vector<std::tuple<int, double, std::size_t>> near;  // line, distance, apex
    for (std::size_t j : grid.near(points[i].position_P.head<2>(), options.link_distance_m))
      if (j != i &&
          linkableApexes(points[i], points[j], options.link_distance_m, options.depth_tolerance_m))
        near.emplace_back(points[j].line,
                          (points[j].position_P - points[i].position_P).head<2>().norm(), j);
    std::sort(near.begin(), near.end());
    int line = 0, count = 0;
    for (std::size_t k = 0; k < near.size(); ++k) {
      const auto [l, d, j] = near[k];
      count = k > 0 && l == line ? count + 1 : 1;
      line = l;
      if (count > kSeedsPerLine) continue;
      seeds.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  growRuns(seeds);
  // The longest (then the straightest) first. A run taken makes the queued runs that share an
  // apex with it stale: the seeds they stand for are grown again among the apexes still free.
  // A run that shares none would grow the same (each step takes the best free apex, and those it
  // took are still free); one grown again may come out longer than it was queued, so the order is
  // longest first only nearly.
  std::vector<std::vector<std::size_t>> runs;
  while (!queue.empty()) {
    Candidate c = queue.top();
    queue.pop();
    if (std::any_of(c.run.begin(), c.run.end(), [&](std::size_t k) { return taken[k]; })) {
      growRuns(c.seeds);
      continue;
    }
    for (std::size_t k : c.run) taken[k] = true;
    const RunFit f = fitRun(points, c.run);
    std::sort(c.run.begin(), c.run.end(), [&](std::size_t a, std::size_t b) {
      return f.local(points[a].position_P).x() < f.local(points[b].position_P).x();
    });
    runs.push_back(std::move(c.run));
  }
  return runs;
}

std::vector<RunContinuation> runContinuations(const std::vector<SparsePoint>& points,
                                              const PlanGrid& grid,
                                              const std::vector<std::vector<std::size_t>>& runs,
                                              const RunTrackingOptions& options) {
  std::vector<bool> in_run(points.size(), false);
  for (const auto& run : runs)
    for (std::size_t k : run) in_run[k] = true;
  const double cone = std::tan(options.continuation_cone_deg * M_PI / 180.0);
  struct Found {
    double distance_m;
    RunContinuation c;
  };
  std::vector<Found> found;
  for (const auto& run : runs) {
    const PlanAxis axis = planAxis(points, run);
    for (const bool back : {false, true}) {
      const std::size_t end = back ? run.back() : run.front();
      const Eigen::Vector2d ahead = back ? axis.along : Eigen::Vector2d(-axis.along);
      const Eigen::Vector3d& at = points[end].position_P;
      std::optional<Found> best;
      for (std::size_t j :
           grid.near(at.head<2>(), std::hypot(options.link_distance_m,
                                              options.link_distance_m * cone + options.width_m))) {
        if (in_run[j] || std::any_of(run.begin(), run.end(), [&](std::size_t k) {
              return points[k].line == points[j].line;
            }))
          continue;
        const Eigen::Vector2d d = (points[j].position_P - at).head<2>();
        const double gap = d.dot(ahead), across = std::abs(ahead.x() * d.y() - ahead.y() * d.x());
        if (!(gap > 0.0 && gap <= options.link_distance_m &&
              across <= gap * cone + options.width_m &&
              std::abs(points[j].position_P.z() - at.z()) <= options.depth_tolerance_m))
          continue;
        if (!best || d.norm() < best->distance_m) best = Found{d.norm(), {end, j}};
      }
      if (best) found.push_back(*best);
    }
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    return std::tie(a.distance_m, a.c.apex, a.c.end) < std::tie(b.distance_m, b.c.apex, b.c.end);
  });
  std::vector<bool> gone_on(points.size(), false);
  std::vector<RunContinuation> out;
  for (const Found& f : found)
    if (!gone_on[f.c.apex]) {
      gone_on[f.c.apex] = true;
      out.push_back(f.c);
    }
  return out;
}

}  // namespace

TrackedRuns trackRuns(const std::vector<SparsePoint>& points, const RunTrackingOptions& options) {
  const PlanGrid grid(points, options.link_distance_m);
  TrackedRuns out;
  out.runs = straightRuns(points, grid, options);
  out.continuations = runContinuations(points, grid, out.runs, options);
  return out;
}

}  // namespace gprmap::survey
