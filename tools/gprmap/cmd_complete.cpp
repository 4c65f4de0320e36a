// The completion commands:
//   gprmap dataset completion -o DIR [--examples N] [--seed S] [--objects MIN:MAX] [--soil NAME]
//   gprmap dataset completion -o DIR --from-surveys SURVEYS [--method parnet|classical|truth]
//                             [--threads N]
//   gprmap train gprnet -o WEIGHTS [--variant gprnet|no_tnet|no_seg|no_concat] [--scenes N]
//                       [--data-seed S] [--detected-data DIR ... [--detected-share F]]
//                       [--steps N] [--batch N] [--lr R] [--seed S] [--threads N]
//                       [--report REPORT.json]
//   gprmap eval complete --data DIR [--data DIR ...] [--weights NAME=WEIGHTS ...]
//                        [--threshold-m T] [--support-radius-m R] [--no-primitives] [--no-sparse]
//                        [--threads N]
//                        [--json] [--predictions DIR]

#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/complete/evaluation.h"
#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/gprnet_training.h"
#include "gprmap/complete/sparse_synthesis.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/version.h"
#include "gprmap/pipeline/detected_completion.h"

namespace gprmap::cli {
namespace {

struct DatasetArgs {
  std::string output;
  int examples = 20;
  std::uint64_t seed = 901;
  std::string objects = "2:8";
  complete::CompletionExampleOptions options;
  std::string surveys;  ///< --from-surveys: the sparse clouds from a detector on these surveys
  std::string method = "parnet";
  int threads = 1;
};

void runDatasetCompletion(DatasetArgs a) {
  if (!a.surveys.empty()) {
    pipeline::DetectedCompletionOptions o;
    o.truth_apexes = a.method == "truth";
    if (!o.truth_apexes) o.detector.method = detect::detectMethodFromName(a.method);
    o.detector.parnet.threads = a.threads;
    const pipeline::DetectedCompletionSummary s =
        pipeline::writeDetectedCompletionDataset(a.surveys, a.output, o);
    fmt::print(
        "wrote {} completion examples to {}: {} lines, {} apexes by {} ({} within {} m of an "
        "object){}\n",
        s.scenes, a.output, s.lines, s.apexes, a.method, s.matched, o.instance_match_m,
        s.silent_lines > 0 ? fmt::format("; {} line(s) without any signal", s.silent_lines) : "");
    return;
  }
  std::tie(a.options.min_objects, a.options.max_objects) = parseMinMax(a.objects, "--objects");
  complete::writeCompletionDataset(a.output, a.seed, a.examples, a.options);
  fmt::print("wrote {} completion examples (seed {}) to {}\n", a.examples, a.seed, a.output);
}

struct TrainArgs {
  std::string variant = "gprnet";
  std::string report;
  std::string objects = "2:8";
  std::string storage = "int8";
  std::string detected_loss = "all";
  complete::GprNetTrainingOptions options;
  std::string chamfer = complete::chamferLossName(options.chamfer_loss);
};

void runTrainGprNet(TrainArgs a) {
  a.options.variant = complete::variantFromName(a.variant);
  a.options.int8_weights = a.storage == "int8";
  a.options.detected_loss = complete::detectedLossFromName(a.detected_loss);
  a.options.chamfer_loss = complete::chamferLossFromName(a.chamfer);
  std::tie(a.options.examples.min_objects, a.options.examples.max_objects) =
      parseMinMax(a.objects, "--objects");
  if (!a.report.empty()) requireOutputFolder(a.report);
  const complete::GprNetTrainingReport r =
      complete::trainGprNet(a.options, [](const std::string& line) {
        fmt::print("{}\n", line);
        std::fflush(stdout);
      });
  fmt::print("wrote {} ({}): {} steps, loss {:.4f} -> {:.4f}, {:.0f} s\n",
             a.options.output.string(), a.variant, r.steps, r.first_loss, r.last_loss, r.seconds);
  if (!a.report.empty()) {
    const nlohmann::json doc = {
        {"writer", fmt::format("gprmap {}", versionString())},
        {"variant", a.variant},
        {"scenes", a.options.scenes},
        {"data_seed", a.options.data_seed},
        {"detected_data",
         [&] {
           std::vector<std::string> folders;
           for (const auto& f : a.options.detected_data) folders.push_back(f.string());
           return folders;
         }()},
        {"detected_share", a.options.detected_share},
        {"detected_loss", complete::detectedLossName(a.options.detected_loss)},
        {"seed", a.options.seed},
        {"steps", r.steps},
        {"batch", a.options.batch},
        {"learning_rate", a.options.learning_rate},
        {"first_loss", r.first_loss},
        {"last_loss", r.last_loss},
        {"chamfer_loss", a.chamfer},
        {a.options.chamfer_loss == complete::ChamferLoss::kSquared ? "last_chamfer_cm2"
                                                                   : "last_chamfer_cm",
         r.last_chamfer},
        {"last_segmentation", r.last_segmentation},
        {"loss_per_100_steps", r.loss_per_100_steps},
        {"data_seconds", r.data_seconds},
        {"seconds", r.seconds}};
    writeFileAtomically(a.report, doc.dump(2) + "\n");
  }
}

struct EvalArgs {
  std::vector<std::string> data;
  std::vector<std::string> weights;
  bool no_primitives = false, no_sparse = false, json = false;
  complete::CompletionEvalOptions options;
};

std::string cell(const nlohmann::json& v, const char* format = "{:.3f}") {
  return v.is_null() ? "-" : fmt::format(fmt::runtime(format), v.get<double>());
}

void runEvalComplete(EvalArgs a) {
  if (a.weights.empty()) a.weights.push_back("gprnet=" + complete::defaultGprNetWeights().string());
  for (const std::string& w : a.weights) {
    const auto eq = w.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == w.size())
      throw ConfigError(
          fmt::format("--weights '{}': expected NAME=WEIGHTS (for example no_tnet=no_tnet.pt)", w));
    a.options.networks.emplace_back(w.substr(0, eq), w.substr(eq + 1));
  }
  a.options.primitives = !a.no_primitives;
  a.options.sparse = !a.no_sparse;
  const auto data = complete::readCompletionDatasets({a.data.begin(), a.data.end()});
  const nlohmann::json doc = complete::toJson(complete::evaluateCompletion(data, a.options));
  if (a.json) {
    fmt::print("{}\n", doc.dump(2));
    return;
  }
  fmt::print("{} examples, F-score at {} m; distances in cm^2 (mean squared nearest neighbour)\n",
             doc["examples"].get<int>(), doc["threshold_m"].get<double>());
  fmt::print("{:<12} {:>8} {:>8} {:>8} {:>8} {:>6} | missing: {:>8} {:>8} | {:>9}\n", "method",
             "CD", "pred-gt", "gt-pred", "F", "mIoU", "CD", "F", "ms/tile");
  for (const auto& [name, m] : doc["methods"].items()) {
    fmt::print("{:<12} {:>8} {:>8} {:>8} {:>8} {:>6} | {:>17} {:>8} | {:>9.0f}\n", name,
               cell(m["cd_l2"], "{:.1f}"), cell(m["pred_gt"], "{:.1f}"),
               cell(m["gt_pred"], "{:.1f}"), cell(m["f_score"]), cell(m["miou"], "{:.2f}"),
               cell(m["missing"]["cd_l2"], "{:.1f}"), cell(m["missing"]["f_score"]),
               m["ms_per_tile"].get<double>());
  }
}

}  // namespace

void registerEvalComplete(CLI::App* eval) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* cmd = eval->add_subcommand(
      "complete", "Score GPRNet, its ablations and the baselines on a completion data set");
  cmd->add_option("--data", a->data,
                  "completion data set (gprmap dataset completion; repeatable: scored as one)")
      ->required();
  cmd->add_option(
      "--weights", a->weights,
      "NAME=WEIGHTS of a network to score (repeatable; default gprnet=models/gprnet.pt)");
  cmd->add_option("--threshold-m", a->options.threshold_m, "F-score distance threshold")
      ->check(numberIn(1e-4, 1.0))
      ->capture_default_str();
  cmd->add_option("--support-radius-m", a->options.support_radius_m,
                  "networks: keep a completed point only with an apex this near")
      ->check(kPositiveNumber)
      ->capture_default_str();
  cmd->add_option("--corroboration-radius-m", a->options.corroboration_radius_m,
                  "networks and primitives: complete an apex with no other this near only within "
                  "5 cm of it (0 = off)")
      ->check(numberIn(0.0, 100.0))
      ->capture_default_str();
  cmd->add_flag("--no-primitives", a->no_primitives, "leave out the primitive-fitting baseline");
  cmd->add_flag("--no-sparse", a->no_sparse, "leave out the sparse input baseline");
  cmd->add_option("--threads", a->options.threads, "libtorch threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print the results as JSON");
  cmd->add_option("--predictions", a->options.predictions,
                  "write every method's completion of every example as PLY into this new folder "
                  "(METHOD/EXAMPLE.ply, predictions.json last)");
  cmd->callback([a] { runEvalComplete(*a); });
}

void registerDatasetCompletion(CLI::App* dataset) {
  auto a = std::make_shared<DatasetArgs>();
  CLI::App* cmd = dataset->add_subcommand(
      "completion", "Random scenes with the sparse apex cloud the method makes and dense truth");
  cmd->add_option("-o,--output", a->output, "folder to write")->required();
  cmd->add_option("--examples", a->examples, "scenes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "data seed (example i is scene seed S * 1000 + i)")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--objects", a->objects, "objects per scene MIN:MAX")->capture_default_str();
  cmd->add_option("--soil", a->options.soil, "soil preset (default: drawn per scene)")
      ->check(kSoilPreset);
  CLI::Option* surveys = cmd->add_option(
      "--from-surveys", a->surveys,
      "instead: the apexes a detector finds in these simulated surveys (gprmap dataset make)");
  for (const char* random_only : {"--examples", "--seed", "--objects", "--soil"})
    surveys->excludes(cmd->get_option(random_only));
  cmd->add_option("--method", a->method,
                  "with --from-surveys: the detector (truth: the surveys' labelled apexes)")
      ->check(CLI::IsMember({"parnet", "classical", "truth"}))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "with --from-surveys: ParNet threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->callback([a] { runDatasetCompletion(*a); });
}

void registerTrainGprNet(CLI::App* train) {
  auto a = std::make_shared<TrainArgs>();
  complete::GprNetTrainingOptions& o = a->options;
  CLI::App* cmd = train->add_subcommand(
      "gprnet", "Train GPRNet (segmentation and completion of sparse clouds) on synthetic scenes");
  cmd->add_option("-o,--output", o.output, "weights file (.pt)")->required();
  cmd->add_option("--variant", a->variant, "gprnet, or an ablation: no_tnet, no_seg, no_concat")
      ->check(CLI::IsMember({"gprnet", "no_tnet", "no_seg", "no_concat"}))
      ->capture_default_str();
  cmd->add_option("--scenes", o.scenes, "training scenes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--data-seed", o.data_seed,
                  "seed of the training scenes (keep apart from eval seeds)")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--objects", a->objects, "objects per scene MIN:MAX")->capture_default_str();
  cmd->add_option("--detected-data", o.detected_data,
                  "completion set of detected apexes to mix in (dataset completion --from-surveys; "
                  "repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--detected-share", o.detected_share,
                  "with --detected-data: the share of patches taken from it")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--detected-loss", a->detected_loss,
                  "with --detected-data: the losses its patches count in: all, segmentation only "
                  "or completion only")
      ->check(CLI::IsMember({"all", "segmentation", "completion"}))
      ->capture_default_str();
  cmd->add_option("--steps", o.steps, "optimizer steps")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--batch", o.batch, "patches per step")
      ->check(CLI::Range(2, 1024))
      ->capture_default_str();
  cmd->add_option("--lr", o.learning_rate, "Adam learning rate (cosine schedule)")
      ->check(numberIn(1e-7, 1.0))
      ->capture_default_str();
  cmd->add_option(
         "--chamfer", a->chamfer,
         "completion loss: l1 (distances, the shipped weights') or l2 (squared, the paper's)")
      ->check(CLI::IsMember({complete::chamferLossName(complete::ChamferLoss::kSquared),
                             complete::chamferLossName(complete::ChamferLoss::kDistance)}))
      ->capture_default_str();
  cmd->add_option("--chamfer-weight", o.chamfer_weight,
                  fmt::format("weight of the completion loss (0: {} for l2, {} for l1)",
                              complete::defaultChamferWeight(complete::ChamferLoss::kSquared),
                              complete::defaultChamferWeight(complete::ChamferLoss::kDistance)))
      ->check(numberIn(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "seed of the initialization, patches and augmentation")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--threads", o.threads, "libtorch threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--report", a->report, "write the losses as JSON");
  cmd->add_option("--storage", a->storage, "final weights: int8 (a scale per row) or float32")
      ->check(CLI::IsMember({"int8", "float32"}))
      ->capture_default_str();
  cmd->callback([a] { runTrainGprNet(*a); });
}

}  // namespace gprmap::cli
