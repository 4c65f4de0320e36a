#include "gprmap/detect/parnet_training.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/options.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/augmentation.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/label_contrast.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/threads.h"
#include "parnet_image.h"
#include "parnet_loss.h"
#include "parnet_model.h"

namespace gprmap::detect {
namespace {

constexpr int kCropRows = 128;

struct TrainingLine {
  LabelledLine line;
  double frequency_hz = 0.0;
};

/// Targets of a crop, in the crop's pixels: hyperbolas whose apex lies inside it.
std::vector<parnet::Target> cropTargets(const PreparedBscan& b, const LabelledLine& line, int row0,
                                        int col0, int rows, int cols, double min_contrast,
                                        double moveout_periods) {
  std::vector<parnet::Target> out;
  const auto u = [&](double trace) {
    return static_cast<float>(b.columnOfTrace(trace) - col0 + 0.5);
  };
  const auto v = [&](double time_ns) {
    return static_cast<float>(b.rowOfTime(units::nsToS(time_ns)) - row0 + 0.5);
  };
  for (const HyperbolaLabel& labelled : line.hyperbolas) {
    const HyperbolaLabel h =
        moveout_periods > 0 ? nearApexPart(labelled, units::sToNs(moveout_periods / b.frequency_hz))
                            : labelled;
    const float au = u(h.apex.trace), av = v(h.apex.time_ns);
    if (au < 0 || au >= cols || av < 0 || av >= rows) continue;
    if (min_contrast > 0 && labelContrast(b, h) < min_contrast)
      continue;  // below the clutter: not a target, and not a positive the network must find
    const float u0 = std::max(0.0f, u(h.box.trace_min) - 0.5f),
                u1 = std::min(float(cols), u(h.box.trace_max) + 0.5f);
    const float v0 = std::max(0.0f, v(h.box.time_min_ns) - 1.0f),
                v1 = std::min(float(rows), v(h.box.time_max_ns) + 1.0f);
    if (u1 - u0 < 2 || v1 - v0 < 2) continue;
    parnet::Target t;
    t.cu = 0.5f * (u0 + u1);
    t.cv = 0.5f * (v0 + v1);
    t.w = u1 - u0;
    t.h = v1 - v0;
    const ImagePoint* points[3] = {&h.left, &h.apex, &h.right};
    for (int k = 0; k < 3; ++k) {
      t.keypoints[k].u = u(points[k]->trace);
      t.keypoints[k].v = v(points[k]->time_ns);
      t.keypoints[k].visible = t.keypoints[k].u >= 0 && t.keypoints[k].u < cols &&
                               t.keypoints[k].v >= 0 && t.keypoints[k].v < rows;
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace

void ParNetTrainingOptions::validate() const {
  if (data.empty()) throw ConfigError("train parnet: no training data folder given");
  if (output.empty()) throw ConfigError("train parnet: no output weights file given");
  options::requireInRange("train parnet", "epochs", epochs, 1, 100000);
  options::requireInRange("train parnet", "steps_per_epoch", steps_per_epoch, 0, 10000000);
  options::requireInRange("train parnet", "max_steps", max_steps, 0, 100000000);
  options::requireInRange("train parnet", "batch", batch, 1, 1024);
  options::requireInRange("train parnet", "crop_traces", crop_traces, 32, 4096);
  options::requireInRange("train parnet", "learning_rate", learning_rate, 1e-6, 1.0);
  options::requireInRange("train parnet", "threads", threads, 0, 1024);
  options::requireNonNegative("train parnet", "min_label_contrast", min_label_contrast);
  options::requireNonNegative("train parnet", "label_moveout_periods", label_moveout_periods);
}

ParNetTrainingReport trainParNet(const ParNetTrainingOptions& o,
                                 const std::function<void(const std::string&)>& log) {
  o.validate();
  requireOutputFolder(o.output);
  const auto start = std::chrono::steady_clock::now();
  nn::setThreads(o.threads);
  torch::manual_seed(o.seed);
  Rng rng(o.seed);

  ParNetTrainingReport report;
  std::vector<TrainingLine> lines;
  for (const auto& folder : o.data)
    for (LabelledLine& l : loadLabelledLines(folder)) {
      if (!hasSignal(l.radargram)) {
        ++report.silent_lines;  // nothing to learn, and no image to make of it
        continue;
      }
      report.hyperbolas += l.hyperbolas.size();
      const double f = lineFrequency_hz(l);
      lines.push_back({std::move(l), f});
    }
  report.lines = lines.size();
  if (lines.empty()) throw ConfigError("train parnet: the data folders hold no lines");

  parnet::ParNet net;
  if (!o.initial_weights.empty()) nn::loadModule(*net, o.initial_weights);
  net->train();
  torch::optim::Adam optimizer(net->parameters(),
                               torch::optim::AdamOptions(o.learning_rate).weight_decay(1e-5));
  const int steps_per_epoch = o.steps_per_epoch > 0
                                  ? o.steps_per_epoch
                                  : std::max(1, static_cast<int>(lines.size()) / o.batch);
  // The learning-rate schedule spans all epochs; max_steps only stops the run early.
  const int schedule_steps = steps_per_epoch * o.epochs;
  const int total_steps = o.max_steps > 0 ? std::min(schedule_steps, o.max_steps) : schedule_steps;
  AugmentationOptions augmentation;

  for (int epoch = 0; epoch < o.epochs && report.steps < total_steps; ++epoch) {
    double epoch_sum = 0.0;
    int epoch_steps = 0;
    for (int step = 0; step < steps_per_epoch && report.steps < total_steps; ++step) {
      throwIfInterrupted("train parnet");
      const double progress = double(report.steps) / double(std::max(1, schedule_steps - 1));
      const double lr =
          o.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(units::kPi * progress)));
      for (auto& group : optimizer.param_groups())
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);

      std::vector<torch::Tensor> images;
      std::vector<std::vector<parnet::Target>> targets;
      for (int k = 0; k < o.batch; ++k) {
        const TrainingLine& t =
            lines[static_cast<std::size_t>(rng.integer(0, int(lines.size()) - 1))];
        const LabelledLine line =
            o.augment ? augmentLine(t.line, t.frequency_hz, augmentation, rng) : t.line;
        BscanPrepOptions prep = prepOptions(line);
        prep.frequency_hz = t.frequency_hz;
        const PreparedBscan b = prepareBscan(line.radargram, prep, line.bscan.string());
        const int col0 = b.cols > o.crop_traces ? rng.integer(0, b.cols - o.crop_traces) : 0;
        const int row0 = b.rows > kCropRows ? rng.integer(0, b.rows - kCropRows) : 0;
        images.push_back(parnet::padImage(b, row0, kCropRows, col0, o.crop_traces).tensor);
        targets.push_back(cropTargets(b, line, row0, col0, kCropRows, o.crop_traces,
                                      o.min_label_contrast, o.label_moveout_periods));
      }
      const parnet::Loss loss = parnet::computeLoss(net->forward(torch::stack(images)), targets);
      optimizer.zero_grad();
      loss.total.backward();
      torch::nn::utils::clip_grad_norm_(net->parameters(), 10.0);
      optimizer.step();
      const double value = loss.total.item<double>();
      report.step_loss.push_back(value);
      epoch_sum += value;
      ++epoch_steps;
      ++report.steps;
    }
    report.epoch_loss.push_back(epoch_sum / std::max(1, epoch_steps));
    nn::saveModule(*net, o.output);
    if (log)
      log(fmt::format(
          "epoch {}/{}: loss {:.4f} ({} steps, {:.0f} s)", epoch + 1, o.epochs,
          report.epoch_loss.back(), report.steps,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace gprmap::detect
