// gprmap localize --store STORE --scan FILE --prior LAT,LON --radius-m R [--trace N] [--traces K]
//                 [--spacing-m D] [--method sequence|single]
//                 [--descriptors auto|netvlad|correlation] [--netvlad-weights W]
//                 [--time-search-ns S] [--no-whiten] [--time-zero-ns T] [--json]
// gprmap eval localize [--soil NAME] [--db 2000] [--queries 200] [--seed S | --seeds S1,S2,...]
//                      [--method ...] [--json]

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/temporary_folder.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/localize/localizer.h"
#include "gprmap/localize/netvlad.h"
#include "gprmap/localize/scan_describer.h"
#include "gprmap/pipeline/localization_eval.h"
#include "gprmap/pipeline/survey_folder.h"
#include "gprmap/sim/soil.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::cli {
namespace {

struct LocalizeArgs {
  std::string store, scan, prior, method = "sequence", search = "auto", descriptors = "auto";
  std::string netvlad_weights;
  double radius_m = 2.0, time_search_ns = localize::kDefaultNetVladTimeSearch_ns;
  std::size_t trace = 0, traces = 1;
  std::optional<double> spacing_m, time_zero_ns;
  bool json = false, whiten = true;
};

/// The scan's time zero found as `gprmap run` finds a survey's: given (--time-zero-ns), else the
/// file's own (a fast-mode simulation states it), else the simulated survey folder's the scan
/// lies in (the pulse's onset, survey_folder.h), else from the direct wave.
struct TimeZero {
  double s = 0.0;
  const char* source = "";
};

TimeZero queryTimeZero(const LocalizeArgs& a, const Radargram& rg) {
  if (a.time_zero_ns) return {units::nsToS(*a.time_zero_ns), "given"};
  if (rg.antenna().pulse_departure_s) return {*rg.antenna().pulse_departure_s, "file"};
  const std::filesystem::path folder = std::filesystem::path(a.scan).parent_path();
  // A field folder may hold another tool's manifest: only a survey folder's is taken.
  if (std::filesystem::exists(folder / "manifest.json")) {
    try {
      const pipeline::SurveyInput survey = pipeline::readSurveyFolder(folder);
      if (survey.time_zero_ns) return {units::nsToS(*survey.time_zero_ns), "survey folder"};
    } catch (const Error& e) {
      log::debug("{}: no survey folder, time zero from the direct wave ({})", folder.string(),
                 e.what());
    }
  }
  return {detect::directWaveTimeZero_s(rg, rg.antenna().separation_m.value_or(0.0)), "direct wave"};
}

/// The latitude and longitude of a whole "LAT,LON" (degrees); nullopt for anything else.
std::optional<std::pair<double, double>> parseLatLon(const std::string& text) {
  double lat = 0, lon = 0;
  int used = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%n", &lat, &lon, &used) != 2 ||
      used != static_cast<int>(text.size()))
    return std::nullopt;
  return std::pair{lat, lon};
}

/// How far the runner-up lies from the answer (horizontally).
double runnerUpDistance_m(const localize::LocalizeResult& r) {
  return (r.runner_up_P - r.position_P).head<2>().norm();
}

/// The best match at least `LocalizeOptions::distinct_m` from the answer, or null.
nlohmann::json runnerUpJson(const localize::LocalizeResult& r) {
  if (!r.runner_up_score) return nullptr;
  return {{"x_m", r.runner_up_P.x()},
          {"y_m", r.runner_up_P.y()},
          {"distance_m", runnerUpDistance_m(r)},
          {"score", *r.runner_up_score},
          {"margin", r.score - *r.runner_up_score}};
}

/// Why the localizer flagged `r` (LocalizeResult::doubtful): each signal that fired.
std::string whyDoubtful(const localize::LocalizeResult& r) {
  std::vector<std::string> why;
  if (r.low_score)
    why.push_back(
        fmt::format("its score {:.3f} is below {:.2f}: the scan matches no place of "
                    "the map well",
                    r.score, r.doubt_thresholds.score));
  if (r.small_margin)
    why.push_back(fmt::format(
        "a place {:.2f} m away scores {:.3f}, within {:.3f} of the answer's {:.3f} (below {:.3f})",
        runnerUpDistance_m(r), *r.runner_up_score, r.score - *r.runner_up_score, r.score,
        r.doubt_thresholds.margin));
  return fmt::format("{}", fmt::join(why, "; "));
}

void runLocalize(const LocalizeArgs& a) {
  const auto [lat, lon] = *parseLatLon(a.prior);  // checked by the option's validator
  if (a.method != "sequence" && a.traces > 1)
    throw CLI::ValidationError("--traces", fmt::format("--method {} matches one A-scan: give "
                                                       "--method sequence for {} traces",
                                                       a.method, a.traces));
  const tiles::TileStore store = tiles::TileStore::open(a.store);
  Eigen::Vector3d prior_P;
  inStoreCrs("--prior", a.prior, a.store, [&] {
    prior_P = store.options().crs.toProjected({lat, lon, 0.0});
  });
  // auto: the family of the records near the prior (a store may hold both, in other places).
  const localize::DescriptorFamily family = localize::queryFamilyFor(
      store, a.descriptors == "auto"
                 ? localize::familyNear(store, prior_P, a.radius_m)
                 : std::optional(localize::descriptorFamilyFromName(a.descriptors)));
  io::GprFile file = io::readGprFile(a.scan);
  const Radargram rg = takeChannel(file, 0, a.scan);
  if (a.trace >= rg.traces() ||
      a.traces > rg.traces() - a.trace) {  // no overflow of trace + traces
    throw ConfigError(fmt::format("{}: --trace {} --traces {} asks for traces beyond the file's {}",
                                  a.scan, a.trace, a.traces, rg.traces()));
  }
  const TimeZero time_zero = queryTimeZero(a, rg);
  const double time_zero_s = time_zero.s;
  localize::LocalizeOptions o;
  o.method = a.method == "sequence" && a.traces >= 2 ? localize::LocalizeMethod::kSequence
                                                     : localize::LocalizeMethod::kCorrelation;
  o.search = localize::descriptorSearchFromName(a.search);
  o.whiten = a.whiten;
  const bool sequence = o.method == localize::LocalizeMethod::kSequence;
  // The file's spacing: its header's, else its traces' positions' (gprMax files, simulated lines).
  const double spacing_m =
      a.spacing_m.value_or(rg.traceSpacing_m().value_or(file.info.trace_spacing_m.value_or(0.0)));
  if (sequence && !(spacing_m > 0.0))
    throw ConfigError(fmt::format(
        "{}: the file states no trace spacing; give --spacing-m for a sequence of {} traces",
        a.scan, a.traces));
  if (!a.netvlad_weights.empty() && family != localize::DescriptorFamily::kNetVlad)
    log::warn("--netvlad-weights ignored: the scan is described by the correlation's descriptors");
  const localize::ScanDescriber describer(family, a.netvlad_weights);
  localize::LocalizeQuery q = localize::queryInStoreKind(
      describer, store, prior_P, a.radius_m, rg, a.trace, sequence ? a.traces : 1, time_zero_s,
      sequence ? 0.0 : a.time_search_ns, a.scan);
  q.spacing_m = spacing_m;
  q.prior_P = prior_P;
  q.radius_m = a.radius_m;
  const localize::LocalizeResult r = localize::localizeInStore(store, q, o);
  const Geodetic g = store.options().crs.toGeodetic(r.position_P);
  if (r.doubtful()) log::warn("{}: the position is doubtful: {}", a.scan, whyDoubtful(r));
  if (a.json) {
    // The best distinct matches, best first: far apart, the answer is ambiguous.
    nlohmann::json alternatives = nlohmann::json::array();
    for (std::size_t k = 0; k < r.top.size(); ++k) {
      const tiles::DescriptorRecord& t = r.top[k];
      alternatives.push_back({{"survey", t.survey},
                              {"line", t.line},
                              {"trace", t.trace},
                              {"x_m", t.position_P.x()},
                              {"y_m", t.position_P.y()},
                              {"score", r.top_scores.at(k)}});
    }
    fmt::print(
        "{}\n",
        nlohmann::json{
            {"latitude_deg", g.latitude_deg},
            {"longitude_deg", g.longitude_deg},
            {"x_m", r.position_P.x()},
            {"y_m", r.position_P.y()},
            {"crs", store.options().crs.name()},
            {"score", r.score},
            {"method", sequence ? "sequence" : "single"},
            {"descriptors", localize::descriptorFamilyName(family)},
            {"time_zero_ns", units::sToNs(time_zero_s)},
            {"time_zero_from", time_zero.source},
            {"searched", r.searched},
            {"indexed", r.indexed},
            {"record",
             {{"survey", r.record.survey}, {"line", r.record.line}, {"trace", r.record.trace}}},
            {"alternatives", alternatives},
            {"runner_up", runnerUpJson(r)},
            {"doubtful", r.doubtful()},
            {"doubt",
             {{"low_score", r.low_score},
              {"small_margin", r.small_margin},
              {"score_below", r.doubt_thresholds.score},
              {"margin_below", r.doubt_thresholds.margin}}}}
            .dump(2));
    return;
  }
  fmt::print(
      "{:.8f}, {:.8f} ({} {:.3f} {:.3f}), score {:.3f} by {} {} over {} record(s); nearest "
      "record: survey {} line {} trace {}\n",
      g.latitude_deg, g.longitude_deg, store.options().crs.name(), r.position_P.x(),
      r.position_P.y(), r.score, localize::descriptorFamilyName(family),
      sequence ? "sequence" : "single A-scan", r.searched, r.record.survey, r.record.line,
      r.record.trace);
}

struct EvalLocalizeArgs {
  pipeline::LocalizationEvalOptions options;
  std::string method = "all", work, weights, search = "auto";
  std::optional<std::string> seeds;  ///< --seeds given (even empty: refused, not the default)
  bool json = false;
};

/// `n` of `of` as a percentage, or "-" when there are none.
std::string percentOf(int n, int of) {
  return of > 0 ? fmt::format("{:.1f}", 100.0 * n / of) : "-";
}

void printScores(const std::map<std::string, pipeline::LocalizationScore>& methods) {
  fmt::print("{:<16} {:>8} {:>8} {:>10} {:>10} {:>9} {:>15} {:>13}\n", "method", "R@1", "R@5",
             "median cm", "p95 cm", "query ms", "right doubted %", "far doubted %");
  for (const auto& [name, s] : methods) {
    fmt::print("{:<16} {:8.3f} {:8.3f} {:10.2f} {:10.2f} {:9.2f} {:>15} {:>13}\n", name,
               s.recall_at_1, s.recall_at_5, s.median_error_cm, s.p95_error_cm, s.query_ms,
               percentOf(s.doubts.right.flagged, s.doubts.right.count),
               percentOf(s.doubts.far.flagged, s.doubts.far.count));
  }
}

void printPairs(const std::map<std::string, pipeline::PairedComparison>& paired) {
  for (const auto& [name, c] : paired) {
    const auto sep = name.find("_vs_");
    fmt::print("{}: {} queries right only by {}, {} only by {} (McNemar p = {:.3g})\n", name,
               c.first_only, name.substr(0, sep), c.second_only, name.substr(sep + 4), c.p_value);
  }
}

/// The seeds of --seeds (comma-separated decimal integers below 2^64), or none when the text is
/// not such a list.
std::optional<std::vector<std::uint64_t>> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const std::string& item : splitCommas(text)) {
    const std::optional<std::uint64_t> seed = parseSeed(item);
    if (!seed) return std::nullopt;
    seeds.push_back(*seed);
  }
  return seeds;
}

void runEvalLocalize(EvalLocalizeArgs& a) {
  if (a.method != "all") a.options.methods = {a.method};
  a.options.netvlad_weights = a.weights;
  a.options.search = localize::descriptorSearchFromName(a.search);
  if (!a.seeds) {
    a.options.work = a.work;
    const pipeline::LocalizationEvalReport r = pipeline::evaluateLocalization(a.options);
    if (a.json) {
      fmt::print("{}\n", r.toJson().dump(2));
      return;
    }
    fmt::print("{} (seed {}): {} database locations, {} queries, {} search\n", r.soil, r.seed,
               r.database, r.queries, r.search);
    printScores(r.methods);
    printPairs(r.paired);
    return;
  }
  // Several scenes of the soil, one per seed, pooled.
  std::vector<pipeline::LocalizationEvalReport> scenes;
  const std::vector<std::uint64_t> seeds = parseSeeds(*a.seeds).value();  // checked by CLI11
  for (const std::uint64_t seed : seeds) {
    pipeline::LocalizationEvalOptions o = a.options;
    o.seed = seed;
    if (!a.work.empty()) o.work = std::filesystem::path(a.work) / fmt::format("seed_{}", seed);
    scenes.push_back(pipeline::evaluateLocalization(o));
    if (!a.json) {
      fmt::print("{} (seed {}): {} database locations, {} queries, {} search\n", o.soil, seed,
                 scenes.back().database, scenes.back().queries, scenes.back().search);
      printScores(scenes.back().methods);
    }
  }
  const pipeline::PooledLocalizationReport pooled =
      pipeline::poolLocalizationReports(std::move(scenes));
  if (a.json) {
    fmt::print("{}\n", pooled.toJson().dump(2));
    return;
  }
  fmt::print("{} pooled over {} scenes:\n", pooled.soil, pooled.scenes.size());
  fmt::print("{:<16} {:>8} {:>8} {:>16} {:>16} {:>9} {:>15} {:>13}\n", "method", "R@1", "R@5",
             "worst R@1", "worst median cm", "query ms", "right doubted %", "far doubted %");
  for (const auto& [name, s] : pooled.methods) {
    fmt::print("{:<16} {:8.3f} {:8.3f} {:>16} {:16.2f} {:9.2f} {:>15} {:>13}\n", name,
               s.recall_at_1, s.recall_at_5,
               fmt::format("{:.3f} (seed {})", s.worst_recall_at_1, s.worst_seed),
               s.worst_median_error_cm, s.query_ms,
               percentOf(s.doubts.right.flagged, s.doubts.right.count),
               percentOf(s.doubts.far.flagged, s.doubts.far.count));
  }
  printPairs(pooled.paired);
}

struct TrainNetVladArgs {
  pipeline::NetVladDataOptions data;
  localize::NetVladTrainingOptions training;
  std::string soils = "all", work, output;
};

void runTrainNetVlad(TrainNetVladArgs& a) {
  a.data.soils.clear();
  if (a.soils == "all") {
    for (const auto& p : sim::soilPresets()) a.data.soils.push_back(p.name);
  } else {
    a.data.soils = splitCommas(a.soils);
  }
  for (const auto& soil : a.data.soils) sim::soilPreset(soil);
  if (a.data.reuse_simulations && a.work.empty())
    throw ConfigError("train netvlad: --reuse-simulations needs --work (the earlier run's folder)");
  const WorkFolder work(a.work, "gprmap_train_netvlad_");
  a.data.work = work.path();
  a.training.output = a.output;
  a.training.validate();
  requireOutputFolder(a.output);
  const localize::NetVladTrainingSet set = pipeline::netVladTrainingSet(a.data);
  fmt::print("train netvlad: {} triplet anchors from {} soil(s) x {} scene(s)\n",
             set.anchors.size(), a.data.soils.size(), a.data.scenes_per_soil);
  const localize::NetVladTrainingReport r = localize::trainNetVlad(set, a.training);
  fmt::print("trained {} steps in {:.0f} s: loss {:.4f} -> {:.4f}; wrote {}\n", r.steps, r.seconds,
             r.first_loss, r.last_loss, a.output);
}

}  // namespace

void registerTrainNetVlad(CLI::App* train) {
  auto a = std::make_shared<TrainNetVladArgs>();
  CLI::App* cmd =
      train->add_subcommand("netvlad", "Train the NetVLAD A-scan descriptor on simulated surveys");
  cmd->add_option("-o,--output", a->output, "weights file (.pt)")->required();
  cmd->add_option("--soils", a->soils, "comma-separated soil presets, or all")
      ->capture_default_str();
  cmd->add_option("--scenes", a->data.scenes_per_soil, "random scenes per soil")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--traces", a->data.traces_per_scene, "database traces per scene")
      ->check(CLI::Range(100, 100000))
      ->capture_default_str();
  cmd->add_option("--data-seed", a->data.seed,
                  "seed of the training scenes (keep apart from eval seeds)")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--steps", a->training.steps, "optimizer steps")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--batch", a->training.batch, "triplets per step")
      ->check(CLI::Range(4, 4096))
      ->capture_default_str();
  cmd->add_option("--lr", a->training.learning_rate, "Adam learning rate")
      ->check(numberIn(1e-7, 1.0))
      ->capture_default_str();
  cmd->add_option("--margin", a->training.margin, "triplet margin (cosine similarity)")
      ->check(kPositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", a->training.seed, "seed of the initialization and batches")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--threads", a->training.threads, "libtorch threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--work", a->work, "folder for the simulated surveys (default: temporary)")
      ->check(kWorkFolder);
  cmd->add_flag("--reuse-simulations", a->data.reuse_simulations,
                "read the passes an earlier run simulated into --work instead of simulating again");
  cmd->add_option("--negative-exclusion-m", a->training.negative_exclusion_m,
                  "places closer than this are no negatives")
      ->check(kPositiveNumber)
      ->capture_default_str();
  cmd->add_option("--run-length", a->training.run_length,
                  "consecutive traces of one line per run of a batch (1: random triplets)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--time-shift-ns", a->training.max_time_shift_ns,
                  "image every positive with its time zero moved by up to this much either way")
      ->check(numberIn(0.0, 1.5))
      ->capture_default_str();
  cmd->callback([a] { runTrainNetVlad(*a); });
}

void registerLocalize(CLI::App& app) {
  auto a = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize", "Find where a scan was taken, against a tile store's descriptors");
  cmd->add_option("--store", a->store, "tile store with descriptor records")->required();
  cmd->add_option("--scan", a->scan, "GPR file holding the query trace(s)")->required();
  cmd->add_option("--prior", a->prior, "prior position LAT,LON (degrees)")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const auto lat_lon = parseLatLon(text);
            if (!lat_lon) return "must be LAT,LON in degrees, got '" + text + "'";
            if (!(std::abs(lat_lon->first) <= 90.0 && std::abs(lat_lon->second) <= 180.0))
              return "latitude within +-90 and longitude within +-180 degrees, got '" + text + "'";
            return {};
          },
          "LAT,LON"));
  cmd->add_option(
         "--radius-m", a->radius_m,
         "prior uncertainty of the first query trace (the one placed): search this far around it")
      ->check(kPositiveNumber)
      ->capture_default_str();
  cmd->add_option("--trace", a->trace, "first query trace of the file (from 0)")
      ->check(kNonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--traces", a->traces, "query traces (a sequence when more than one)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--spacing-m", a->spacing_m,
                  "distance between the query traces (default: the file's)")
      ->check(kTraceSpacing);
  cmd->add_option("--method", a->method,
                  "sequence (the traces matched jointly along the track) or single (the first "
                  "trace alone; correlation is the same)")
      ->check(CLI::IsMember({"sequence", "single", "correlation"}))
      ->capture_default_str();
  cmd->add_option("--descriptors", a->descriptors,
                  "how the scan is described: netvlad, correlation, or auto (NetVLAD where the "
                  "records within the prior include NetVLAD's, else the correlation's where they "
                  "are; with none there, as the store holds)")
      ->check(CLI::IsMember({"auto", "netvlad", "correlation"}))
      ->capture_default_str();
  cmd->add_option("--netvlad-weights", a->netvlad_weights,
                  "NetVLAD weights, those the store's descriptors were made with (default: "
                  "models/netvlad.pt)");
  cmd->add_option("--time-search-ns", a->time_search_ns,
                  "a single NetVLAD A-scan also described with the time zero this much earlier "
                  "and later, the best match kept (0: not)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--no-whiten{false}", a->whiten,
                "match NetVLAD's descriptors as they are, not whitened with the map's statistics");
  cmd->add_option(
         "--search", a->search,
         "descriptor search: exact, index (FAISS per tile) or auto (index for large priors)")
      ->check(CLI::IsMember({"auto", "index", "exact"}))
      ->capture_default_str();
  cmd->add_option(
         "--time-zero-ns", a->time_zero_ns,
         "pulse departure on the data's axis (default: a simulated survey folder's, else from "
         "the direct wave, as gprmap run finds it; must match the map's)")
      ->check(kNonNegativeNumber);
  cmd->add_flag("--json", a->json, "print JSON");
  cmd->callback([a] { runLocalize(*a); });
}

void registerEvalLocalize(CLI::App* eval) {
  auto a = std::make_shared<EvalLocalizeArgs>();
  CLI::App* cmd =
      eval->add_subcommand("localize", "The paper's localization protocol on a simulated survey");
  cmd->add_option("--soil", a->options.soil, "soil preset")
      ->check(kSoilPreset)
      ->capture_default_str();
  cmd->add_option("--db", a->options.database, "database locations")
      ->check(CLI::Range(20, 1000000))
      ->capture_default_str();
  cmd->add_option("--queries", a->options.queries, "queries")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", a->options.seed, "seed of the scene, offsets and noise")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--seeds", a->seeds,
                  "several scenes, one per seed (comma-separated), each scored and then pooled "
                  "(--work: one folder per seed under it)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            if (parseSeeds(text)) return {};
            return "must be comma-separated integers from 0 to 2^64 - 1, got '" + text + "'";
          },
          "SEED,SEED,..."))
      ->excludes("--seed");
  cmd->add_option("--method", a->method,
                  "all, netvlad, correlation, sequence (correlation descriptors) or "
                  "netvlad_sequence")
      ->check(CLI::IsMember({"all", "netvlad", "correlation", "sequence", "netvlad_sequence"}))
      ->capture_default_str();
  cmd->add_option("--weights", a->weights, "NetVLAD weights (default: models/netvlad.pt)");
  cmd->add_option(
         "--search", a->search,
         "descriptor search: exact, index (FAISS per tile) or auto (index for large priors)")
      ->check(CLI::IsMember({"auto", "index", "exact"}))
      ->capture_default_str();
  cmd->add_option("--index-exact-below", a->options.index.exact_below,
                  "tiles with fewer records are searched by a flat exact FAISS scan")
      ->capture_default_str();
  cmd->add_option("--netvlad-time-search-ns", a->options.netvlad_time_search_ns,
                  "NetVLAD's queries also described with the time zero this much earlier and "
                  "later, the best match kept (0: not)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--no-whiten{false}", a->options.whiten,
                "match NetVLAD's descriptors as they are, not whitened with the map's statistics");
  cmd->add_flag("--reuse-simulations", a->options.reuse_simulations,
                "read the passes an earlier run simulated into --work instead of simulating again");
  cmd->add_option("--traces-per-line", a->options.traces_per_line,
                  "database traces per survey line")
      ->check(CLI::Range(8, 100000))
      ->capture_default_str();
  cmd->add_option("--sequence", a->options.sequence_length, "traces of a sequence query")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  cmd->add_option("--along-offset", a->options.max_along_offset,
                  "largest along-line move of the query pass, in trace spacings")
      ->check(numberIn(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option("--height-change-m", a->options.max_height_change_m,
                  "largest change of the antennas' height on the query pass")
      ->check(numberIn(0.0, 0.05))
      ->capture_default_str();
  cmd->add_option("--noise", a->options.noise, "query noise RMS relative to the data's")
      ->check(numberIn(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--work", a->work,
                  "folder for the simulated surveys and the store (default: temporary)")
      ->check(kWorkFolder);
  cmd->add_flag("--json", a->json, "print JSON");
  cmd->callback([a] { runEvalLocalize(*a); });
}

}  // namespace gprmap::cli
