#pragma once
/// \file
/// ParNet inference: the keypoint network (src/detect/parnet_model.h describes it) run on a
/// prepared B-scan, decoded to candidates and thinned by non-maximum suppression. No libtorch
/// header here.

#include <filesystem>
#include <memory>
#include <vector>

#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/detection.h"

namespace gprmap::detect {

struct ParNetOptions {
  /// Objectness below this is dropped: 0.7, chosen with DetectorOptions::unfitted_min_score on
  /// training scenes 0-11 and the seed-111 scenes (models/parnet.md).
  double score_threshold = 0.7;
  double nms_iou = 0.45;
  int threads = 1;  ///< libtorch intra-op threads (0 = all cores)
  void validate() const;
};

/// The weights shipped with gprmap: models/parnet.pt of the source tree, or $GPRMAP_MODELS_DIR.
std::filesystem::path defaultParNetWeights();

class ParNetDetector {
 public:
  /// Loads the weights; IoError / FormatError naming the file when they cannot be used.
  explicit ParNetDetector(const std::filesystem::path& weights, const ParNetOptions& options = {});
  ~ParNetDetector();
  ParNetDetector(ParNetDetector&&) noexcept;
  ParNetDetector& operator=(ParNetDetector&&) noexcept;

  std::vector<Candidate> detect(const PreparedBscan& bscan) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gprmap::detect
