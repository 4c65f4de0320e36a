#include "gprmap/survey/classify.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "run_tracking.h"

namespace gprmap::survey {
namespace {

struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

/// The apex classifier's votes of a group's points: sums over them of the log probabilities of
/// each class, of a utility (pipe or cable) and of anything else (stone, board or void), each
/// probability floored so that one confident apex does not veto the group.
struct ApexVotes {
  std::vector<double> by_class;  ///< indexed by class id - 1, as the probabilities are
  double utility = 0.0, other = 0.0;
  int pipeOrCable() const {
    static const int pipe = classId("pipe"), cable = classId("cable");
    return by_class[cable - 1] > by_class[pipe - 1] ? cable : pipe;
  }
  int mostLikely() const {
    return 1 +
           static_cast<int>(std::max_element(by_class.begin(), by_class.end()) - by_class.begin());
  }
};

/// nullopt where no point of `members` was classed from its B-scan.
std::optional<ApexVotes> apexVotes(const std::vector<SparsePoint>& points,
                                   const std::vector<std::size_t>& members) {
  static const std::size_t pipe = classId("pipe") - 1, cable = classId("cable") - 1,
                           stone = classId("stone") - 1, board = classId("board") - 1,
                           cavity = classId("void") - 1;
  const auto logOf = [](double p) {
    constexpr double kFloor = 1e-6;
    return std::log(std::max(p, kFloor));
  };
  ApexVotes v;
  v.by_class.assign(detect::kApexClasses, 0.0);
  int voters = 0;
  for (std::size_t i : members) {
    if (!points[i].classedFromBscan()) continue;
    const std::vector<float>& p = points[i].class_probability;
    for (std::size_t k = 0; k < v.by_class.size(); ++k) v.by_class[k] += logOf(p[k]);
    v.utility += logOf(double(p[pipe]) + p[cable]);
    v.other += logOf(double(p[stone]) + p[board] + p[cavity]);
    ++voters;
  }
  if (voters == 0) return std::nullopt;
  return v;
}

/// Runs of this many apexes or fewer are no utility where their apexes' classes say so.
constexpr std::size_t kLongestRunVotedDown = 3;

double horizontalDistance(const SparsePoint& a, const SparsePoint& b) {
  return (a.position_P - b.position_P).head<2>().norm();
}

}  // namespace

void LinkClassifierOptions::validate() const {
  if (!(link_distance_m > 0.0)) throw ConfigError("link distance must be > 0 m");
  if (!(depth_tolerance_m >= 0.0)) throw ConfigError("depth tolerance must be >= 0 m");
  if (min_points_for_run < 2) throw ConfigError("a utility run needs at least 2 points");
  if (!(run_width_m > 0.0)) throw ConfigError("run width must be > 0 m");
  if (!(max_run_width_ratio > 0.0 && max_run_width_ratio < 1.0)) {
    throw ConfigError("run width ratio must be in (0, 1)");
  }
}

int classifyByLinking(std::vector<SparsePoint>& points, const LinkClassifierOptions& options) {
  options.validate();
  const int stone = classId("stone"), pipe = classId("pipe"), cable = classId("cable");
  const std::size_t n = points.size();
  DisjointSets sets(n);
  // Straight runs tracked line to line first; a left-over apex that goes on from a run's end in
  // its direction joins it (a utility that bends). Then every left-over apex (those that joined a
  // run included, so that a bent tail links on) finds its nearest apex on each other line (within
  // the link distance and the depth tolerance; a run's apex too, which then blocks the link), and
  // left-over mutual nearest neighbours are linked.
  std::vector<bool> linkable(n, true);
  if (options.track_runs) {
    RunTrackingOptions tracking;
    tracking.link_distance_m = options.link_distance_m;
    tracking.depth_tolerance_m = options.depth_tolerance_m;
    tracking.width_m = options.run_width_m;
    tracking.min_points = static_cast<std::size_t>(options.min_points_for_run);
    const TrackedRuns tracked = trackRuns(points, tracking);
    for (const std::vector<std::size_t>& run : tracked.runs)
      for (std::size_t k : run) {
        linkable[k] = false;
        sets.unite(k, run.front());
      }
    for (const RunContinuation& c : tracked.continuations) sets.unite(c.apex, c.end);
  }
  std::vector<std::map<int, std::pair<std::size_t, double>>> nearest(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!linkable[i]) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (!linkableApexes(points[i], points[j], options.link_distance_m, options.depth_tolerance_m))
        continue;
      const double d = horizontalDistance(points[i], points[j]);
      auto it = nearest[i].find(points[j].line);
      if (it == nearest[i].end() || d < it->second.second) nearest[i][points[j].line] = {j, d};
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& [line, best] : nearest[i]) {
      const auto back = nearest[best.first].find(points[i].line);
      if (back != nearest[best.first].end() && back->second.first == i) sets.unite(i, best.first);
    }
  }
  std::map<std::size_t, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < n; ++i) groups[sets.find(i)].push_back(i);
  int runs = 0, object = 0;
  for (const auto& [root, members] : groups) {
    const std::optional<ApexVotes> votes = apexVotes(points, members);
    // Not a run: a stone, unless its apexes' classes call it a utility (one crossed by too few
    // lines to link into a run, or by lines too far apart), or, where asked, whatever they say.
    int cls = !votes                          ? stone
              : options.apex_classes_for_all  ? votes->mostLikely()
              : votes->utility > votes->other ? votes->pipeOrCable()
                                              : stone;
    if (static_cast<int>(members.size()) >= options.min_points_for_run) {
      const PlanAxis axis = planAxis(points, members);
      const double along = axis.along_sd_m, across = axis.across_sd_m;
      // The extent along the run: a uniform spread of length L has a standard deviation L/sqrt(12).
      const double length_m = along * std::sqrt(12.0);
      // A short run whose apexes vote against a utility is not one: three stones, boards or
      // voids in a row, as crowded grids line them up (models/apex_classifier.md, "Runs tracked
      // line to line").
      const bool voted_down =
          votes && members.size() <= kLongestRunVotedDown && votes->other > votes->utility;
      if (!voted_down && length_m >= options.min_run_length_m &&
          across <= options.max_run_width_ratio * along) {
        if (votes) {
          cls = votes->pipeOrCable();
        } else {
          std::vector<double> radii;
          for (std::size_t i : members)
            if (points[i].radius_m) radii.push_back(*points[i].radius_m);
          double median_radius = options.cable_radius_m;  // unknown radius: a pipe
          if (!radii.empty()) {
            std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
            median_radius = radii[radii.size() / 2];
          }
          cls = median_radius < options.cable_radius_m ? cable : pipe;
        }
        ++runs;
      }
    }
    for (std::size_t i : members) {
      points[i].class_id = cls;
      points[i].object = object;
    }
    ++object;
  }
  return runs;
}

}  // namespace gprmap::survey
