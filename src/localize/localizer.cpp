#include "gprmap/localize/localizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>

#include "gprmap/core/error.h"
#include "gprmap/localize/ascan_descriptor.h"
#include "gprmap/localize/descriptor_whitening.h"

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

/// A single A-scan match (the correlation method, or a query of one trace) rather than a sequence.
bool matchesOneScan(const LocalizeQuery& query, const LocalizeOptions& options) {
  return options.method == LocalizeMethod::kCorrelation || query.descriptors.size() == 1;
}

/// How far from the prior a record a hypothesis uses may lie: the prior's radius bounds the
/// first trace, a sequence's last may lie (traces - 1) spacings further on.
double reach_m(const LocalizeQuery& query, const LocalizeOptions& options) {
  if (matchesOneScan(query, options) || !(query.spacing_m > 0.0)) return query.radius_m;
  return query.radius_m + query.spacing_m * static_cast<double>(query.descriptors.size() - 1);
}

bool withinPrior(const Eigen::Vector3d& p, const LocalizeQuery& query, double radius_m) {
  return (p - query.prior_P).head<2>().norm() <= radius_m;
}

/// The records within a query's reach of the query's kind, gathered one at a time.
struct PriorRecords {
  explicit PriorRecords(double reach) : reach_m(reach) {}
  std::vector<const tiles::DescriptorRecord*> records;
  std::string other_kind;  ///< a kind seen within the reach that is not the query's
  std::size_t seen = 0;    ///< records within the reach, any kind
  double reach_m;

  /// Takes `r` if it lies within the reach and is of the query's kind; its index in `records`
  /// or -1.
  long offer(const tiles::DescriptorRecord& r, const LocalizeQuery& query) {
    if (!withinPrior(r.position_P, query, reach_m)) return -1;
    ++seen;
    if (!query.kind.empty() && !r.kind.empty() && r.kind != query.kind) {
      other_kind = r.kind;  // a map may hold several kinds (surveys described differently)
      return -1;
    }
    records.push_back(&r);
    return static_cast<long>(records.size()) - 1;
  }
};

void checkQuery(const LocalizeQuery& query, const LocalizeOptions& options) {
  options.validate();
  if (query.descriptors.empty()) throw ConfigError("localize: the query has no A-scan");
  if (!(query.radius_m > 0.0))
    throw ConfigError(fmt::format("localize: prior radius must be > 0 m, got {}", query.radius_m));
  for (const auto& alternative : query.alternatives)
    if (alternative.size() != query.descriptors.size())
      throw ConfigError(fmt::format("localize: an alternative description of {} traces for {}",
                                    alternative.size(), query.descriptors.size()));
}

void checkRecords(const PriorRecords& prior, const LocalizeQuery& query) {
  if (prior.records.empty() && !prior.other_kind.empty()) {
    throw ConfigError(
        fmt::format("localize: the map's descriptors near the prior are \"{}\", the query's "
                    "\"{}\": another method, time "
                    "window or setting",
                    prior.other_kind, query.kind));
  }
  if (prior.records.empty()) {
    throw FormatError(
        fmt::format("localize: no descriptor records within {} m of the prior", query.radius_m));
  }
  const std::size_t dim = prior.records.front()->vector.size();
  const auto check = [&](const std::vector<std::vector<float>>& descriptors) {
    for (const auto& q : descriptors) {
      if (q.size() != dim) {
        throw ConfigError(
            fmt::format("localize: query descriptors have {} values, the map's {}", q.size(), dim));
      }
    }
  };
  check(query.descriptors);
  for (const auto& alternative : query.alternatives) check(alternative);
}

/// Where and how well a match scored: the records a single A-scan scored (each description's
/// list moved in whole, not copied: it may hold every record of a wide prior), and the
/// hypotheses a sequence scored, at their first traces.
struct ScoredPlaces {
  using Scored = std::vector<std::pair<double, const tiles::DescriptorRecord*>>;
  std::vector<Scored> records;
  std::vector<std::pair<double, Eigen::Vector3d>> points;
};

/// Candidates per query trace: indices into the prior's records.
using Candidates = std::vector<std::vector<std::size_t>>;

/// `places` gets every record scored (for the runner-up, which scan() takes over every
/// description of the query).
LocalizeResult singleScan(const std::vector<const tiles::DescriptorRecord*>& records,
                          const Candidates* candidates, const LocalizeQuery& query,
                          const LocalizeOptions& options, ScoredPlaces& places) {
  std::vector<std::pair<double, const tiles::DescriptorRecord*>> scored;
  // A learned descriptor is no time series: shifting its values means nothing.
  const int max_lag = isLearnedDescriptorKind(records.front()->kind) ? 0 : options.max_lag;
  const auto score = [&](const tiles::DescriptorRecord* r) {
    scored.push_back({bestCorrelation(query.descriptors.front(), r->vector, max_lag), r});
  };
  if (candidates) {
    for (std::size_t i : candidates->front()) score(records[i]);
  } else {
    for (const auto* r : records) score(r);
  }
  if (scored.empty()) throw FormatError("localize: the index gave no candidate within the prior");
  LocalizeResult result;
  result.scored = scored.size();
  const std::size_t k = std::min<std::size_t>(kTop, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(k), scored.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  result.position_P = scored.front().second->position_P;
  result.score = scored.front().first;
  result.record = *scored.front().second;
  for (std::size_t i = 0; i < k; ++i) {
    result.top.push_back(*scored[i].second);
    result.top_scores.push_back(scored[i].first);
  }
  places.records.push_back(std::move(scored));
  return result;
}

/// Coarse hypotheses: every record as the first trace (no candidates), or those that put a query
/// trace on one of its candidates; both directions.
std::vector<Hypothesis> coarseHypotheses(const std::vector<const tiles::DescriptorRecord*>& records,
                                         const std::vector<LineRecords>& lines,
                                         const Candidates* candidates, const LocalizeQuery& query) {
  std::vector<Hypothesis> coarse;
  const auto add = [&](std::size_t l, double start, int dir) {
    const double step = query.spacing_m / lines[l].spacing_m;
    Hypothesis h{l, start, dir};
    h.score = scoreHypothesis(lines[l], h, query, step);
    if (h.score > -2.0 && withinPrior(positionAt(lines[l], start), query, query.radius_m))
      coarse.push_back(h);
  };
  const auto usable = [&](std::size_t l) {
    return lines[l].records.size() >= 2 && lines[l].spacing_m > 0.0;
  };
  if (!candidates) {
    for (std::size_t l = 0; l < lines.size(); ++l) {
      if (!usable(l)) continue;
      for (std::size_t j = 0; j < lines[l].records.size(); ++j)
        for (int dir : {1, -1}) add(l, double(j), dir);
    }
    return coarse;
  }
  std::unordered_map<const tiles::DescriptorRecord*, std::pair<std::size_t, std::size_t>> where;
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (std::size_t j = 0; j < lines[l].records.size(); ++j) where[lines[l].records[j]] = {l, j};
  std::set<std::tuple<std::size_t, long, int>> seen;  // line, start in hundredths, direction
  for (std::size_t k = 0; k < candidates->size(); ++k) {
    for (std::size_t i : (*candidates)[k]) {
      const auto [l, j] = where.at(records[i]);
      if (!usable(l)) continue;
      const double step = query.spacing_m / lines[l].spacing_m;
      for (int dir : {1, -1}) {
        const double start = double(j) - dir * step * static_cast<double>(k);
        if (seen.insert({l, std::lround(100.0 * start), dir}).second) add(l, start, dir);
      }
    }
  }
  return coarse;
}

/// `places` gets every hypothesis scored, coarse and refined, at its first trace.
LocalizeResult sequenceScan(const std::vector<const tiles::DescriptorRecord*>& records,
                            const Candidates* candidates, const LocalizeQuery& query,
                            const LocalizeOptions& options, ScoredPlaces& places) {
  if (!(query.spacing_m > 0.0))
    throw ConfigError("localize: a sequence needs the spacing between its traces");
  const std::vector<LineRecords> lines = byLine(records);
  std::vector<Hypothesis> coarse = coarseHypotheses(records, lines, candidates, query);
  if (coarse.empty())
    throw FormatError(
        "localize: no database line near the prior is long enough for the sequence from a "
        "first trace within the prior");
  LocalizeResult result;
  result.scored = coarse.size();
  // The best coarse hypotheses refined at the fine step.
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
      if (h.score > best.score && withinPrior(positionAt(line, h.start), query, query.radius_m))
        best = h;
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
    if (!seen) {
      result.top.push_back(r);
      result.top_scores.push_back(h.score);
    }
    if (result.top.size() == kTop) break;
  }
  for (const std::vector<Hypothesis>* set : {&coarse, &refined})
    for (const Hypothesis& h : *set)
      places.points.emplace_back(h.score, positionAt(lines[h.line], h.start));
  return result;
}

/// Whitening needs statistics: a prior holding a single record is matched as it is.
bool whitens(const PriorRecords& prior, const LocalizeOptions& options) {
  return options.whiten && prior.records.size() >= 2 &&
         isLearnedDescriptorKind(prior.records.front()->kind);
}

/// `r` with its vector whitened.
tiles::DescriptorRecord whitened(const tiles::DescriptorRecord& r, const DescriptorWhitening& w) {
  tiles::DescriptorRecord out = r;
  out.vector = w.apply(r.vector);
  return out;
}

LocalizeQuery whitened(LocalizeQuery query, const DescriptorWhitening& w) {
  for (auto& d : query.descriptors) d = w.apply(d);
  for (auto& alternative : query.alternatives)
    for (auto& d : alternative) d = w.apply(d);
  return query;
}

/// The best place scored at least `distinct_m` (horizontally) from `result`'s answer, into
/// `result`; then whether the answer is doubtful.
void judge(LocalizeResult& result, const ScoredPlaces& places, const DoubtThresholds& doubt,
           double distinct_m) {
  const auto offer = [&](double score, const Eigen::Vector3d& p) {
    if (result.runner_up_score && score <= *result.runner_up_score) return;
    if ((p - result.position_P).head<2>().norm() < distinct_m) return;
    result.runner_up_score = score;
    result.runner_up_P = p;
  };
  for (const auto& list : places.records)
    for (const auto& [score, r] : list) offer(score, r->position_P);
  for (const auto& [score, p] : places.points) offer(score, p);
  result.doubt_thresholds = doubt;
  result.low_score = result.score < doubt.score;
  result.small_margin =
      result.runner_up_score && result.score - *result.runner_up_score < doubt.margin;
}

LocalizeResult scan(const PriorRecords& prior, const Candidates* candidates,
                    const LocalizeQuery& query, const LocalizeOptions& options) {
  ScoredPlaces places;  // over every description: another's second peak may be a distinct place
  const auto match = [&](const LocalizeQuery& q) {
    return matchesOneScan(q, options) ? singleScan(prior.records, candidates, q, options, places)
                                      : sequenceScan(prior.records, candidates, q, options, places);
  };
  std::vector<LocalizeResult> results{match(query)};
  LocalizeQuery q = query;
  q.alternatives.clear();
  for (const auto& alternative : query.alternatives) {
    q.descriptors = alternative;
    results.push_back(match(q));
  }
  std::size_t scored = 0;
  for (const LocalizeResult& r : results) scored += r.scored;
  LocalizeResult result = *std::max_element(
      results.begin(), results.end(),
      [](const LocalizeResult& a, const LocalizeResult& b) { return a.score < b.score; });
  judge(result, places,
        doubtThresholds(prior.records.front()->kind, matchesOneScan(query, options)),
        options.distinct_m);
  result.scored = scored;
  result.searched = prior.records.size();
  result.indexed = candidates != nullptr;
  return result;
}

}  // namespace

DoubtThresholds doubtThresholds(const std::string& kind, bool one_scan) {
  // Chosen on seeds 1-3 of every soil (18 000 queries per method) by the rule of
  // models/netvlad.md, "Doubtful answers".
  if (isLearnedDescriptorKind(kind))
    return one_scan ? DoubtThresholds{0.4, 0.05} : DoubtThresholds{0.3, 0.1};
  return one_scan ? DoubtThresholds{0.4, 0.01} : DoubtThresholds{0.4, 0.05};
}

DescriptorSearch descriptorSearchFromName(const std::string& name) {
  if (name == "auto") return DescriptorSearch::kAuto;
  if (name == "index") return DescriptorSearch::kIndex;
  if (name == "exact") return DescriptorSearch::kExact;
  throw ConfigError(fmt::format("unknown descriptor search '{}' (auto, index or exact)", name));
}

const char* descriptorSearchName(DescriptorSearch s) {
  switch (s) {
    case DescriptorSearch::kAuto:
      return "auto";
    case DescriptorSearch::kIndex:
      return "index";
    case DescriptorSearch::kExact:
      return "exact";
  }
  return "?";
}

void LocalizeOptions::validate() const {
  if (max_lag < 0 || max_lag > 64)
    throw ConfigError(fmt::format("max lag must be 0..64 samples, got {}", max_lag));
  if (!(sub_trace_step > 0.0 && sub_trace_step <= 1.0))
    throw ConfigError("sub-trace step must be in (0, 1]");
  if (refine_best < 1) throw ConfigError("refine_best must be >= 1");
  if (candidates < 1) throw ConfigError("candidates must be >= 1");
  if (!(distinct_m > 0.0)) throw ConfigError("the distance of a distinct match must be > 0 m");
  index.validate();
}

LocalizeResult localize(const std::vector<tiles::DescriptorRecord>& all, const LocalizeQuery& query,
                        const LocalizeOptions& options) {
  checkQuery(query, options);
  PriorRecords prior(reach_m(query, options));
  for (const auto& r : all) prior.offer(r, query);
  checkRecords(prior, query);
  if (!whitens(prior, options)) return scan(prior, nullptr, query, options);
  std::vector<const std::vector<float>*> vectors;
  for (const auto* r : prior.records) vectors.push_back(&r->vector);
  const DescriptorWhitening w = DescriptorWhitening::estimate(vectors);
  std::vector<tiles::DescriptorRecord> copies;
  copies.reserve(prior.records.size());
  for (const auto* r : prior.records) copies.push_back(whitened(*r, w));
  PriorRecords white = prior;
  for (std::size_t i = 0; i < copies.size(); ++i) white.records[i] = &copies[i];
  return scan(white, nullptr, whitened(query, w), options);
}

struct StoreLocalizer::Impl {
  /// One tile's records of one kind and their index.
  struct KindIndex {
    std::vector<std::size_t> ids;  ///< positions in the tile's records
    std::unique_ptr<DescriptorIndex> index;
  };
  /// The records of one kind in a set of tiles, whitened with their own statistics.
  struct WhitenedTiles {
    DescriptorWhitening whitening;
    /// Per tile, per record of the tile: its whitened copy (other kinds: left empty).
    std::vector<std::vector<tiles::DescriptorRecord>> records;
  };
  static constexpr std::size_t kMaxWhitenedSets = 8;
  const tiles::TileStore& store;
  std::int64_t revision = -1;         ///< of the store when the indexes were built ...
  DescriptorIndexOptions built_with;  ///< ... and how
  std::map<std::pair<tiles::TileKey, std::string>, KindIndex> indexes;
  std::map<std::pair<std::vector<tiles::TileKey>, std::string>, WhitenedTiles> whitened_sets;

  explicit Impl(const tiles::TileStore& s) : store(s) {}

  KindIndex& indexOf(const tiles::TileKey& key, const std::string& kind, std::size_t dim,
                     const DescriptorIndexOptions& options) {
    auto it = indexes.find({key, kind});
    if (it != indexes.end()) return it->second;
    KindIndex k;
    std::vector<const std::vector<float>*> vectors;
    const auto& records = store.descriptorsOfTile(key);
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (records[i].kind != kind || records[i].vector.size() != dim) continue;
      k.ids.push_back(i);
      vectors.push_back(&records[i].vector);
    }
    if (!vectors.empty()) k.index = std::make_unique<DescriptorIndex>(vectors, dim, options);
    return indexes.emplace(std::make_pair(key, kind), std::move(k)).first->second;
  }

  const WhitenedTiles& whitenedOf(const std::vector<tiles::TileKey>& keys, const std::string& kind,
                                  std::size_t dim) {
    const auto id = std::make_pair(keys, kind);
    auto it = whitened_sets.find(id);
    if (it != whitened_sets.end()) return it->second;
    std::vector<const std::vector<float>*> vectors;
    for (const auto& key : keys)
      for (const auto& r : store.descriptorsOfTile(key))
        if (r.kind == kind && r.vector.size() == dim) vectors.push_back(&r.vector);
    WhitenedTiles w{DescriptorWhitening::estimate(vectors), {}};
    for (const auto& key : keys) {
      auto& copies = w.records.emplace_back();
      for (const auto& r : store.descriptorsOfTile(key))
        copies.push_back(r.kind == kind && r.vector.size() == dim ? whitened(r, w.whitening)
                                                                  : tiles::DescriptorRecord{});
    }
    if (whitened_sets.size() >= kMaxWhitenedSets) whitened_sets.clear();  // priors moved on
    return whitened_sets.emplace(id, std::move(w)).first->second;
  }
};

StoreLocalizer::StoreLocalizer(const tiles::TileStore& store)
    : impl_(std::make_unique<Impl>(store)) {}
StoreLocalizer::~StoreLocalizer() = default;
StoreLocalizer::StoreLocalizer(StoreLocalizer&&) noexcept = default;

LocalizeResult StoreLocalizer::locate(const LocalizeQuery& query, const LocalizeOptions& options) {
  checkQuery(query, options);
  const tiles::TileStore& store = impl_->store;
  if (store.revision() != impl_->revision || !(options.index == impl_->built_with)) {
    impl_->indexes.clear();
    impl_->whitened_sets.clear();
    impl_->revision = store.revision();
    impl_->built_with = options.index;
  }
  PriorRecords prior(reach_m(query, options));
  const std::vector<tiles::TileKey> keys = store.tilesNear(query.prior_P, prior.reach_m);
  std::vector<std::vector<long>> in_prior(keys.size());  // per tile record: index in prior or -1
  for (std::size_t t = 0; t < keys.size(); ++t) {
    const auto& records = store.descriptorsOfTile(keys[t]);
    in_prior[t].reserve(records.size());
    for (const auto& r : records) in_prior[t].push_back(prior.offer(r, query));
  }
  if (prior.seen == 0) {
    throw FormatError(
        fmt::format("{}: no descriptor records within {} m of the prior (tiles without "
                    "descriptors, or a prior outside the map)",
                    store.folder().string(), query.radius_m));
  }
  checkRecords(prior, query);
  const std::string& kind = prior.records.front()->kind;
  const std::size_t dim = prior.records.front()->vector.size();
  // Whitened matching scores the same records (same order, so the candidates' indices hold)
  // through their whitened copies.
  std::optional<PriorRecords> white_prior;
  std::optional<LocalizeQuery> white_query;
  if (whitens(prior, options)) {
    const Impl::WhitenedTiles& w = impl_->whitenedOf(keys, kind, dim);
    white_prior = prior;
    for (std::size_t t = 0; t < keys.size(); ++t)
      for (std::size_t i = 0; i < in_prior[t].size(); ++i)
        if (in_prior[t][i] >= 0)
          white_prior->records[static_cast<std::size_t>(in_prior[t][i])] = &w.records[t][i];
    white_query = whitened(query, w.whitening);
  }
  const PriorRecords& scored_prior = white_prior ? *white_prior : prior;
  const LocalizeQuery& matched = white_query ? *white_query : query;
  const bool use_index =
      options.search == DescriptorSearch::kIndex ||
      (options.search == DescriptorSearch::kAuto && prior.records.size() > options.index_above);
  if (!use_index) return scan(scored_prior, nullptr, matched, options);
  Candidates candidates(matchesOneScan(query, options) ? 1 : query.descriptors.size());
  for (std::size_t t = 0; t < keys.size(); ++t) {
    Impl::KindIndex& k = impl_->indexOf(keys[t], kind, dim, options.index);
    if (!k.index) continue;
    const auto accept = [&](std::size_t i) { return in_prior[t][k.ids[i]] >= 0; };
    for (std::size_t q = 0; q < candidates.size(); ++q) {
      for (const auto& [ip, i] : k.index->search(query.descriptors[q], options.candidates, accept))
        candidates[q].push_back(static_cast<std::size_t>(in_prior[t][k.ids[i]]));
    }
  }
  return scan(scored_prior, &candidates, matched, options);
}

LocalizeResult localizeInStore(const tiles::TileStore& store, const LocalizeQuery& query,
                               const LocalizeOptions& options) {
  StoreLocalizer localizer(store);
  return localizer.locate(query, options);
}

}  // namespace gprmap::localize
