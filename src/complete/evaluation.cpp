#include "gprmap/complete/evaluation.h"

#include <fmt/format.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <functional>
#include <set>

#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/primitives.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/io/point_cloud.h"

namespace gprmap::complete {
namespace {

constexpr double kTileArea_m2 = 25.6 * 25.6;

struct Method {
  std::string name;
  std::function<DenseCloud(const std::vector<SparseApex>&)> run;
  bool classes = true;
};

/// `name` with every character outside letters, digits, '_', '-' and '.' replaced by '_'.
std::string plainName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return out;
}

/// A name usable as one path component.
bool plainFileName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && plainName(name) == name;
}

void writePrediction(const DenseCloud& cloud, const std::filesystem::path& path,
                     const std::string& comment) {
  std::vector<io::LabelledPoint> points(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    points[i].position_m = cloud.positions[i].cast<float>();
    points[i].class_id = cloud.class_id[i];
    points[i].confidence = cloud.confidence[i];
  }
  io::writePly(points, path, comment);
}

}  // namespace

void CompletionEvalOptions::validate() const {
  options::requireInRange("eval complete", "threshold", threshold_m, 1e-4, 1.0);
  options::requireInRange("eval complete", "threads", threads, 0, 1024);
  options::requirePositive("eval complete", "support_radius_m", support_radius_m);
  options::requireInRange("eval complete", "corroboration_radius_m", corroboration_radius_m, 0.0,
                          100.0);
  if (networks.empty() && !primitives && !sparse)
    throw ConfigError("eval complete: no method to evaluate");
  std::set<std::string> names;
  for (const auto& [name, weights] : networks) {
    if (!names.insert(name).second || name == "primitives" || name == "sparse")
      throw ConfigError(fmt::format(
          "eval complete: method name '{}' used twice (primitives and sparse name the baselines)",
          name));
    if (!predictions.empty() && !plainFileName(name))
      throw ConfigError(fmt::format(
          "eval complete: network name '{}' is no plain file name (letters, digits, _ - .)", name));
  }
  if (!predictions.empty()) {
    if (std::filesystem::exists(predictions))
      throw ConfigError(
          fmt::format("eval complete: predictions folder {} already exists", predictions.string()));
    requireOutputFolder(predictions);  // the folder that will hold it must exist
  }
}

std::vector<SparseApex> sparseApexes(const CompletionExample& example) {
  std::vector<SparseApex> out;
  for (const io::LabelledPoint& p : example.sparse) {
    const Eigen::Vector3d q = p.position_m.cast<double>();
    out.push_back({q, example.scene.groundHeight_m(q.x(), q.y()) - q.z()});
  }
  return out;
}

std::vector<io::LabelledPoint> seenTruth(const CompletionExample& example) {
  std::set<std::int32_t> seen;
  for (const io::LabelledPoint& p : example.sparse)
    if (p.instance >= 0) seen.insert(p.instance);
  std::vector<io::LabelledPoint> out;
  for (const io::LabelledPoint& p : example.dense)
    if (seen.count(p.instance)) out.push_back(p);
  return out;
}

CompletionEvaluation evaluateCompletion(const std::vector<CompletionExample>& data,
                                        const CompletionEvalOptions& options) {
  options.validate();
  if (data.empty()) throw ConfigError("eval complete: the data set holds no example");
  std::vector<Method> methods;
  std::vector<std::shared_ptr<GprNet>> nets;
  for (const auto& [name, weights] : options.networks) {
    auto net = std::make_shared<GprNet>(weights, options.threads);
    const bool classes = net->variant() != GprNetVariant::kNoSegmentation;
    methods.push_back({name,
                       [net, r = options.support_radius_m, c = options.corroboration_radius_m](
                           const std::vector<SparseApex>& s) { return net->complete(s, r, c); },
                       classes});
  }
  if (options.primitives) {
    PrimitiveOptions fitting;
    fitting.corroboration_radius_m = options.corroboration_radius_m;
    methods.push_back(
        {"primitives",
         [fitting](const std::vector<SparseApex>& s) { return completeWithPrimitives(s, fitting); },
         true});
  }
  if (options.sparse) {
    methods.push_back({"sparse",
                       [](const std::vector<SparseApex>& s) {
                         DenseCloud c;
                         for (const SparseApex& a : s) c.add(a.position, 0, 1.0f);
                         return c;
                       },
                       false});
  }

  CompletionEvaluation result;
  result.threshold_m = options.threshold_m;
  result.examples = static_cast<int>(data.size());
  // Every method sees the same inputs and truths, made once.
  struct Prepared {
    std::vector<SparseApex> apexes;
    std::vector<Eigen::Vector3d> input;
    std::vector<io::LabelledPoint> truth;
    std::string file;  ///< the example's prediction file name
  };
  std::vector<Prepared> prepared;
  double area = 0.0;
  for (const CompletionExample& e : data) {
    result.example_names.push_back(e.name);
    area += e.scene.extent_m.x() * e.scene.extent_m.y();
    Prepared p{sparseApexes(e), {}, seenTruth(e), plainName(e.name) + ".ply"};
    for (const SparseApex& a : p.apexes) p.input.push_back(a.position);
    prepared.push_back(std::move(p));
  }
  if (!options.predictions.empty()) {
    for (const Method& method : methods)
      std::filesystem::create_directories(options.predictions / method.name);
  }
  for (const Method& method : methods) {
    MethodResult r;
    r.name = method.name;
    std::vector<CloudMetrics> missing;
    double seconds = 0.0;
    for (const Prepared& e : prepared) {
      const auto t0 = std::chrono::steady_clock::now();
      const DenseCloud prediction = method.run(e.apexes);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!options.predictions.empty())
        writePrediction(prediction, options.predictions / method.name / e.file,
                        fmt::format("scene frame; {} completion", method.name));
      const CompletionMetrics m =
          completionMetrics(prediction, e.truth, e.input, options.threshold_m, method.classes);
      missing.push_back(m.missing);
      r.per_example.push_back(m.all);
    }
    r.mean.all = meanMetrics(r.per_example, method.classes);
    r.mean.missing = meanMetrics(missing, method.classes);
    r.ms_per_example = 1e3 * seconds / static_cast<double>(data.size());
    r.ms_per_tile = area > 0.0 ? 1e3 * seconds / area * kTileArea_m2 : 0.0;
    result.methods.push_back(r);
  }
  if (!options.predictions.empty()) {
    nlohmann::json index = {{"methods", nlohmann::json::array()},
                            {"examples", nlohmann::json::array()}};
    for (const Method& method : methods) index["methods"].push_back(method.name);
    for (std::size_t i = 0; i < data.size(); ++i)
      index["examples"].push_back({{"example", data[i].name}, {"file", prepared[i].file}});
    writeFileAtomically(options.predictions / "predictions.json", index.dump(2) + "\n");
  }
  return result;
}

nlohmann::json toJson(const CompletionEvaluation& e) {
  nlohmann::json methods = nlohmann::json::object();
  for (const MethodResult& r : e.methods) {
    nlohmann::json m = toJson(r.mean.all);
    m["missing"] = toJson(r.mean.missing);
    m["ms_per_example"] = r.ms_per_example;
    m["ms_per_tile"] = r.ms_per_tile;
    nlohmann::json per_example = nlohmann::json::array();
    for (std::size_t i = 0; i < r.per_example.size(); ++i) {
      nlohmann::json x = toJson(r.per_example[i]);
      x["example"] = i < e.example_names.size() ? e.example_names[i] : std::to_string(i);
      per_example.push_back(x);
    }
    m["per_example"] = per_example;
    methods[r.name] = m;
  }
  return {{"threshold_m", e.threshold_m},
          {"examples", e.examples},
          {"units",
           "cd_l2, pred_gt and gt_pred: mean squared nearest-neighbour distance in cm^2 "
           "(scene frame, no normalization); f_score, precision, recall at threshold_m; "
           "missing: truth farther than 0.1 m from every input point"},
          {"methods", methods}};
}

}  // namespace gprmap::complete
