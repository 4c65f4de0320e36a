#pragma once
/// \file
/// What a hyperbola is the reflection of: a small convolutional network (src/detect/
/// apex_classifier_model.h; models/apex_classifier.md) that reads the B-scan around a
/// detection's apex and gives a probability for each object class (pipe, cable, stone, board,
/// void; schemas/classes.json). The physical fit cannot tell a pipe's radius from the soil's
/// velocity at 800 MHz (its radius is degenerate), but the reflection around the apex holds more:
/// how its flanks depart from a point scatterer's at the known velocity (the patch's third
/// channel), its wavelet and what rings after it. The survey module votes the classes per linked
/// object (survey/classify.h). Trained on fast-mode simulations: see the card for what it does on
/// other data. No libtorch header here.

#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/detection.h"

namespace gprmap::detect {

/// The classes the network tells apart: every class but soil, by id (index = id - 1).
inline constexpr int kApexClasses = 5;

/// The window of the network image (bscan_prep.h: 6 rows per period, columns 16 m MHz / f apart)
/// around an apex: kPatchCols columns centred on it, and kPatchRows rows from kPatchRowsAbove
/// above it (the reflection and what rings after it, about 8 periods). Channels: the image's two
/// (amplitude, envelope) and a third, the curve a point scatterer at the apex would draw at the
/// given velocity (a Gaussian ridge of one row around t(x) = sqrt(t0^2 + (2 x / v)^2), t0 the
/// apex's two-way time): a pipe's flanks fall behind it by the radius (t = 2 (sqrt(x^2 + (z +
/// r)^2) - r) / v), a cable's follow it, and a network cannot tell that from the image alone,
/// whose hyperbolas widen with the soil's velocity as well.
inline constexpr int kPatchChannels = 3;
inline constexpr int kPatchRows = 64;
inline constexpr int kPatchCols = 48;
inline constexpr int kPatchRowsAbove = 12;

struct ApexPatch {
  std::vector<float> values;  ///< kPatchChannels x kPatchRows x kPatchCols, zero beyond the image
};

/// The patch of `bscan`'s image around (apex trace, apex time), with the point scatterer's curve
/// at `velocity_m_per_ns`; the apex falls on row kPatchRowsAbove and column kPatchCols / 2
/// (nearest pixel).
ApexPatch apexPatch(const PreparedBscan& bscan, const ImagePoint& apex, double velocity_m_per_ns);

/// Counts of (true class, predicted class), both by index = id - 1.
struct ClassConfusion {
  std::array<std::array<std::size_t, kApexClasses>, kApexClasses> counts{};
  std::size_t total() const;
  double accuracy() const;
  /// Of the pipes and cables: the fraction the classifier puts on the right one of the two.
  double pipeCableAccuracy() const;
};

/// {"classified", "accuracy", "pipe_cable_accuracy", "confusion": {true: {predicted: count}}}.
nlohmann::json toJson(const ClassConfusion& confusion);

/// The most probable class's index (id - 1).
std::size_t mostProbableIndex(const std::vector<float>& probability);

/// The weights shipped with gprmap: models/apex_classifier.pt of the source tree, or
/// $GPRMAP_MODELS_DIR.
std::filesystem::path defaultApexClassifierWeights();

class ApexClassifier {
 public:
  /// Loads the weights; IoError / FormatError naming the file when they cannot be used.
  /// `threads`: libtorch intra-op threads (0 = all cores).
  explicit ApexClassifier(const std::filesystem::path& weights, int threads = 1);
  ~ApexClassifier();
  ApexClassifier(ApexClassifier&&) noexcept;
  ApexClassifier& operator=(ApexClassifier&&) noexcept;

  /// Class probabilities of each patch (index = class id - 1), in one batch.
  std::vector<std::array<float, kApexClasses>> classify(
      const std::vector<ApexPatch>& patches) const;

  /// Sets Detection::class_probability of every detection of `bscan` that has a velocity (the
  /// patch draws its curve) and no probabilities yet.
  void classify(const PreparedBscan& bscan, std::vector<Detection>& detections) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gprmap::detect
