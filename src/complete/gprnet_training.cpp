#include "gprmap/complete/gprnet_training.h"

#include <fmt/format.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <set>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/options.h"
#include "gprmap/core/parallel.h"
#include "gprmap/core/random.h"
#include "gprmap/core/units.h"
#include "gprmap/nn/checkpoint.h"
#include "gprmap/nn/threads.h"
#include "gprnet_model.h"
#include "patching.h"

namespace gprmap::complete {
namespace {

constexpr int kAttempts = 50;
constexpr int kMinTruthPoints = 8;
constexpr int kCheckpointEvery = 500;

struct TrainingScene {
  Eigen::Vector3d extent;
  std::vector<Eigen::Vector3d> sparse;
  std::vector<double> sparse_ground;  // ground height above each apex
  std::vector<int> sparse_class, sparse_instance;
  std::vector<Eigen::Vector3d> dense;
  std::vector<int> dense_instance;
};

TrainingScene fromExample(const CompletionExample& e) {
  TrainingScene s;
  s.extent = e.scene.extent_m;
  for (const io::LabelledPoint& p : e.sparse) {
    s.sparse.push_back(p.position_m.cast<double>());
    s.sparse_ground.push_back(e.scene.groundHeight_m(p.position_m.x(), p.position_m.y()));
    s.sparse_class.push_back(p.class_id);
    s.sparse_instance.push_back(p.instance);
  }
  for (const io::LabelledPoint& p : e.dense) {
    s.dense.push_back(p.position_m.cast<double>());
    s.dense_instance.push_back(p.instance);
  }
  return s;
}

/// One training patch: kInputPoints normalized points with their classes, and the ground truth
/// at the three resolutions.
struct Patch {
  std::vector<float> points;  // 3 x N, channel-major
  std::vector<std::int64_t> labels;
  std::vector<float> coarse, middle, fine;  // P x 3
};

bool samplePatch(const std::vector<TrainingScene>& scenes, Rng& rng, Patch& out) {
  const TrainingScene& s =
      scenes[static_cast<std::size_t>(rng.integer(0, static_cast<int>(scenes.size()) - 1))];
  PatchFrame frame;
  frame.centre = {rng.uniform(0.3, s.extent.x() - 0.3), rng.uniform(0.3, s.extent.y() - 0.3)};
  frame.yaw = rng.uniform(0.0, 2.0 * units::kPi);
  const bool mirror = rng.uniform() < 0.5;
  std::vector<std::size_t> members;
  bool near_core = false;
  std::set<int> seen;
  double z = 0.0;
  for (std::size_t i = 0; i < s.sparse.size(); ++i) {
    const Eigen::Vector3d q = frame.toLocal(s.sparse[i]);
    if (!inSquare(q, kCropHalf)) continue;
    members.push_back(i);
    z += s.sparse_ground[i];
    near_core = near_core || inSquare(q, kCoreHalf + kCoreMargin);
    if (s.sparse_instance[i] >= 0) seen.insert(s.sparse_instance[i]);
  }
  if (!near_core || seen.empty()) return false;
  frame.z_centre = z / static_cast<double>(members.size()) - kReferenceDepth_m;
  auto local = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d q = frame.toLocal(p);
    if (mirror) q.y() = -q.y();
    return q;
  };
  std::vector<Eigen::Vector3d> truth;
  for (std::size_t i = 0; i < s.dense.size(); ++i) {
    if (!seen.count(s.dense_instance[i])) continue;
    const Eigen::Vector3d q = local(s.dense[i]);
    if (inSquare(q, kCoreHalf)) truth.push_back(q);
  }
  if (static_cast<int>(truth.size()) < kMinTruthPoints) return false;

  const std::vector<std::size_t> slots = inputSlots(members.size(), gprnet::kInputPoints, rng);
  out.points.assign(3 * gprnet::kInputPoints, 0.0f);
  out.labels.resize(gprnet::kInputPoints);
  for (int n = 0; n < gprnet::kInputPoints; ++n) {
    const std::size_t i = members[slots[static_cast<std::size_t>(n)]];
    const Eigen::Vector3d q = local(s.sparse[i]);
    for (int c = 0; c < 3; ++c)
      out.points[static_cast<std::size_t>(c * gprnet::kInputPoints + n)] = static_cast<float>(q[c]);
    out.labels[static_cast<std::size_t>(n)] = s.sparse_class[i];
  }
  auto sample = [&](std::vector<float>& dst, int count) {
    dst.resize(static_cast<std::size_t>(3 * count));
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d& q =
          truth[static_cast<std::size_t>(rng.integer(0, static_cast<int>(truth.size()) - 1))];
      for (int c = 0; c < 3; ++c)
        dst[static_cast<std::size_t>(3 * k + c)] = static_cast<float>(q[c]);
    }
  };
  sample(out.coarse, gprnet::kCoarse);
  sample(out.middle, gprnet::kMiddle);
  sample(out.fine, gprnet::kFine);
  return true;
}

torch::Tensor stack(const std::vector<Patch>& patches, std::vector<float> Patch::*field,
                    std::vector<std::int64_t> shape) {
  std::vector<float> all;
  for (const Patch& p : patches) all.insert(all.end(), (p.*field).begin(), (p.*field).end());
  shape.insert(shape.begin(), static_cast<std::int64_t>(patches.size()));
  return torch::from_blob(all.data(), shape, torch::kFloat32).clone();
}

}  // namespace

const char* chamferLossName(ChamferLoss loss) {
  return loss == ChamferLoss::kSquared ? "l2" : "l1";
}

ChamferLoss chamferLossFromName(const std::string& name) {
  for (ChamferLoss loss : {ChamferLoss::kSquared, ChamferLoss::kDistance})
    if (name == chamferLossName(loss)) return loss;
  throw ConfigError(fmt::format("train gprnet: unknown Chamfer loss '{}' (known: l2, l1)", name));
}

double defaultChamferWeight(ChamferLoss loss) {
  return loss == ChamferLoss::kSquared ? 100.0 : 40.0;
}

const char* detectedLossName(DetectedLoss loss) {
  switch (loss) {
    case DetectedLoss::kAll:
      return "all";
    case DetectedLoss::kSegmentation:
      return "segmentation";
    case DetectedLoss::kCompletion:
      return "completion";
  }
  return "?";
}

DetectedLoss detectedLossFromName(const std::string& name) {
  for (DetectedLoss loss :
       {DetectedLoss::kAll, DetectedLoss::kSegmentation, DetectedLoss::kCompletion})
    if (name == detectedLossName(loss)) return loss;
  throw ConfigError(fmt::format(
      "train gprnet: unknown detected loss '{}' (known: all, segmentation, completion)", name));
}

void GprNetTrainingOptions::validate() const {
  const char* owner = "train gprnet";
  options::requireInRange(owner, "scenes", scenes, 1, 100000);
  options::requireInRange(owner, "steps", steps, 1, 10000000);
  options::requireInRange(owner, "batch", batch, 2, 1024);
  options::requireInRange(owner, "learning rate", learning_rate, 1e-7, 1.0);
  options::requireInRange(owner, "threads", threads, 0, 1024);
  options::requireInRange(owner, "chamfer weight", chamfer_weight, 0.0, 1e6);
  options::requireInRange(owner, "segmentation weight", segmentation_weight, 0.0, 1e6);
  options::requireInRange(owner, "orthogonality weight", orthogonality_weight, 0.0, 1e6);
  options::requireInRange(owner, "detected share", detected_share, 0.0, 1.0);
  if (output.empty()) throw ConfigError("train gprnet: no output weights file given");
  examples.validate();
}

GprNetTrainingReport trainGprNet(const GprNetTrainingOptions& o,
                                 const std::function<void(const std::string&)>& log) {
  o.validate();
  requireOutputFolder(o.output);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // The detected sets first: a folder that is not one fails before the scenes are made.
  std::vector<TrainingScene> detected;
  for (const std::filesystem::path& folder : o.detected_data)
    for (const CompletionExample& e : readCompletionDataset(folder))
      detected.push_back(fromExample(e));
  std::vector<TrainingScene> scenes(static_cast<std::size_t>(o.scenes));
  parallelFor(o.scenes, 0, [&](int i) {
    scenes[static_cast<std::size_t>(i)] = fromExample(
        makeCompletionExample(o.data_seed * 1000 + static_cast<std::uint64_t>(i), o.examples));
  });
  GprNetTrainingReport report;
  report.data_seconds = elapsed();
  log(fmt::format("{} training scenes made in {:.1f} s", o.scenes, report.data_seconds));
  if (!o.detected_data.empty())
    log(fmt::format("{} scenes of detected apexes, {:.0f} % of the patches{}", detected.size(),
                    100.0 * o.detected_share,
                    o.detected_loss == DetectedLoss::kAll
                        ? ""
                        : fmt::format(" ({} loss only)", detectedLossName(o.detected_loss))));

  nn::setThreads(o.threads);
  // Keep the step's large temporaries (the Chamfer distance matrices) in the heap instead of
  // mapping and zeroing fresh pages for each: that system time was half of a step.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  torch::manual_seed(static_cast<std::uint64_t>(o.seed));
  gprnet::GprNetNet net(o.variant);
  net->train();
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  Rng rng(o.seed * 7919 + 17);
  const bool segmentation = o.variant != GprNetVariant::kNoSegmentation;
  const bool squared = o.chamfer_loss == ChamferLoss::kSquared;
  const auto chamfer = squared ? gprnet::chamferL2 : gprnet::chamferL1;
  const double chamfer_weight =
      o.chamfer_weight > 0.0 ? o.chamfer_weight : defaultChamferWeight(o.chamfer_loss);
  std::vector<double> losses;
  double window_loss = 0.0, window_cd = 0.0, window_seg = 0.0;
  for (int step = 1; step <= o.steps; ++step) {
    throwIfInterrupted("train gprnet");
    const double lr = o.learning_rate * 0.5 *
                      (1.0 + std::cos(units::kPi * (step - 1) / static_cast<double>(o.steps)));
    for (auto& group : optimizer.param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    std::vector<Patch> patches(static_cast<std::size_t>(o.batch));
    // The patches that count in the completion loss, and in the segmentation's.
    std::vector<std::int64_t> completion_rows, segmentation_rows;
    for (std::size_t k = 0; k < patches.size(); ++k) {
      const bool from_detected = !detected.empty() && rng.uniform() < o.detected_share;
      int attempt = 0;
      while (!samplePatch(from_detected ? detected : scenes, rng, patches[k])) {
        if (++attempt > kAttempts * o.batch)
          throw ConfigError("train gprnet: the training scenes hold no patch with objects");
      }
      const auto row = static_cast<std::int64_t>(k);
      if (!from_detected || o.detected_loss != DetectedLoss::kSegmentation)
        completion_rows.push_back(row);
      if (!from_detected || o.detected_loss != DetectedLoss::kCompletion)
        segmentation_rows.push_back(row);
    }
    const torch::Tensor input = stack(patches, &Patch::points, {3, gprnet::kInputPoints});
    const gprnet::GprNetOutput out = net->forward(input);
    torch::Tensor cd = torch::zeros({});
    if (!completion_rows.empty()) {
      const torch::Tensor rows = torch::tensor(completion_rows, torch::kInt64);
      const auto completionLoss = [&](const torch::Tensor& predicted, auto member, std::int64_t n) {
        return chamfer(predicted.index_select(0, rows),
                       stack(patches, member, {n, 3}).index_select(0, rows));
      };
      cd = completionLoss(out.fine, &Patch::fine, gprnet::kFine) +
           completionLoss(out.middle, &Patch::middle, gprnet::kMiddle) +
           completionLoss(out.coarse, &Patch::coarse, gprnet::kCoarse);
    }
    torch::Tensor loss = chamfer_weight * cd;
    torch::Tensor seg = torch::zeros({});
    if (segmentation && !segmentation_rows.empty()) {
      std::vector<std::int64_t> labels;
      for (std::int64_t k : segmentation_rows)
        labels.insert(labels.end(), patches[static_cast<std::size_t>(k)].labels.begin(),
                      patches[static_cast<std::size_t>(k)].labels.end());
      const auto n = static_cast<std::int64_t>(segmentation_rows.size());
      const torch::Tensor target =
          torch::from_blob(labels.data(), {n, gprnet::kInputPoints}, torch::kInt64).clone();
      const torch::Tensor rows = torch::tensor(segmentation_rows, torch::kInt64);
      seg = torch::nn::functional::cross_entropy(out.logits.index_select(0, rows), target);
      loss = loss + o.segmentation_weight * seg;
    }
    if (out.feature_transform.defined())
      loss = loss + o.orthogonality_weight * gprnet::orthogonalityLoss(out.feature_transform);
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    const double value = loss.item<double>();
    if (!std::isfinite(value))
      throw ConfigError(
          fmt::format("train gprnet: the loss diverged at step {} (lower --lr)", step));
    losses.push_back(value);
    window_loss += value;
    window_cd += cd.item<double>();
    window_seg += seg.item<double>();
    if (step % 100 == 0 || step == o.steps) {
      const int n = step % 100 == 0 ? 100 : step % 100;
      report.loss_per_100_steps.push_back(window_loss / n);
      // Chamfer of the three levels in the real frame (normalized x 0.64 m): cm^2 or cm.
      const double to_cm = kNormalization_m * 100.0;
      const double cd_real = window_cd / n * (squared ? to_cm * to_cm : to_cm);
      log(fmt::format(
          "step {:5d}  loss {:.4f}  chamfer(3 levels) {:.2f} {}  segmentation {:.3f}  "
          "lr {:.2e}  {:.0f} s",
          step, window_loss / n, cd_real, squared ? "cm^2" : "cm", window_seg / n, lr, elapsed()));
      report.last_chamfer = cd_real;
      report.last_segmentation = window_seg / n;
      window_loss = window_cd = window_seg = 0.0;
    }
    if (step % kCheckpointEvery == 0 && step < o.steps) nn::saveModule(*net, o.output);
  }
  nn::saveModule(*net, o.output,
                 o.int8_weights ? nn::WeightStorage::kInt8Rows : nn::WeightStorage::kFloat32);
  report.steps = o.steps;
  const std::size_t w = std::max<std::size_t>(1, std::min<std::size_t>(50, losses.size() / 4));
  for (std::size_t i = 0; i < w; ++i) {
    report.first_loss += losses[i] / static_cast<double>(w);
    report.last_loss += losses[losses.size() - 1 - i] / static_cast<double>(w);
  }
  report.seconds = elapsed();
  return report;
}

}  // namespace gprmap::complete
