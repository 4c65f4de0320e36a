#pragma once
/// \file
/// Training GPRNet (`gprmap train gprnet`): examples made in memory from seeds
/// (sparse_synthesis.h; example i of data seed S is scene seed S * 1000 + i, as
/// `gprmap dataset completion` numbers them, so a held-out set is another data seed), patches cut
/// at random positions and headings, losses: cross-entropy of the segmentation, the Chamfer
/// distance (squared L2, or L1: `ChamferLoss`) at each of the three resolutions against the dense
/// ground truth of the objects the patch's input saw inside its core, and the feature T-Net's
/// orthogonality term. Adam, cosine learning rate. No libtorch header here.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/sparse_synthesis.h"

namespace gprmap::complete {

/// The completion loss: the paper's Chamfer distance with squared L2, or with the distance itself
/// (L1), which lets fewer points hedge between possible surfaces: the shipped weights' (held-out F
/// at 5 cm 0.519 with L2, 0.551 with L1; models/gprnet.md).
enum class ChamferLoss { kSquared, kDistance };
const char* chamferLossName(ChamferLoss loss);             ///< "l2", "l1"
ChamferLoss chamferLossFromName(const std::string& name);  ///< throws ConfigError
/// The loss's weight on the normalized (squared) distances: 100 for L2, 40 for L1, which give the
/// completion term about 20 times the segmentation's at the end of a training, as the paper's L2
/// weight does.
double defaultChamferWeight(ChamferLoss loss);

/// Which losses a patch of detected apexes counts in (GprNetTrainingOptions::detected_loss).
enum class DetectedLoss { kAll, kSegmentation, kCompletion };
const char* detectedLossName(DetectedLoss loss);  ///< "all", "segmentation", "completion"
DetectedLoss detectedLossFromName(const std::string& name);  ///< throws ConfigError

struct GprNetTrainingOptions {
  GprNetVariant variant = GprNetVariant::kFull;
  int scenes = 300;              ///< training examples
  std::uint64_t data_seed = 11;  ///< of the examples (held-out sets use other seeds)
  CompletionExampleOptions examples;
  /// Completion data sets whose sparse clouds a detector made from simulated surveys (`gprmap
  /// dataset completion --from-surveys`, the way the method makes them), mixed into the
  /// geometric scenes above: each patch comes from them with probability `detected_share`.
  std::vector<std::filesystem::path> detected_data;
  double detected_share = 0.3;
  /// The losses the detected patches count in: both; only the segmentation's (their apexes lie
  /// farther apart than the geometric scenes': completing from them teaches the network to grow
  /// whole objects from single apexes); or only the completion's (at such spacings a pipe's and a
  /// cable's apexes look alike, and learning their classes there blurs the two on denser clouds).
  DetectedLoss detected_loss = DetectedLoss::kAll;
  int steps = 3000;
  int batch = 16;  ///< patches per step
  double learning_rate = 1e-3;
  ChamferLoss chamfer_loss = ChamferLoss::kDistance;
  double chamfer_weight = 0.0;  ///< 0: defaultChamferWeight(chamfer_loss)
  double segmentation_weight = 1.0;
  double orthogonality_weight = 0.001;
  std::uint64_t seed = 1;  ///< patches, augmentation and initial weights
  int threads = 1;
  std::filesystem::path output;  ///< weights written here (atomically), also every 500 steps
  /// The final weights' matrices as int8 with a scale per row (nn::WeightStorage::kInt8Rows, a
  /// quarter of the size); else float32. The checkpoints during training are float32.
  bool int8_weights = true;
  void validate() const;  ///< throws ConfigError
};

struct GprNetTrainingReport {
  int steps = 0;
  double first_loss = 0.0,
         last_loss = 0.0;  ///< means over the first and last 50 steps (a quarter of a shorter run)
  /// The three levels' Chamfer term in the real frame: cm^2 for L2, cm for L1.
  double last_chamfer = 0.0, last_segmentation = 0.0;
  std::vector<double> loss_per_100_steps;
  double seconds = 0.0, data_seconds = 0.0;
};

GprNetTrainingReport trainGprNet(const GprNetTrainingOptions& options,
                                 const std::function<void(const std::string&)>& log);

}  // namespace gprmap::complete
