// gprmap train parnet --data DIR [--data DIR ...] -o WEIGHTS [--epochs N] [--steps-per-epoch N]
//                     [--max-steps N] [--batch N] [--lr R] [--seed S] [--threads N]
//                     [--init WEIGHTS] [--no-augment] [--report REPORT.json]
// gprmap train apex-classifier --data DIR [--data DIR ...] -o WEIGHTS [--rounds N] [--steps N]
//                     [--batch N] [--lr R] [--seed S] [--threads N] [--no-augment]
//                     [--min-label-contrast C] [--label-smoothing S] [--velocity-jitter J]
//                     [--validate DIR ...] [--report REPORT.json]

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/version.h"
#include "gprmap/detect/apex_classifier_training.h"
#include "gprmap/detect/parnet_training.h"

namespace gprmap::cli {
namespace {

struct TrainArgs {
  std::vector<std::string> data;
  std::string report;
  detect::ParNetTrainingOptions options;
  bool no_augment = false;
};

void runTrainParNet(TrainArgs a) {
  for (const std::string& d : a.data) a.options.data.emplace_back(d);
  a.options.augment = !a.no_augment;
  if (!a.report.empty()) requireOutputFolder(a.report);
  const detect::ParNetTrainingReport r =
      detect::trainParNet(a.options, [](const std::string& line) {
        fmt::print("{}\n", line);
        std::fflush(stdout);
      });
  fmt::print("wrote {}: {} steps on {} lines ({} hyperbolas) in {:.0f} s\n",
             a.options.output.string(), r.steps, r.lines, r.hyperbolas, r.seconds);
  if (r.silent_lines > 0)
    fmt::print("left out {} line(s) without any signal (every sample zero)\n", r.silent_lines);
  if (!a.report.empty()) {
    nlohmann::json doc = {{"writer", fmt::format("gprmap {}", versionString())},
                          {"data", a.data},
                          {"seed", a.options.seed},
                          {"epochs", a.options.epochs},
                          {"batch", a.options.batch},
                          {"learning_rate", a.options.learning_rate},
                          {"steps", r.steps},
                          {"lines", r.lines},
                          {"silent_lines", r.silent_lines},
                          {"hyperbolas", r.hyperbolas},
                          {"seconds", r.seconds},
                          {"epoch_loss", r.epoch_loss}};
    writeFileAtomically(a.report, doc.dump(2) + "\n");
  }
}

struct TrainApexArgs {
  std::vector<std::string> data, validate;
  std::string report;
  detect::ApexClassifierTrainingOptions options;
  bool no_augment = false;
};

void runTrainApexClassifier(TrainApexArgs a) {
  for (const std::string& d : a.data) a.options.data.emplace_back(d);
  a.options.augment = !a.no_augment;
  if (!a.report.empty()) requireOutputFolder(a.report);
  std::vector<detect::LabelledLine> validation;
  for (const std::string& d : a.validate)
    for (detect::LabelledLine& l : detect::loadLabelledLines(d)) validation.push_back(std::move(l));
  const auto print = [](const std::string& line) {
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  const detect::ApexClassifierTrainingReport r = detect::trainApexClassifier(a.options, print);
  fmt::print("wrote {}: {} steps on {} patches of {} lines in {:.0f} s\n",
             a.options.output.string(), r.step_loss.size(), r.patches, r.lines, r.seconds);
  nlohmann::json doc = {{"writer", fmt::format("gprmap {}", versionString())},
                        {"data", a.data},
                        {"seed", a.options.seed},
                        {"rounds", a.options.rounds},
                        {"steps", a.options.steps},
                        {"batch", a.options.batch},
                        {"learning_rate", a.options.learning_rate},
                        {"lines", r.lines},
                        {"patches", r.patches},
                        {"seconds", r.seconds},
                        {"first_loss", r.step_loss.front()},
                        {"last_loss", r.step_loss.back()}};
  if (!validation.empty()) {
    const detect::ApexClassifier classifier(a.options.output, a.options.threads);
    const detect::ApexClassifierScores s =
        detect::scoreApexClassifier(classifier, validation, a.options.min_label_contrast);
    fmt::print(
        "validation ({}): {} apexes, accuracy {:.3f}, pipe vs cable {:.3f}; {} objects, "
        "accuracy {:.3f}, pipe vs cable {:.3f}\n",
        fmt::join(a.validate, ", "), s.apexes.total(), s.apexes.accuracy(),
        s.apexes.pipeCableAccuracy(), s.objects.total(), s.objects.accuracy(),
        s.objects.pipeCableAccuracy());
    doc["validation"] = {{"data", a.validate},
                         {"apexes", detect::toJson(s.apexes)},
                         {"objects", detect::toJson(s.objects)}};
  }
  if (!a.report.empty()) writeFileAtomically(a.report, doc.dump(2) + "\n");
}

void registerTrainApexClassifier(CLI::App* train) {
  auto args = std::make_shared<TrainApexArgs>();
  detect::ApexClassifierTrainingOptions& o = args->options;
  CLI::App* cmd = train->add_subcommand(
      "apex-classifier", "Train the network that classes each hyperbola from its B-scan patch");
  cmd->add_option("--data", args->data, "data set or survey folder (repeatable)")->required();
  cmd->add_option("-o,--output", o.output, "weights file to write")->required();
  cmd->add_option("--rounds", o.rounds, "augmented copies of every line")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--steps", o.steps, "training steps")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--batch", o.batch, "patches per step")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  cmd->add_option("--lr", o.learning_rate, "initial learning rate (Adam)")
      ->check(numberIn(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "seed of augmentation, batches and initial weights")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--threads", o.threads, "libtorch threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--no-augment", args->no_augment, "train on the lines as simulated");
  cmd->add_option("--min-label-contrast", o.min_label_contrast,
                  "leave out labels fainter than this (gained envelope, row RMS units)")
      ->check(kNonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--label-smoothing", o.label_smoothing, "of the cross-entropy")
      ->check(numberIn(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option("--velocity-jitter", o.velocity_jitter,
                  "relative standard deviation of the point-scatterer channel's velocity")
      ->check(numberIn(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option("--validate", args->validate,
                  "score the weights at the labelled apexes of these folders (repeatable)");
  cmd->add_option("--report", args->report, "write the run and its validation as JSON");
  cmd->callback([args] { runTrainApexClassifier(*args); });
}

}  // namespace

void registerTrain(CLI::App& app) {
  CLI::App* train = app.add_subcommand("train", "Train gprmap's networks");
  train->require_subcommand(1);
  auto args = std::make_shared<TrainArgs>();
  detect::ParNetTrainingOptions& o = args->options;
  CLI::App* parnet = train->add_subcommand("parnet", "Train the hyperbola keypoint network");
  parnet->add_option("--data", args->data, "data set or survey folder (repeatable)")->required();
  parnet->add_option("-o,--output", o.output, "weights file to write")->required();
  parnet->add_option("--init", o.initial_weights, "start from these weights");
  parnet->add_option("--epochs", o.epochs, "epochs")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  parnet->add_option("--steps-per-epoch", o.steps_per_epoch, "steps per epoch (0 = lines / batch)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  parnet
      ->add_option(
          "--max-steps", o.max_steps,
          "stop after this many steps, the learning-rate schedule unchanged (0 = no limit)")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  parnet->add_option("--batch", o.batch, "lines per step")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  parnet
      ->add_option("--crop-traces", o.crop_traces,
                   "image columns per training window (traces at 2 cm and 800 MHz)")
      ->check(CLI::Range(32, 4096))
      ->capture_default_str();
  parnet->add_option("--lr", o.learning_rate, "initial learning rate (Adam)")
      ->check(numberIn(1e-6, 1.0))
      ->capture_default_str();
  parnet->add_option("--seed", o.seed, "seed of batches, augmentation and initial weights")
      ->capture_default_str()
      ->check(kSeed);
  parnet->add_option("--threads", o.threads, "libtorch threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  parnet->add_flag("--no-augment", args->no_augment, "train on the lines as simulated");
  parnet
      ->add_option("--min-label-contrast", o.min_label_contrast,
                   "leave out labels whose apex is fainter than this (gained envelope, row RMS "
                   "units; 0 = keep all)")
      ->check(kNonNegativeNumber)
      ->capture_default_str();
  parnet
      ->add_option("--label-moveout-periods", o.label_moveout_periods,
                   "targets are the labels' parts within this many periods of their apex time "
                   "(0 = the labels as simulated)")
      ->check(kNonNegativeNumber)
      ->capture_default_str();
  parnet->add_option("--report", args->report, "write the loss per epoch as JSON");
  parnet->callback([args] { runTrainParNet(*args); });
  registerTrainApexClassifier(train);
  registerTrainNetVlad(train);
  registerTrainGprNet(train);
}

}  // namespace gprmap::cli
