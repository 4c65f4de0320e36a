#include "gprmap/localize/localizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "gprmap/core/error.h"
#include "gprmap/localize/ascan_descriptor.h"

namespace gprmap::localize {
namespace {

constexpr std::size_t kTop = 5;

/// The records of one survey line, in trace order.
struct LineRecords {
  std::vector<const tiles::DescriptorRecord*> records;
  double spacing_m = 0.0;  ///< median distance between neighbours
};

std::vector<LineRecords> byLine(const std::vector<const tiles::DescriptorRecord*>& records) {
  std::map<std::pair<std::string, int>, std::vector<const tiles::DescriptorRecord*>> groups;
  for (const auto* r : records) groups[{r->survey, r->line}].push_back(r);
  std::vector<LineRecords> out;
  for (auto& [key, list] : groups) {
    std::sort(list.begin(), list.end(),
              [](const auto* a, const auto* b) { return a->trace < b->trace; });
    LineRecords l;
    l.records = list;
    std::vector<double> gaps;
    for (std::size_t i = 1; i < list.size(); ++i)
      gaps.push_back((list[i]->position_P - list[i - 1]->position_P).norm());
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
      l.spacing_m = gaps[gaps.size() / 2];
    }
    out.push_back(std::move(l));
  }
  return out;
}

/// Correlation of a query descriptor with the line's descriptor interpolated at coordinate c.
double correlationAt(const LineRecords& line, double c, const std::vector<float>& q) {
  const auto i0 = static_cast<std::size_t>(std::floor(c));
  const std::size_t i1 = std::min(i0 + 1, line.records.size() - 1);
  const double w = c - static_cast<double>(i0);
  const std::vector<float>& a = line.records[i0]->vector;
  const std::vector<float>& b = line.records[i1]->vector;
  double dot = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double v = (1.0 - w) * a[k] + w * b[k];
    dot += v * q[k];
    norm += v * v;
  }
  return norm > 0.0 ? dot / std::sqrt(norm) : 0.0;
}

Eigen::Vector3d positionAt(const LineRecords& line, double c) {
  const auto i0 = static_cast<std::size_t>(std::floor(c));
  const std::size_t i1 = std::min(i0 + 1, line.records.size() - 1);
  const double w = c - static_cast<double>(i0);
  return (1.0 - w) * line.records[i0]->position_P + w * line.records[i1]->position_P;
}

struct Hypothesis {
  std::size_t line = 0;
  double start = 0.0;  ///< coordinate of the first query trace
  int direction = 1;
  double score = -2.0;
};

double scoreHypothesis(const LineRecords& line, const Hypothesis& h, const LocalizeQuery& q,
                       double step_traces) {
  const double last = static_cast<double>(line.records.size()) - 1.0;
  double sum = 0.0;
  for (std::size_t k = 0; k < q.descriptors.size(); ++k) {
    const double c = h.start + h.direction * step_traces * static_cast<double>(k);
    if (c < 0.0 || c > last) return -2.0;
    sum += correlationAt(line, c, q.descriptors[k]);
  }
  return sum / static_cast<double>(q.descriptors.size());
}

const tiles::DescriptorRecord& nearestRecord(
    const std::vector<const tiles::DescriptorRecord*>& records, const Eigen::Vector3d& p) {
  const tiles::DescriptorRecord* best = records.front();
  for (const auto* r : records)
    if ((r->position_P - p).squaredNorm() < (best->position_P - p).squaredNorm()) best = r;
  return *best;
}

}  // namespace

LocalizeMethod localizeMethodFromName(const std::string& name) {
  if (name == "correlation") return LocalizeMethod::kCorrelation;
  if (name == "sequence") return LocalizeMethod::kSequence;
  throw ConfigError(
      fmt::format("unknown localization method '{}' (correlation or sequence)", name));
}

const char* localizeMethodName(LocalizeMethod m) {
  return m == LocalizeMethod::kCorrelation ? "correlation" : "sequence";
}

void LocalizeOptions::validate() const {
  if (max_lag < 0 || max_lag > 64)
    throw ConfigError(fmt::format("max lag must be 0..64 samples, got {}", max_lag));
  if (!(sub_trace_step > 0.0 && sub_trace_step <= 1.0))
    throw ConfigError("sub-trace step must be in (0, 1]");
  if (refine_best < 1) throw ConfigError("refine_best must be >= 1");
}

LocalizeResult localize(const std::vector<tiles::DescriptorRecord>& all, const LocalizeQuery& query,
                        const LocalizeOptions& options) {
  options.validate();
  if (query.descriptors.empty()) throw ConfigError("localize: the query has no A-scan");
  if (!(query.radius_m > 0.0))
    throw ConfigError(fmt::format("localize: prior radius must be > 0 m, got {}", query.radius_m));
  std::vector<const tiles::DescriptorRecord*> records;
  std::string other_kind;
  for (const auto& r : all) {
    if ((r.position_P - query.prior_P).head<2>().norm() > query.radius_m) continue;
    if (!query.kind.empty() && !r.kind.empty() && r.kind != query.kind) {
      other_kind = r.kind;  // a map may hold several kinds (surveys described differently)
      continue;
    }
    records.push_back(&r);
  }
  if (records.empty() && !other_kind.empty()) {
    throw ConfigError(
        fmt::format("localize: the map's descriptors near the prior are \"{}\", the query's "
                    "\"{}\": another method, time "
                    "window or setting",
                    other_kind, query.kind));
  }
  if (records.empty()) {
    throw FormatError(
        fmt::format("localize: no descriptor records within {} m of the prior", query.radius_m));
  }
  const std::size_t dim = records.front()->vector.size();
  for (const auto& q : query.descriptors) {
    if (q.size() != dim) {
      throw ConfigError(
          fmt::format("localize: query descriptors have {} values, the map's {}", q.size(), dim));
    }
  }
  LocalizeResult result;
  result.searched = records.size();
  if (options.method == LocalizeMethod::kCorrelation || query.descriptors.size() == 1) {
    std::vector<std::pair<double, const tiles::DescriptorRecord*>> scored;
    for (const auto* r : records)
      scored.push_back({bestCorrelation(query.descriptors.front(), r->vector, options.max_lag), r});
    const std::size_t k = std::min<std::size_t>(kTop, scored.size());
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(k), scored.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    result.position_P = scored.front().second->position_P;
    result.score = scored.front().first;
    result.record = *scored.front().second;
    for (std::size_t i = 0; i < k; ++i) result.top.push_back(*scored[i].second);
    return result;
  }
  if (!(query.spacing_m > 0.0))
    throw ConfigError("localize: a sequence needs the spacing between its traces");
  const std::vector<LineRecords> lines = byLine(records);
  // Coarse: every record as the first trace, both directions; then the best refined finely.
  std::vector<Hypothesis> coarse;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].records.size() < 2 || !(lines[l].spacing_m > 0.0)) continue;
    const double step = query.spacing_m / lines[l].spacing_m;
    for (std::size_t j = 0; j < lines[l].records.size(); ++j) {
      for (int dir : {1, -1}) {
        Hypothesis h{l, double(j), dir};
        h.score = scoreHypothesis(lines[l], h, query, step);
        if (h.score > -2.0) coarse.push_back(h);
      }
    }
  }
  if (coarse.empty())
    throw FormatError(
        "localize: no database line within the prior is long enough for the sequence");
  const std::size_t keep =
      std::min<std::size_t>(coarse.size(), static_cast<std::size_t>(options.refine_best));
  std::partial_sort(coarse.begin(), coarse.begin() + static_cast<std::ptrdiff_t>(keep),
                    coarse.end(),
                    [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  std::vector<Hypothesis> refined;
  for (std::size_t i = 0; i < keep; ++i) {
    const LineRecords& line = lines[coarse[i].line];
    const double step = query.spacing_m / line.spacing_m;
    Hypothesis best = coarse[i];
    for (double u = -1.0; u <= 1.0 + 1e-9; u += options.sub_trace_step) {
      Hypothesis h = coarse[i];
      h.start = coarse[i].start + u;
      h.score = scoreHypothesis(line, h, query, step);
      if (h.score > best.score) best = h;
    }
    refined.push_back(best);
  }
  std::sort(refined.begin(), refined.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  result.position_P = positionAt(lines[refined.front().line], refined.front().start);
  result.score = refined.front().score;
  result.record = nearestRecord(records, result.position_P);
  for (const Hypothesis& h : refined) {
    const tiles::DescriptorRecord& r = nearestRecord(records, positionAt(lines[h.line], h.start));
    const bool seen =
        std::any_of(result.top.begin(), result.top.end(), [&](const tiles::DescriptorRecord& t) {
          return t.survey == r.survey && t.line == r.line && t.trace == r.trace;
        });
    if (!seen) result.top.push_back(r);
    if (result.top.size() == kTop) break;
  }
  return result;
}

LocalizeResult localizeInStore(const tiles::TileStore& store, const LocalizeQuery& query,
                               const LocalizeOptions& options) {
  const std::vector<tiles::DescriptorRecord> records =
      store.descriptorsNear(query.prior_P, query.radius_m);
  if (records.empty()) {
    throw FormatError(
        fmt::format("{}: no descriptor records within {} m of the prior (tiles without "
                    "descriptors, or a prior outside the map)",
                    store.folder().string(), query.radius_m));
  }
  return localize(records, query, options);
}

}  // namespace gprmap::localize
