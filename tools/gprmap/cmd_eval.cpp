// gprmap eval detect --data DIR [--method parnet|classical|both] [--weights W]
//                    [--classifier-weights W] [--no-classes] [--json]

#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/detect/detector.h"
#include "gprmap/detect/evaluation.h"

namespace gprmap::cli {
namespace {

struct EvalArgs {
  std::string data;
  std::string method = "both";
  std::string weights, classifier_weights;
  bool no_classes = false;
  bool json = false;
  int threads = 1;
  double score_threshold = detect::ParNetOptions{}.score_threshold;
  bool keep_echoes = false;
  double unfitted_min_score = detect::DetectorOptions{}.unfitted_min_score;
  bool candidates = false;
  double min_label_contrast = 0.0;
  bool score_apexes_outside_line = false;
  bool details = false;
  std::string velocity_from = "survey";
  double velocity_quantile = detect::DetectorOptions{}.survey_velocity.quantile;
  double pick_lag_periods = detect::BscanPrepOptions{}.pick_lag_periods;
};

void runEvalDetect(const EvalArgs& a) {
  const std::vector<detect::LabelledLine> lines = detect::loadLabelledLines(a.data);
  std::vector<detect::DetectMethod> methods;
  if (a.method == "both" || a.method == "parnet") methods.push_back(detect::DetectMethod::kParNet);
  if (a.method == "both" || a.method == "classical")
    methods.push_back(detect::DetectMethod::kClassical);
  nlohmann::json out = {{"data", a.data},
                        {"lines", lines.size()},
                        {"velocity_from", a.velocity_from},
                        {"pick_lag_periods", a.pick_lag_periods},
                        {"methods", nlohmann::json::object()}};
  std::vector<detect::DetectionScores> scores;
  detect::EvaluationOptions scoring;  // what every method is scored with
  scoring.min_label_contrast = a.min_label_contrast;
  scoring.score_apexes_outside_line = a.score_apexes_outside_line;
  scoring.details = a.details;
  scoring.survey_velocity = a.velocity_from == "survey";
  scoring.pick_lag_periods = a.pick_lag_periods;
  if (a.method == "fit-only") {
    detect::DetectorOptions options;
    options.method = detect::DetectMethod::kClassical;
    options.survey_velocity.quantile = a.velocity_quantile;
    options.defer_to_survey_velocity = scoring.survey_velocity;
    detect::EvaluationOptions eval = scoring;
    eval.labelled_candidates = true;
    scores.push_back(detect::evaluateDetector(detect::HyperbolaDetector(options), lines, eval));
    out["methods"]["fit-only"] = detect::toJson(scores.back());
  }
  for (detect::DetectMethod m : methods) {
    detect::DetectorOptions options;
    options.method = m;
    options.parnet_weights = a.weights;
    options.apex_classifier_weights = a.classifier_weights;
    options.classify_apexes = !a.no_classes;
    options.parnet.threads = a.threads;
    options.parnet.score_threshold = a.score_threshold;
    options.survey_velocity.quantile = a.velocity_quantile;
    if (a.keep_echoes) options.echo_traces = 0.0;
    options.unfitted_min_score = a.unfitted_min_score;
    options.defer_to_survey_velocity = scoring.survey_velocity;
    detect::EvaluationOptions eval = scoring;
    eval.raw_candidates = a.candidates;
    scores.push_back(detect::evaluateDetector(detect::HyperbolaDetector(options), lines, eval));
    out["methods"][scores.back().method] = detect::toJson(scores.back());
  }
  if (a.json) {
    fmt::print("{}\n", out.dump(2));
    return;
  }
  std::size_t labels = scores.empty() ? 0 : scores.front().labels;
  fmt::print("{}: {} lines, {} labelled hyperbolas", a.data, lines.size(), labels);
  if (!scores.empty() && scores.front().faint_labels > 0)
    fmt::print(" ({} fainter than {} row RMS left out)", scores.front().faint_labels,
               a.min_label_contrast);
  if (!scores.empty() && scores.front().outside_labels > 0)
    fmt::print(" ({} with the apex at or beyond the line's end left out)",
               scores.front().outside_labels);
  if (!scores.empty() && scores.front().silent_lines > 0)
    fmt::print(" ({} line(s) without any signal, scored without detections)",
               scores.front().silent_lines);
  fmt::print("\n");
  fmt::print("{:<10} {:>6} {:>6} {:>6} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9}\n", "method", "prec",
             "recall", "F1", "dx50 cm", "dz50 cm", "dz95 cm", "dz95 rel", "dv50", "ms/bscan");
  for (const detect::DetectionScores& s : scores)
    fmt::print("{:<10} {:6.3f} {:6.3f} {:6.3f} {:9.2f} {:9.2f} {:9.2f} {:9.3f} {:8.3f} {:9.1f}\n",
               s.method, s.precision, s.recall, s.f1, s.median_horizontal_error_cm,
               s.median_depth_error_cm, s.p95_depth_error_cm, s.p95_relative_depth_error,
               s.median_velocity_error, s.seconds_per_bscan * 1e3);
  for (const detect::DetectionScores& s : scores)
    if (s.surveys_with_velocity > 0)
      fmt::print(
          "{}: survey velocities of {} surveys {:.3f} off their labels' in the median ({} "
          "without one)\n",
          s.method, s.surveys_with_velocity, s.median_survey_velocity_error,
          s.surveys_without_velocity);
  for (const detect::DetectionScores& s : scores)
    if (s.classes.total() > 0)
      fmt::print("{}: classes of {} hits {:.3f} right, pipe vs cable {:.3f}\n", s.method,
                 s.classes.total(), s.classes.accuracy(), s.classes.pipeCableAccuracy());
}

}  // namespace

void registerEval(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Score gprmap's methods on labelled data");
  eval->require_subcommand(1);
  auto args = std::make_shared<EvalArgs>();
  CLI::App* detect = eval->add_subcommand("detect", "Score the hyperbola detectors");
  detect->add_option("--data", args->data, "data set or survey folder with ground truth")
      ->required();
  detect
      ->add_option(
          "--method", args->method,
          "detector(s) to score; fit-only: the physical fit alone, from the labelled keypoints")
      ->check(CLI::IsMember({"parnet", "classical", "both", "fit-only"}))
      ->capture_default_str();
  detect->add_option("--weights", args->weights, "ParNet weights (default: models/parnet.pt)");
  addApexClassifierOptions(detect, args->classifier_weights, args->no_classes);
  detect->add_option("--threads", args->threads, "ParNet threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  detect->add_option("--score-threshold", args->score_threshold, "ParNet objectness threshold")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  addKeepEchoesFlag(detect, args->keep_echoes);
  detect
      ->add_option("--unfitted-min-score", args->unfitted_min_score,
                   "ParNet candidates this confident stay, unfitted, where the fit fails")
      ->capture_default_str();
  detect->add_flag("--candidates", args->candidates,
                   "score the detectors' candidates before the physical fit (apexes only)");
  detect
      ->add_option("--min-label-contrast", args->min_label_contrast,
                   "leave out labels whose apex is fainter than this (gained envelope, row RMS "
                   "units; 0 = score every label)")
      ->check(kNonNegativeNumber)
      ->capture_default_str();
  detect->add_flag("--score-apexes-outside-line", args->score_apexes_outside_line,
                   "score the labels whose apex lies at or beyond the line's end too (their flank "
                   "alone is in the data)");
  detect
      ->add_option("--velocity-from", args->velocity_from,
                   "depths from each line's velocity, or from the survey's (the fits of all lines "
                   "of one folder pooled)")
      ->check(CLI::IsMember({"line", "survey"}))
      ->capture_default_str();
  detect
      ->add_option("--velocity-quantile", args->velocity_quantile,
                   "with --velocity-from survey: the quantile of the pooled fits' velocities")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  detect
      ->add_option("--pick-lag-periods", args->pick_lag_periods,
                   "how much later than a reflection's arrival its envelope peaks [periods]")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  detect->add_flag("--details", args->details,
                   "with --json: every line's missed labels and false alarms");
  detect->add_flag("--json", args->json, "print the scores as JSON");
  detect->callback([args] { runEvalDetect(*args); });
  registerEvalLocalize(eval);
  registerEvalComplete(eval);
  registerEvalMap(eval);
}

}  // namespace gprmap::cli
