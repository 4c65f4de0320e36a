#include "gprmap/pipeline/localization_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "gprmap/core/crs.h"
#include "gprmap/core/error.h"
#include "gprmap/core/random.h"
#include "gprmap/core/temporary_folder.h"
#include "gprmap/core/units.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/localize/scan_describer.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/soil.h"
#include "gprmap/sim/survey.h"
#include "gprmap/sim/waveform.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kDelftLatitude = 52.0116, kDelftLongitude = 4.3571, kDelftHeight = 45.0;

struct SimulatedLine {
  Radargram radargram;
  std::vector<Eigen::Vector3d> positions_P;  ///< per trace, the store's CRS
  double rms = 0.0;                          ///< of all its samples, the scale of query noise
};

json planJson(const LocalizationEvalOptions& o, int lines, const std::vector<double>& y_m,
              const std::vector<double>& x_shift_m, double height_m) {
  json list = json::array();
  const double length = o.trace_spacing_m * (o.traces_per_line - 1);
  for (int l = 0; l < lines; ++l) {
    const double x0 = 0.3 + x_shift_m[static_cast<std::size_t>(l)];
    list.push_back({{"start_m", {x0, y_m[static_cast<std::size_t>(l)]}},
                    {"end_m", {x0 + length + 1e-6, y_m[static_cast<std::size_t>(l)]}}});
  }
  return {{"lines", list},
          {"trace_spacing_m", o.trace_spacing_m},
          {"frequency_mhz", o.frequency_mhz},
          {"offset_m", 0.0},
          {"height_m", height_m},
          {"time_window_ns", 40.0 * 400.0 / o.frequency_mhz},
          {"anchor",
           {{"latitude_deg", kDelftLatitude},
            {"longitude_deg", kDelftLongitude},
            {"height_m", kDelftHeight},
            {"heading_deg", 90.0}}}};
}

std::vector<SimulatedLine> simulateLines(const sim::Scene& scene, const json& plan_json,
                                         const fs::path& folder, const ProjectedCrs& crs,
                                         bool reuse) {
  const sim::SurveyPlan plan = sim::SurveyPlan::fromJson(plan_json, scene, "localization plan");
  // An earlier run's survey is reused only when it was simulated from this very plan.
  if (reuse && fs::exists(folder / "manifest.json") && fs::exists(folder / "plan.json")) {
    json saved;
    std::ifstream(folder / "plan.json") >> saved;
    reuse = saved == plan_json;
  } else {
    reuse = false;
  }
  if (!reuse) {
    sim::SurveySimulationOptions so;
    so.mode = sim::SurveySimulationOptions::Mode::kFast;
    sim::simulateSurvey(scene, plan, plan_json, folder, so);
  }
  std::vector<SimulatedLine> out;
  for (std::size_t l = 0; l < plan.lines.size(); ++l) {
    io::GprFile f = io::readGprFile(folder / fmt::format("line_{:03d}.out", l));
    SimulatedLine line;
    line.radargram = std::move(f.channels.at(0));
    for (float v : line.radargram.data()) line.rms += double(v) * v;
    line.rms = std::sqrt(line.rms / static_cast<double>(line.radargram.data().size()));
    for (const TracePosition& p : line.radargram.positions())
      line.positions_P.push_back(crs.toProjected(plan.toGeodetic(p.midpoint_m())));
    out.push_back(std::move(line));
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(
      std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

}  // namespace

void LocalizationEvalOptions::validate() const {
  if (database < 2 * traces_per_line / 4 || traces_per_line < 8) {
    throw ConfigError(
        fmt::format("eval localize: database of {} locations with {} per line is too small",
                    database, traces_per_line));
  }
  if (queries < 1) throw ConfigError("eval localize: at least one query");
  if (sequence_length < 2 || sequence_length >= traces_per_line) {
    throw ConfigError(
        fmt::format("eval localize: sequence length must be 2..{}", traces_per_line - 1));
  }
  if (!(prior_radius_m > prior_offset_m))
    throw ConfigError("eval localize: the prior radius must exceed the prior offset");
  if (!(noise >= 0.0)) throw ConfigError("eval localize: noise must be >= 0");
  if (!(netvlad_time_search_ns >= 0.0 && netvlad_time_search_ns <= 1.0))
    throw ConfigError("eval localize: NetVLAD's time search must be 0..1 ns");
  sim::soilPreset(soil);  // throws ConfigError naming the presets
}

namespace {

json pairedJson(const std::map<std::string, PairedComparison>& paired) {
  json out = json::object();
  for (const auto& [name, c] : paired) {
    out[name] = {
        {"first_only", c.first_only}, {"second_only", c.second_only}, {"p_value", c.p_value}};
  }
  return out;
}

}  // namespace

void DoubtCounts::add(AnswerKind kind, const localize::LocalizeResult& r) {
  Answers& a = kind == AnswerKind::kRight ? right : kind == AnswerKind::kNear ? near : far;
  a.count += 1;
  a.flagged += r.doubtful();
  for (std::size_t i = 0; i < kMarginThresholds.size(); ++i)
    if (r.runner_up_score && r.score - *r.runner_up_score < kMarginThresholds[i])
      a.margin_below[i] += 1;
  for (std::size_t i = 0; i < kScoreThresholds.size(); ++i)
    if (r.score < kScoreThresholds[i]) a.score_below[i] += 1;
}

DoubtCounts& DoubtCounts::operator+=(const DoubtCounts& o) {
  for (auto [a, b] : {std::pair{&right, &o.right}, {&near, &o.near}, {&far, &o.far}}) {
    a->count += b->count;
    a->flagged += b->flagged;
    for (std::size_t i = 0; i < a->margin_below.size(); ++i)
      a->margin_below[i] += b->margin_below[i];
    for (std::size_t i = 0; i < a->score_below.size(); ++i) a->score_below[i] += b->score_below[i];
  }
  return *this;
}

json DoubtCounts::toJson() const {
  const auto answers = [](const Answers& a) {
    return json{{"count", a.count},
                {"flagged", a.flagged},
                {"margin_below", a.margin_below},
                {"score_below", a.score_below}};
  };
  return {{"margin_thresholds", kMarginThresholds},
          {"score_thresholds", kScoreThresholds},
          {"right", answers(right)},
          {"near", answers(near)},
          {"far", answers(far)}};
}

json LocalizationEvalReport::toJson() const {
  json m = json::object();
  for (const auto& [name, s] : methods) {
    m[name] = {{"recall_at_1", s.recall_at_1},
               {"recall_at_5", s.recall_at_5},
               {"median_error_cm", s.median_error_cm},
               {"p95_error_cm", s.p95_error_cm},
               {"query_ms", s.query_ms},
               {"doubts", s.doubts.toJson()}};
  }
  return {{"soil", soil},     {"seed", seed}, {"database", database},        {"queries", queries},
          {"search", search}, {"methods", m}, {"paired", pairedJson(paired)}};
}

PooledLocalizationReport poolLocalizationReports(std::vector<LocalizationEvalReport> scenes) {
  if (scenes.empty()) throw ConfigError("eval localize: no scenes to pool");
  const LocalizationEvalReport& first = scenes.front();
  for (const auto& r : scenes) {
    if (r.soil != first.soil || r.queries != first.queries ||
        r.methods.size() != first.methods.size())
      throw ConfigError(fmt::format(
          "eval localize: scenes of other soils, query counts or methods cannot be pooled (seed "
          "{}: {}, {} queries; seed {}: {}, {} queries)",
          first.seed, first.soil, first.queries, r.seed, r.soil, r.queries));
  }
  PooledLocalizationReport pooled;
  pooled.soil = first.soil;
  const double n = static_cast<double>(scenes.size());
  for (const auto& [name, unused] : first.methods) {
    PooledLocalizationScore p;
    p.worst_recall_at_1 = 2.0;
    for (const auto& r : scenes) {
      const auto it = r.methods.find(name);
      if (it == r.methods.end())
        throw ConfigError(fmt::format("eval localize: seed {} has no method {}", r.seed, name));
      const LocalizationScore& s = it->second;
      p.recall_at_1 += s.recall_at_1 / n;
      p.recall_at_5 += s.recall_at_5 / n;
      p.query_ms += s.query_ms / n;
      p.worst_median_error_cm = std::max(p.worst_median_error_cm, s.median_error_cm);
      p.doubts += s.doubts;
      if (s.recall_at_1 < p.worst_recall_at_1) {
        p.worst_recall_at_1 = s.recall_at_1;
        p.worst_seed = r.seed;
      }
    }
    pooled.methods[name] = p;
  }
  for (const auto& [name, unused] : first.paired) {
    int a = 0, b = 0;
    for (const auto& r : scenes) {
      const auto it = r.paired.find(name);
      if (it == r.paired.end())
        throw ConfigError(fmt::format("eval localize: seed {} has no pair {}", r.seed, name));
      a += it->second.first_only;
      b += it->second.second_only;
    }
    pooled.paired[name] = mcNemar(a, b);
  }
  pooled.scenes = std::move(scenes);
  return pooled;
}

json PooledLocalizationReport::toJson() const {
  json m = json::object();
  for (const auto& [name, s] : methods) {
    m[name] = {{"recall_at_1", s.recall_at_1},
               {"recall_at_5", s.recall_at_5},
               {"worst_recall_at_1", s.worst_recall_at_1},
               {"worst_seed", s.worst_seed},
               {"worst_median_error_cm", s.worst_median_error_cm},
               {"query_ms", s.query_ms},
               {"doubts", s.doubts.toJson()}};
  }
  json seeds = json::array(), per_scene = json::array();
  for (const auto& r : scenes) {
    seeds.push_back(r.seed);
    per_scene.push_back(r.toJson());
  }
  return {{"soil", soil},
          {"seeds", seeds},
          {"methods", m},
          {"paired", pairedJson(paired)},
          {"scenes", per_scene}};
}

PairedComparison mcNemar(int first_only, int second_only) {
  PairedComparison c{first_only, second_only, 1.0};
  const int n = first_only + second_only, k = std::min(first_only, second_only);
  if (n == 0) return c;
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in logarithms (n can be thousands).
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  c.p_value = std::min(1.0, 2.0 * tail);
  return c;
}

namespace {

/// The database and query passes over one random scene (see the file comment).
struct Passes {
  std::vector<SimulatedLine> database, queries;
  double time_zero_s = 0.0;
  ProjectedCrs crs{31, true};
};

Passes simulatePasses(const LocalizationEvalOptions& o, const fs::path& work, Rng& rng,
                      bool reuse = false) {
  fs::create_directories(work);
  const int lines = (o.database + o.traces_per_line - 1) / o.traces_per_line;
  const double length = o.trace_spacing_m * (o.traces_per_line - 1);
  sim::RandomSceneOptions so;
  so.seed = o.seed;
  so.soil = o.soil;
  so.min_objects = 2;
  so.max_objects = 5;
  so.extent_m = {length + 0.6, o.line_spacing_m * lines + 0.4, 1.5};
  const sim::Scene scene = sim::randomScene(so);
  Passes p;
  p.crs = ProjectedCrs::utmFor({kDelftLatitude, kDelftLongitude, 0});
  const auto n = static_cast<std::size_t>(lines);
  std::vector<double> y(n, 0.0);
  std::vector<double> no_shift(n, 0.0);
  std::vector<double> y_query(n, 0.0);
  std::vector<double> x_query(n, 0.0);
  for (std::size_t l = 0; l < y.size(); ++l) {
    y[l] = 0.2 + o.line_spacing_m * (static_cast<double>(l) + 0.5);
    y_query[l] = y[l] + rng.uniform(-o.max_lateral_offset_m, o.max_lateral_offset_m);
    x_query[l] = rng.uniform(-o.max_along_offset, o.max_along_offset) * o.trace_spacing_m;
  }
  const double height = 0.02;
  p.database = simulateLines(scene, planJson(o, lines, y, no_shift, height), work / "database",
                             p.crs, reuse);
  p.queries =
      simulateLines(scene,
                    planJson(o, lines, y_query, x_query,
                             height + rng.uniform(-o.max_height_change_m, o.max_height_change_m)),
                    work / "queries", p.crs, reuse);
  p.time_zero_s =
      sim::Waveform{"p", sim::WaveformType::kRicker, 1.0, units::mhzToHz(o.frequency_mhz)}
          .onset_s();
  return p;
}

/// A copy of traces [first, first + count) of a line with independent noise (RMS `noise` times
/// the line's).
Radargram noisyWindow(const SimulatedLine& line, int first, int count, double noise, Rng& rng) {
  Radargram window =
      line.radargram.tracesCopy(static_cast<std::size_t>(first), static_cast<std::size_t>(count));
  for (float& v : window.data()) v += static_cast<float>(noise * line.rms * rng.normal());
  return window;
}

}  // namespace

LocalizationEvalReport evaluateLocalization(const LocalizationEvalOptions& o) {
  o.validate();
  if (o.reuse_simulations && o.work.empty())
    throw ConfigError("eval localize: --reuse-simulations needs --work (the earlier run's folder)");
  const WorkFolder work_folder(o.work, fmt::format("gprmap_eval_localize_{}_{}_", o.soil, o.seed));
  const fs::path& work = work_folder.path();
  fs::remove_all(work / "store");
  Rng rng(o.seed);
  const Passes passes = simulatePasses(o, work, rng, o.reuse_simulations);
  const int lines = static_cast<int>(passes.database.size());
  const localize::ScanDescriber correlation(localize::DescriptorFamily::kCorrelation);
  std::optional<localize::ScanDescriber> netvlad;
  const auto uses = [&](const char* method) {
    return std::find(o.methods.begin(), o.methods.end(), method) != o.methods.end();
  };
  if (uses("netvlad") || uses("netvlad_sequence")) {
    netvlad.emplace(localize::DescriptorFamily::kNetVlad, o.netvlad_weights);
  }

  // The database: every trace's descriptors in the store, as `gprmap run` puts them (NetVLAD's
  // as a second survey of another kind over the same places).
  tiles::StoreOptions store_options;
  store_options.crs = passes.crs;
  tiles::TileStore store = tiles::TileStore::create(work / "store", store_options);
  // One database described two ways: two sources, as one source under two ids is refused.
  store.ingest("database", "eval localize: correlation", {});
  if (netvlad) store.ingest("database-netvlad", "eval localize: netvlad", {});
  std::vector<tiles::DescriptorRecord> records, netvlad_records;
  std::string kind, netvlad_kind;
  int kept = 0;
  for (int l = 0; l < lines && kept < o.database; ++l) {
    const auto& line = passes.database[static_cast<std::size_t>(l)];
    const auto described =
        correlation.describe(line.radargram, passes.time_zero_s, "database line");
    kind = described.kind;
    localize::AscanDescriptors learned;
    if (netvlad) {
      learned = netvlad->describe(line.radargram, passes.time_zero_s, "database line");
      netvlad_kind = learned.kind;
    }
    for (std::size_t t = 0; t < described.vectors.size() && kept < o.database; ++t, ++kept) {
      tiles::DescriptorRecord r;
      r.position_P = line.positions_P[t];
      r.survey = "database";
      r.line = l;
      r.trace = static_cast<std::int32_t>(t);
      r.vector = described.vectors[t];
      records.push_back(r);
      if (netvlad) {
        r.survey = "database-netvlad";
        r.vector = learned.vectors[t];
        netvlad_records.push_back(std::move(r));
      }
    }
  }
  store.putDescriptors("database", records, kind);
  if (netvlad) store.putDescriptors("database-netvlad", netvlad_records, netvlad_kind);

  LocalizationEvalReport report;
  report.soil = o.soil;
  report.seed = o.seed;
  report.database = static_cast<int>(records.size());
  report.queries = o.queries;
  report.search = localize::descriptorSearchName(o.search);
  struct Query {
    localize::LocalizeQuery q, learned;
    Eigen::Vector3d truth_P;
  };
  std::vector<Query> queries;
  for (int k = 0; k < o.queries; ++k) {
    const auto l = static_cast<std::size_t>(rng.integer(0, lines - 1));
    const auto& line = passes.queries[l];
    const int usable = std::min<int>(static_cast<int>(line.radargram.traces()),
                                     kept - static_cast<int>(l) * o.traces_per_line);
    const int first = rng.integer(0, std::max(0, usable - o.sequence_length));
    const Radargram window = noisyWindow(line, first, o.sequence_length, o.noise, rng);
    Query q;
    q.q = correlation.query(window, 0, window.traces(), passes.time_zero_s, 0.0, "query");
    q.q.spacing_m = o.trace_spacing_m;
    q.truth_P = line.positions_P[static_cast<std::size_t>(first)];
    const double angle = rng.uniform(0.0, 2.0 * units::kPi);
    const double r = o.prior_offset_m * std::sqrt(rng.uniform());
    q.q.prior_P = q.truth_P + Eigen::Vector3d(r * std::cos(angle), r * std::sin(angle), 0.0);
    q.q.radius_m = o.prior_radius_m;
    if (netvlad) {
      // The time search is for single A-scans; sequences do without (models/netvlad.md).
      const double time_search_ns = uses("netvlad") ? o.netvlad_time_search_ns : 0.0;
      q.learned =
          netvlad->query(window, 0, window.traces(), passes.time_zero_s, time_search_ns, "query");
      q.learned.spacing_m = q.q.spacing_m;
      q.learned.prior_P = q.q.prior_P;
      q.learned.radius_m = q.q.radius_m;
    }
    queries.push_back(std::move(q));
  }
  const auto nearest = [&](const Eigen::Vector3d& p) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < records.size(); ++i)
      if ((records[i].position_P - p).squaredNorm() < (records[best].position_P - p).squaredNorm())
        best = i;
    return best;
  };
  const auto same = [](const tiles::DescriptorRecord& a, const tiles::DescriptorRecord& b) {
    return a.line == b.line && a.trace == b.trace;
  };
  std::map<std::string, std::vector<bool>> right_at_1;  ///< per method, per query
  for (const std::string& method : o.methods) {
    localize::LocalizeOptions lo;
    const bool learned = method == "netvlad" || method == "netvlad_sequence";
    lo.method = method == "sequence" || method == "netvlad_sequence"
                    ? localize::LocalizeMethod::kSequence
                    : localize::LocalizeMethod::kCorrelation;
    lo.search = o.search;
    lo.index = o.index;
    lo.whiten = o.whiten;
    localize::StoreLocalizer localizer(store);
    std::vector<bool>& right = right_at_1[method];
    int hits1 = 0, hits5 = 0;
    std::vector<double> errors_cm;
    DoubtCounts doubts;
    double seconds = 0.0;
    for (const Query& q : queries) {
      localize::LocalizeQuery query = learned ? q.learned : q.q;
      if (lo.method == localize::LocalizeMethod::kCorrelation) {
        query.descriptors.resize(1);
        for (auto& alternative : query.alternatives) alternative.resize(1);
      } else {
        query.alternatives.clear();  // a sequence is distinctive enough (models/netvlad.md)
      }
      const auto start = std::chrono::steady_clock::now();
      const localize::LocalizeResult r = localizer.locate(query, lo);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const tiles::DescriptorRecord& truth = records[nearest(q.truth_P)];
      right.push_back(same(records[nearest(r.position_P)], truth));
      hits1 += right.back();
      const double error_m = (r.position_P - q.truth_P).head<2>().norm();
      doubts.add(right.back()              ? AnswerKind::kRight
                 : error_m < lo.distinct_m ? AnswerKind::kNear
                                           : AnswerKind::kFar,
                 r);
      hits5 +=
          std::any_of(r.top.begin(), r.top.end(), [&](const auto& t) { return same(t, truth); });
      errors_cm.push_back(100.0 * error_m);
    }
    LocalizationScore s;
    s.recall_at_1 = double(hits1) / queries.size();
    s.recall_at_5 = double(hits5) / queries.size();
    s.median_error_cm = quantile(errors_cm, 0.5);
    s.p95_error_cm = quantile(errors_cm, 0.95);
    s.query_ms = 1000.0 * seconds / queries.size();
    s.doubts = doubts;
    report.methods[method] = s;
  }
  for (std::size_t a = 0; a < o.methods.size(); ++a)
    for (std::size_t b = a + 1; b < o.methods.size(); ++b) {
      const std::vector<bool>&ra = right_at_1[o.methods[a]], &rb = right_at_1[o.methods[b]];
      int a_only = 0, b_only = 0;
      for (std::size_t q = 0; q < ra.size(); ++q)
        a_only += ra[q] && !rb[q], b_only += rb[q] && !ra[q];
      report.paired[o.methods[a] + "_vs_" + o.methods[b]] = mcNemar(a_only, b_only);
    }
  return report;
}

localize::NetVladTrainingSet netVladTrainingSet(const NetVladDataOptions& d) {
  if (d.soils.empty() || d.scenes_per_soil < 1)
    throw ConfigError("train netvlad: no soils or scenes");
  localize::NetVladTrainingSet set;
  int scene_index = 0;
  for (const std::string& soil : d.soils) {
    for (int k = 0; k < d.scenes_per_soil; ++k, ++scene_index) {
      LocalizationEvalOptions o;
      o.soil = soil;
      o.seed = d.seed + 1000 * static_cast<std::uint64_t>(scene_index);
      o.database = d.traces_per_scene;
      o.validate();
      Rng rng(o.seed);
      const fs::path work = d.work / fmt::format("{}_{}", soil, k);
      const Passes p = simulatePasses(o, work, rng, d.reuse_simulations);
      set.time_zero_s = p.time_zero_s;
      // Scenes apart: a kilometre between them, so no two scenes' places are near.
      const Eigen::Vector3d apart(1000.0 * scene_index, 0.0, 0.0);
      for (std::size_t l = 0; l < p.database.size(); ++l) {
        const auto anchors =
            localize::backProjectionImages(p.database[l].radargram, p.time_zero_s, "training line");
        const Radargram& second = p.queries[l].radargram;
        const std::size_t n = std::min(anchors.images.size(), second.traces());
        for (std::size_t t = 0; t < n; ++t) {
          set.anchors.push_back(anchors.images[t]);
          set.positives.push_back(second.tracesCopy(t, 1));
          set.positive_noise.push_back(o.noise * p.queries[l].rms);
          set.positions.push_back(p.database[l].positions_P[t] + apart);
        }
      }
    }
  }
  return set;
}

}  // namespace gprmap::pipeline
