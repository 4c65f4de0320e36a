#pragma once
/// \file
/// GPRNet (the paper's): a PointNet encoder with T-Nets, a segmentation decoder and a
/// multi-resolution completion decoder (src/complete/gprnet_model.h) that turns a sparse cloud of
/// apexes into dense, labelled object surfaces. libtorch stays inside the implementation.
///
/// The network sees heights relative to the ground surface (from the apexes' depths), so that
/// depth, which tells cables from pipes, is part of what it learns from. The network is trained
/// to predict the points of a square core kCore_m on a side from the sparse points of the square
/// kCrop_m around it. Big scenes are cut into output cells kCell_m on a side on a grid aligned to
/// the frame's origin, each predicted by the crop centred on it and keeping only the points it
/// predicts inside itself, so that the cells tile the plane without seams or overlaps;
/// a part of a scene processed with the apexes within kCompletionReach_m around it gives the
/// points the whole scene gives there. A predicted point takes the
/// class the segmentation decoder gave to the nearest input point; points nearest to an input point
/// classed soil (a false detection), and points with no input point within kSupportRadius_m, are
/// dropped.

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gprmap/complete/corroboration.h"
#include "gprmap/complete/dense_cloud.h"

namespace gprmap::complete {

/// Classes the network predicts (schemas/classes.json; checked against it at load).
inline constexpr int kClassCount = 6;

/// Patch geometry [m]: core side, the crop (core plus context) side and the normalization scale.
inline constexpr double kCore_m = 0.64;
inline constexpr double kCrop_m = 1.28;
inline constexpr double kNormalization_m = 0.64;
/// Output cell side [m]: the middle third of a core, where the crop's context reaches 0.53 m
/// beyond the cell on every side. The network's points near the edges of its core are its worst
/// (a pipe 7 cm inside a core's edge came out 10 cm beside its apexes, and two pipes 30 cm apart
/// in four pieces). Chosen on the 40 training scenes of seed 11 (models/gprnet.md: Chamfer
/// distance and F at 5 cm with whole cores as cells 591 / 0.560, halves 564 / 0.608, thirds 492
/// / 0.616, quarters 589 / 0.611), at nine times the network's runs of whole cores.
inline constexpr double kCell_m = kCore_m / 3;

/// A predicted point is kept only with an input point (an apex) within this distance [m]: an
/// object's surface lies near the apexes that saw it (its radius below them, half a line spacing
/// along it), so farther points are the network's guesses about nothing. 0.2 m, chosen on 40
/// training scenes (F at 5 cm 0.469 with 0.3, 0.493 with 0.2, 0.496 with 0.18, 0.499 with 0.15,
/// 0.482 with 0.12; models/gprnet.md): the largest radius within 0.01 of the best F, as a
/// nearer one drops the far sides of big pipes (ground truth to prediction 66 cm2 with 0.2, 96
/// with 0.15, 47 with 0.3) and a farther one keeps the blur around each apex.
inline constexpr double kSupportRadius_m = 0.2;

/// How far from a completed point the apexes that decide it may lie [m]: the network's crop, the
/// apex lines fitted within kCore_m around each cell (apex_lines.h: the gaps between lines side
/// by side) and the corroboration of the apexes that support it (at kCorroborationRadius_m; a
/// larger radius reaches as much farther). A part of a cloud with this much of its context around
/// it completes as the whole does.
inline constexpr double kCompletionReach_m =
    std::max({0.5 * (kCrop_m - kCell_m), kCore_m, kSupportRadius_m + kCorroborationRadius_m});

/// Voxel of the output's thinning [m]: the store's cell and the dense truth's spacing.
inline constexpr double kDenseVoxel_m = 0.02;

/// The full model and the paper's ablations.
enum class GprNetVariant { kFull = 0, kNoTNet = 1, kNoSegmentation = 2, kNoConcat = 3 };
const char* variantName(GprNetVariant v);  ///< "gprnet", "no_tnet", "no_seg", "no_concat"
/// Throws ConfigError for another name.
GprNetVariant variantFromName(const std::string& name);

/// models/gprnet.pt of the source tree, or $GPRMAP_MODELS_DIR/gprnet.pt when set.
std::filesystem::path defaultGprNetWeights();

class GprNet {
 public:
  /// Loads the weights (empty: defaultGprNetWeights()); the variant is read from the file. Throws
  /// IoError or FormatError naming the file. `threads` for libtorch (0: all cores).
  explicit GprNet(const std::filesystem::path& weights = {}, int threads = 1);
  ~GprNet();
  GprNet(GprNet&&) noexcept;
  GprNetVariant variant() const;

  /// Dense points for a sparse cloud (any metric frame, z up), thinned to one point per
  /// kDenseVoxel_m cube (the centroid, the majority class); a point needs an apex within
  /// `support_radius_m` (> 0), and within kUncorroboratedExtent_m where that apex has no other
  /// within `corroboration_radius_m` (corroboration.h; 0: no such rule). Non-finite apexes are
  /// ignored; an empty input gives an empty result.
  DenseCloud complete(const std::vector<SparseApex>& sparse,
                      double support_radius_m = kSupportRadius_m,
                      double corroboration_radius_m = kCorroborationRadius_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gprmap::complete
