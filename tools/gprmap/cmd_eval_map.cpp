// gprmap eval map --data DIR [--data DIR ...] [--complete gprnet,primitives,none]
//                 [--method parnet|classical|truth] [--weights W] [--gprnet-weights W]
//                 [--classifier-weights W] [--no-classes] [--threshold-m T] [--found-within-m D]
//                 [--work DIR] [--json]
// The whole job (`gprmap run`) on simulated surveys, its stores scored against the dense truth
// (pipeline/map_evaluation.h).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/progress.h"
#include "gprmap/pipeline/map_evaluation.h"
#include "progress_bar.h"

namespace gprmap::cli {
namespace {

struct EvalMapArgs {
  std::vector<std::string> data;
  std::string completions = "gprnet,primitives,none";
  std::string weights, classifier_weights;
  bool no_classes = false, json = false;
  pipeline::MapEvalOptions options;
};

std::string value(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("-");
}

void runEvalMap(EvalMapArgs& a) {
  pipeline::MapEvalOptions& o = a.options;
  o.completions = splitCommas(a.completions);
  o.run.detector.parnet_weights = a.weights;
  o.run.detector.apex_classifier_weights = a.classifier_weights;
  o.run.detector.classify_apexes = !a.no_classes;
  const std::vector<detect::DatasetSurvey> surveys =
      pipeline::surveysToEvaluate({a.data.begin(), a.data.end()});
  ProgressBar bar("eval map");
  Progress progress("eval map", surveys.size() * o.completions.size(),
                    [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  const pipeline::MapEvaluation e = pipeline::evaluateMaps(surveys, o, &progress);
  if (a.json) {
    fmt::print("{}\n", pipeline::toJson(e).dump(2));
    return;
  }
  fmt::print("{} survey(s); F-score at {} m; an object found with a cell within {} m of it\n",
             e.surveys.size(), e.threshold_m, e.found_within_m);
  fmt::print(
      "{:12s} {:>8s} {:>8s} {:>8s} {:>6s} {:>6s} {:>6s} {:>6s} {:>8s} {:>10s} {:>10s} {:>8s}\n",
      "completion", "CD cm2", "pred-GT", "GT-pred", "F", "P", "R", "mIoU", "found", "seen found",
      "with class", "s/survey");
  for (const pipeline::MapMethodResult& m : e.methods) {
    const pipeline::MapScore& t = m.total;
    fmt::print(
        "{:12s} {:>8s} {:>8s} {:>8s} {:>6s} {:>6s} {:>6s} {:>6s} {:>8s} {:>10s} {:>10s} {:>8s}\n",
        m.completion, value(t.cells.cd_l2_cm2, "{:.1f}"), value(t.cells.pred_gt_cm2, "{:.1f}"),
        value(t.cells.gt_pred_cm2, "{:.1f}"), value(t.cells.f_score, "{:.3f}"),
        value(t.cells.precision, "{:.3f}"), value(t.cells.recall, "{:.3f}"),
        value(t.cells.miou.value_or(NAN), "{:.3f}"), fmt::format("{}/{}", t.found, t.objects),
        fmt::format("{}/{}", t.found_seen, t.seen),
        fmt::format("{}/{}", t.found_with_class, t.objects), value(t.seconds, "{:.1f}"));
  }
  for (const pipeline::MapMethodResult& m : e.methods) {
    fmt::print("{}: found objects by true class, and the class the map gave them\n", m.completion);
    for (const auto& [c, o] : m.total.by_class) {
      std::string mapped;
      for (const auto& [k, n] : o.mapped_as) mapped += fmt::format(" {} {}", className(k), n);
      fmt::print("  {:6s} {}/{}{}{}\n", className(c), o.found, o.objects, mapped.empty() ? "" : ":",
                 mapped);
    }
  }
}

}  // namespace

void registerEvalMap(CLI::App* eval) {
  auto a = std::make_shared<EvalMapArgs>();
  CLI::App* cmd = eval->add_subcommand(
      "map", "Run the whole job on simulated surveys and score the stores against the truth");
  cmd->add_option("--data", a->data,
                  "data set (gprmap dataset make) or survey folder (gprmap simulate); repeatable")
      ->required();
  cmd->add_option("--complete", a->completions,
                  "completion methods to run, comma-separated (gprnet, primitives, none)")
      ->check(CLI::Validator(
          [](std::string& list) -> std::string {
            std::vector<std::string> seen;
            for (const std::string& c : splitCommas(list)) {
              if (c != "gprnet" && c != "primitives" && c != "none")
                return "'" + c + "' is not gprnet, primitives or none";
              if (std::find(seen.begin(), seen.end(), c) != seen.end())
                return "'" + c + "' given twice";
              seen.push_back(c);
            }
            return {};
          },
          "LIST"))
      ->capture_default_str();
  cmd->add_option("--method", a->options.run.method,
                  "detector; truth = the surveys' ground-truth hyperbolas (the mapping alone)")
      ->check(CLI::IsMember({"classical", "parnet", "truth"}))
      ->capture_default_str();
  cmd->add_option("--weights", a->weights, "ParNet weights (default: models/parnet.pt)");
  addApexClassifierOptions(cmd, a->classifier_weights, a->no_classes);
  cmd->add_option("--gprnet-weights", a->options.run.gprnet_weights,
                  "GPRNet weights (default: models/gprnet.pt)");
  cmd->add_option("--threshold-m", a->options.threshold_m, "F-score distance threshold")
      ->check(numberIn(1e-4, 1.0))
      ->capture_default_str();
  cmd->add_option("--found-within-m", a->options.found_within_m,
                  "an object is found when a cell lies this near its surface")
      ->check(numberIn(1e-3, 10.0))
      ->capture_default_str();
  cmd->add_option("--work", a->options.work,
                  "folder for the temporary stores (default: a temporary folder)")
      ->check(kWorkFolder);
  cmd->add_flag("--json", a->json, "print the scores as JSON");
  cmd->callback([a] { runEvalMap(*a); });
}

}  // namespace gprmap::cli
