#include "gprmap/pipeline/map_evaluation.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "gprmap/complete/dense_cloud.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/options.h"
#include "gprmap/core/temporary_folder.h"
#include "gprmap/io/point_cloud.h"
#include "gprmap/pipeline/survey_folder.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A survey's truth as read from its folder, in the scene frame.
struct SurveyTruthFiles {
  sim::SurveyPlan plan;                  ///< its georeference places the scene frame
  std::vector<io::LabelledPoint> dense;  ///< every object's surface (objects_dense.ply)
  std::set<std::int32_t> seen;           ///< objects with a labelled apex on some line
};

/// Reads a simulated survey's scene, plan, dense truth and labelled apexes. Throws IoError /
/// FormatError naming the file (a missing dense truth, an unknown class id in it).
SurveyTruthFiles readSurveyTruth(const fs::path& folder) {
  const fs::path manifest_path = folder / "manifest.json";
  const json manifest = readValidatedJson(manifest_path.string(), "survey_manifest.schema.json");
  const fs::path scene_path = folder / manifest.at("scene").get<std::string>();
  const sim::Scene scene = sim::Scene::load(scene_path);
  SurveyTruthFiles t{
      sim::SurveyPlan::load(folder / manifest.at("plan").get<std::string>(), scene), {}, {}};
  const fs::path dense_path = folder / manifest.at("dense_truth").get<std::string>();
  if (!fs::exists(dense_path))
    throw IoError(fmt::format("{}: no dense truth (a simulated survey's objects_dense.ply)",
                              dense_path.string()));
  t.dense = io::readPly(dense_path);
  for (const io::LabelledPoint& p : t.dense)
    if (p.class_id >= classList().size())
      throw FormatError(fmt::format("{}: class id {} is none of schemas/classes.json's",
                                    dense_path.string(), int(p.class_id)));
  const fs::path apexes_path = folder / manifest.at("sparse_truth").get<std::string>();
  if (fs::exists(apexes_path))
    for (const io::LabelledPoint& p : io::readPly(apexes_path))
      if (p.instance >= 0) t.seen.insert(p.instance);
  return t;
}

/// The dense truth in a store's CRS, relative to `origin_P` (the scene frame's origin there):
/// single precision keeps millimetres.
struct Truth {
  ProjectedCrs crs;
  Eigen::Vector3d origin_P;
  std::vector<io::LabelledPoint> points;
  const std::set<std::int32_t>& seen;
};

Truth truthInStoreFrame(const SurveyTruthFiles& files, const ProjectedCrs& crs) {
  Truth t{crs, crs.toProjected(files.plan.toGeodetic(Eigen::Vector3d::Zero())), files.dense,
          files.seen};
  for (io::LabelledPoint& p : t.points) {
    const Eigen::Vector3d q = crs.toProjected(files.plan.toGeodetic(p.position_m.cast<double>()));
    p.position_m = (q - t.origin_P).cast<float>();
  }
  return t;
}

/// A survey's name: its folder's (a trailing separator ignored).
std::string surveyName(const fs::path& folder) {
  fs::path p = folder.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

/// Removes `folder` and what it holds (nothing if it does not exist); IoError naming it.
void removeFolder(const fs::path& folder) {
  std::error_code ec;
  fs::remove_all(folder, ec);
  if (ec) throw IoError(fmt::format("{}: cannot remove: {}", folder.string(), ec.message()));
}

/// Removes a folder when it goes out of scope (the evaluation's stores, on success or error).
struct RemovedAtExit {
  fs::path folder;
  ~RemovedAtExit() {
    std::error_code ec;
    if (!folder.empty()) fs::remove_all(folder, ec);
  }
};

/// The store's occupied cells, less `origin_P`, as a labelled cloud.
complete::DenseCloud storeCells(const tiles::TileStore& store, const Eigen::Vector3d& origin_P) {
  complete::DenseCloud cells;
  for (const tiles::TileInfo& t : store.tiles())
    for (const tiles::Cell& c : store.cellsOfTile(t.key))
      cells.add(c.centre_P - origin_P, static_cast<std::uint8_t>(c.class_id), c.confidence);
  return cells;
}

/// Objects found, and found with their class: every cell within `within_m` of its nearest truth
/// point counts for that point's object (instance) and votes for its own class.
void scoreObjects(const complete::DenseCloud& cells, const Truth& truth, double within_m,
                  MapScore& score) {
  std::map<std::int32_t, int> class_of;
  for (const io::LabelledPoint& p : truth.points)
    if (p.instance >= 0) class_of[p.instance] = p.class_id;
  score.objects = static_cast<int>(class_of.size());
  for (const auto& [instance, c] : class_of) {
    score.seen += truth.seen.count(instance) > 0;
    ++score.by_class[c].objects;
  }
  std::map<std::int32_t, std::map<int, int>> votes;
  if (!cells.positions.empty() && !truth.points.empty()) {
    std::vector<complete::SparseApex> truth_points;
    for (const io::LabelledPoint& p : truth.points)
      truth_points.push_back({p.position_m.cast<double>(), 0});
    const std::vector<std::size_t> nearest = complete::nearestApex(cells, truth_points);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const io::LabelledPoint& t = truth.points[nearest[i]];
      if (t.instance < 0 || (t.position_m.cast<double>() - cells.positions[i]).norm() > within_m)
        continue;
      ++votes[t.instance][cells.class_id[i]];
    }
  }
  for (const auto& [instance, by_class] : votes) {
    const int truth_class = class_of[instance];
    const int mapped =
        std::max_element(by_class.begin(), by_class.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        })->first;
    ++score.found;
    score.found_seen += truth.seen.count(instance) > 0;
    score.found_with_class += mapped == truth_class;
    ++score.by_class[truth_class].found;
    ++score.by_class[truth_class].mapped_as[mapped];
  }
}

MapScore totalOf(const std::vector<MapScore>& scores) {
  std::vector<complete::CloudMetrics> cells;
  double seconds = 0.0;
  MapScore total;
  for (const MapScore& s : scores) {
    cells.push_back(s.cells);
    seconds += s.seconds;
    total.objects += s.objects, total.found += s.found, total.seen += s.seen;
    total.found_seen += s.found_seen, total.found_with_class += s.found_with_class;
    total.empty_maps += s.empty_maps;
    for (const auto& [c, o] : s.by_class) {
      ObjectCounts& t = total.by_class[c];
      t.objects += o.objects, t.found += o.found;
      for (const auto& [mapped, n] : o.mapped_as) t.mapped_as[mapped] += n;
    }
  }
  total.cells = complete::meanMetrics(cells, true);
  total.seconds = scores.empty() ? 0.0 : seconds / static_cast<double>(scores.size());
  return total;
}

json byClassJson(const std::map<int, ObjectCounts>& by_class) {
  json out = json::object();
  for (const auto& [c, o] : by_class) {
    json mapped = json::object();
    for (const auto& [m, n] : o.mapped_as) mapped[className(m)] = n;
    out[className(c)] = {{"objects", o.objects}, {"found", o.found}, {"mapped_as", mapped}};
  }
  return out;
}

json scoreJson(const MapScore& s) {
  json j = complete::toJson(s.cells);
  j.update({{"cells", s.cells.predicted},
            {"truth_points", s.cells.truth},
            {"objects", s.objects},
            {"found", s.found},
            {"found_with_class", s.found_with_class},
            {"seen", s.seen},
            {"found_seen", s.found_seen},
            {"empty_maps", s.empty_maps},
            {"by_class", byClassJson(s.by_class)}});
  return j;
}

}  // namespace

void MapEvalOptions::validate() const {
  if (completions.empty()) throw ConfigError("eval map: no completion method to run");
  std::set<std::string> seen;
  for (const std::string& c : completions) {
    if (!seen.insert(c).second)
      throw ConfigError(fmt::format("eval map: completion '{}' given twice", c));
    RunOptions o = run;
    o.complete = c;
    o.validate();
  }
  options::requireInRange("eval map", "threshold", threshold_m, 1e-4, 1.0);
  options::requireInRange("eval map", "found_within", found_within_m, 1e-3, 10.0);
}

std::vector<detect::DatasetSurvey> surveysToEvaluate(const std::vector<fs::path>& data) {
  std::vector<detect::DatasetSurvey> surveys;
  for (const fs::path& d : data)
    for (const detect::DatasetSurvey& s : detect::datasetSurveys(d)) surveys.push_back(s);
  return surveys;
}

MapEvaluation evaluateMaps(const std::vector<detect::DatasetSurvey>& surveys,
                           const MapEvalOptions& options, Progress* progress) {
  options.validate();
  if (surveys.empty()) throw ConfigError("eval map: no survey to score");
  // Every survey and its truth read before any run.
  std::vector<SurveyTruthFiles> truths;
  for (const detect::DatasetSurvey& s : surveys) {
    readSurveyFolder(s.folder);
    truths.push_back(readSurveyTruth(s.folder));
  }
  const WorkFolder work_folder(options.work, "gprmap_eval_map_");
  const fs::path& work = work_folder.path();
  MapEvaluation out;
  out.threshold_m = options.threshold_m;
  out.found_within_m = options.found_within_m;
  for (const detect::DatasetSurvey& s : surveys) out.surveys.push_back(surveyName(s.folder));
  // Each survey's truth projected once, into the CRS its first store took (every run of a
  // survey chooses the same; projected again should one differ).
  std::vector<std::optional<Truth>> projected(surveys.size());
  for (const std::string& completion : options.completions) {
    MapMethodResult m;
    m.completion = completion;
    for (std::size_t k = 0; k < surveys.size(); ++k) {
      const RemovedAtExit store_dir{work / fmt::format("store_{}_{}", completion, k)};
      removeFolder(store_dir.folder);
      RunOptions run = options.run;
      run.complete = completion;
      run.descriptors = "none";
      run.output_folder = store_dir.folder / "run";
      const auto t0 = std::chrono::steady_clock::now();
      runSurvey(surveys[k].folder, store_dir.folder / "store", run);
      MapScore score;
      score.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const tiles::TileStore store = tiles::TileStore::open(store_dir.folder / "store");
      if (!projected[k] || projected[k]->crs != store.options().crs)
        projected[k].emplace(truthInStoreFrame(truths[k], store.options().crs));
      const Truth& truth = *projected[k];
      const complete::DenseCloud cells = storeCells(store, truth.origin_P);
      score.cells =
          complete::completionMetrics(cells, truth.points, {}, options.threshold_m, true).all;
      scoreObjects(cells, truth, options.found_within_m, score);
      score.empty_maps = cells.positions.empty();
      m.per_survey.push_back(score);
      if (progress) progress->advance();
    }
    m.total = totalOf(m.per_survey);
    out.methods.push_back(std::move(m));
  }
  return out;
}

json toJson(const MapEvaluation& e) {
  json methods = json::object();
  for (const MapMethodResult& m : e.methods) {
    json j = scoreJson(m.total);
    j["seconds_per_survey"] = m.total.seconds;
    json per = json::array();
    for (std::size_t k = 0; k < m.per_survey.size(); ++k) {
      json x = scoreJson(m.per_survey[k]);
      x["survey"] = k < e.surveys.size() ? e.surveys[k] : std::to_string(k);
      x["seconds"] = m.per_survey[k].seconds;
      per.push_back(x);
    }
    j["per_survey"] = per;
    methods[m.completion] = j;
  }
  return {{"threshold_m", e.threshold_m},
          {"found_within_m", e.found_within_m},
          {"surveys", e.surveys},
          {"units",
           "the store's occupied cells against the survey's dense truth in the store's CRS: "
           "cd_l2, pred_gt, gt_pred in cm^2 (mean squared nearest-neighbour distance), means over "
           "the surveys with cells (empty_maps: the surveys without, whose f_score 0 is counted); "
           "f_score, precision, recall at threshold_m; miou of the cells' fused "
           "classes; objects, found (a cell within found_within_m of its surface) and "
           "found_with_class (those cells most often of its class) summed over the surveys"},
          {"methods", methods}};
}

}  // namespace gprmap::pipeline
