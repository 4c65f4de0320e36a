#include "gprmap/detect/apex_classifier_training.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "apex_classifier_model.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/options.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/augmentation.h"
#include "gprmap/detect/label_contrast.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/threads.h"

namespace gprmap::detect {
namespace {

PreparedBscan prepareLabelled(const LabelledLine& line, double frequency_hz) {
  BscanPrepOptions prep = prepOptions(line);
  prep.frequency_hz = frequency_hz;
  return prepareBscan(line.radargram, prep, line.bscan.string());
}

/// Labels of an object class that the data shows.
template <typename F>
void forVisibleLabels(const PreparedBscan& b, const LabelledLine& line, double min_contrast,
                      F&& f) {
  for (const HyperbolaLabel& h : line.hyperbolas) {
    if (h.class_id < 1 || h.class_id > kApexClasses) continue;
    if (min_contrast > 0 && labelContrast(b, h) < min_contrast) continue;
    f(h);
  }
}

}  // namespace

void ApexClassifierTrainingOptions::validate() const {
  const char* owner = "train apex-classifier";
  if (data.empty()) throw ConfigError("train apex-classifier: no training data folder given");
  if (output.empty()) throw ConfigError("train apex-classifier: no output weights file given");
  options::requireInRange(owner, "rounds", rounds, 1, 1000);
  options::requireInRange(owner, "steps", steps, 1, 100000000);
  options::requireInRange(owner, "batch", batch, 2, 4096);
  options::requireInRange(owner, "learning_rate", learning_rate, 1e-6, 1.0);
  options::requireInRange(owner, "threads", threads, 0, 1024);
  options::requireNonNegative(owner, "min_label_contrast", min_label_contrast);
  options::requireInRange(owner, "jitter_columns", jitter_columns, 0, kPatchCols / 4);
  options::requireInRange(owner, "jitter_rows", jitter_rows, 0, kPatchRowsAbove);
  options::requireInRange(owner, "velocity_jitter", velocity_jitter, 0.0, 0.5);
  options::requireInRange(owner, "label_smoothing", label_smoothing, 0.0, 0.5);
}

ApexClassifierTrainingReport trainApexClassifier(
    const ApexClassifierTrainingOptions& o, const std::function<void(const std::string&)>& log) {
  o.validate();
  requireOutputFolder(o.output);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  nn::setThreads(o.threads);
  torch::manual_seed(o.seed);
  Rng rng(o.seed);

  ApexClassifierTrainingReport report;
  std::vector<LabelledLine> lines;
  for (const auto& folder : o.data)
    for (LabelledLine& l : loadLabelledLines(folder)) lines.push_back(std::move(l));
  report.lines = lines.size();
  if (lines.empty()) throw ConfigError("train apex-classifier: the data folders hold no lines");

  std::vector<double> frequencies_hz;
  for (const LabelledLine& l : lines) frequencies_hz.push_back(lineFrequency_hz(l));
  std::vector<ApexPatch> patches;
  std::vector<int64_t> classes;
  const AugmentationOptions augmentation;
  for (int round = 0; round < o.rounds; ++round) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const LabelledLine& original = lines[i];
      if (!hasSignal(original.radargram)) continue;  // nothing recorded: no patch to learn from
      const double f = frequencies_hz[i];
      const LabelledLine line =
          o.augment && round > 0 ? augmentLine(original, f, augmentation, rng) : original;
      const PreparedBscan b = prepareLabelled(line, f);
      forVisibleLabels(b, line, o.min_label_contrast, [&](const HyperbolaLabel& h) {
        const double dc = rng.integer(-o.jitter_columns, o.jitter_columns);
        const double dr = rng.integer(-o.jitter_rows, o.jitter_rows);
        const ImagePoint apex{h.apex.trace + b.traceOfColumn(dc),
                              h.apex.time_ns + units::sToNs(b.timeOfRow(dr))};
        const double v = h.velocity_m_per_ns * (1.0 + o.velocity_jitter * rng.normal());
        patches.push_back(apexPatch(b, apex, v));
        classes.push_back(h.class_id - 1);
        ++report.patches_per_class[h.class_id - 1];
      });
    }
    if (log)
      log(fmt::format("round {}/{}: {} patches ({:.0f} s)", round + 1, o.rounds, patches.size(),
                      elapsed_s()));
  }
  report.patches = patches.size();
  if (patches.empty()) throw ConfigError("train apex-classifier: no visible labelled object");

  // Inverse class frequency, normalized to a mean of 1 over the classes present.
  std::vector<float> weights(kApexClasses, 0.0f);
  int present = 0;
  for (int k = 0; k < kApexClasses; ++k)
    if (report.patches_per_class[k] > 0) {
      weights[k] = float(report.patches) / float(report.patches_per_class[k]);
      ++present;
    }
  float sum = 0;
  for (float w : weights) sum += w;
  for (float& w : weights) w *= float(present) / sum;
  const torch::Tensor class_weights = torch::tensor(weights);

  apex::ApexNet net;
  net->train();
  torch::optim::Adam optimizer(net->parameters(),
                               torch::optim::AdamOptions(o.learning_rate).weight_decay(1e-4));
  for (int step = 0; step < o.steps; ++step) {
    throwIfInterrupted("train apex classifier");
    const double progress = double(step) / double(std::max(1, o.steps - 1));
    const double lr = o.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(units::kPi * progress)));
    for (auto& group : optimizer.param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    std::vector<ApexPatch> batch;
    std::vector<int64_t> targets;
    for (int k = 0; k < o.batch; ++k) {
      const auto i = static_cast<std::size_t>(rng.integer(0, int(patches.size()) - 1));
      batch.push_back(patches[i]);
      // Half the batch mirrored along the line: a reflection looks the same either way.
      if (rng.uniform() < 0.5) {
        for (int ch = 0; ch < kPatchChannels; ++ch)
          for (int r = 0; r < kPatchRows; ++r) {
            float* row =
                batch.back().values.data() + (std::size_t(ch) * kPatchRows + r) * kPatchCols;
            std::reverse(row, row + kPatchCols);
          }
      }
      targets.push_back(classes[i]);
    }
    const torch::Tensor loss = torch::nn::functional::cross_entropy(
        net->forward(apex::patchBatch(batch)), torch::tensor(targets),
        torch::nn::functional::CrossEntropyFuncOptions()
            .weight(class_weights)
            .label_smoothing(o.label_smoothing));
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    report.step_loss.push_back(loss.item<double>());
    if (log && ((step + 1) % 250 == 0 || step + 1 == o.steps)) {
      double mean = 0;
      const int n = std::min(250, step + 1);
      for (int k = 0; k < n; ++k) mean += report.step_loss[report.step_loss.size() - 1 - k];
      log(fmt::format("step {}/{}: loss {:.4f} ({:.0f} s)", step + 1, o.steps, mean / n,
                      elapsed_s()));
    }
  }
  nn::saveModule(*net, o.output);
  report.seconds = elapsed_s();
  return report;
}

ApexClassifierScores scoreApexClassifier(const ApexClassifier& classifier,
                                         const std::vector<LabelledLine>& lines,
                                         double min_label_contrast) {
  ApexClassifierScores scores;
  struct ObjectVotes {
    int truth = 0;
    std::vector<float> log_probability = std::vector<float>(kApexClasses, 0.0f);
  };
  std::map<std::string, ObjectVotes> objects;  // by survey folder and object id
  for (const LabelledLine& line : lines) {
    if (!hasSignal(line.radargram)) continue;  // nothing recorded: no apex to class
    const PreparedBscan b = prepareLabelled(line, lineFrequency_hz(line));
    std::vector<ApexPatch> patches;
    std::vector<const HyperbolaLabel*> labels;
    forVisibleLabels(b, line, min_label_contrast, [&](const HyperbolaLabel& h) {
      patches.push_back(apexPatch(b, h.apex, h.velocity_m_per_ns));
      labels.push_back(&h);
    });
    const auto probabilities = classifier.classify(patches);
    for (std::size_t i = 0; i < patches.size(); ++i) {
      const std::vector<float> p(probabilities[i].begin(), probabilities[i].end());
      const int truth = labels[i]->class_id - 1;
      ++scores.apexes.counts[static_cast<std::size_t>(truth)][mostProbableIndex(p)];
      if (labels[i]->object.empty()) continue;
      ObjectVotes& votes = objects[line.bscan.parent_path().string() + "/" + labels[i]->object];
      votes.truth = truth;
      for (int k = 0; k < kApexClasses; ++k)
        votes.log_probability[k] += std::log(std::max(p[k], 1e-6f));
    }
  }
  for (const auto& [id, votes] : objects)
    ++scores.objects
          .counts[static_cast<std::size_t>(votes.truth)][mostProbableIndex(votes.log_probability)];
  return scores;
}

}  // namespace gprmap::detect
