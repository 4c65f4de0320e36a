#pragma once
/// \file
/// Training and test data for completion: a random scene (sim/scene.h), the sparse cloud the
/// method would make of it, and its dense ground truth.
///
/// The sparse cloud is made the way the pipeline makes it, from geometry instead of simulated
/// radar: survey lines both ways over the scene; where a line's vertical plane cuts an object, the
/// hyperbola's apex is the highest point of the cut (for antennas moving along a horizontal line
/// above a convex section, the shortest two-way path is the vertical one to the section's top), and
/// the detector reports it as a depth below the surface under the trace of the apex, placed as
/// R (0, 0, -d) + P. A detector model then degrades it as the classical detector was measured to
/// (models/gprnet.md): missed crossings, lines that run nearly along a pipe seeing no hyperbola,
/// along-line and depth jitter, a per-crossing velocity (depth scale) error, and false detections.
///
/// Frame: the scene frame (x, y horizontal, z up, ground at z = 0 on average), metres.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gprmap/core/random.h"
#include "gprmap/io/point_cloud.h"
#include "gprmap/sim/scene.h"

namespace gprmap::complete {

struct SparseSynthesisOptions {
  double line_spacing_min_m = 0.15, line_spacing_max_m = 0.3;  ///< drawn per scene
  double detection_probability = 0.85;                         ///< of one line-object crossing
  double min_crossing_angle_deg = 20.0;  ///< lines closer to a pipe's axis see no hyperbola
  double along_sigma_m = 0.015;          ///< apex position along the line
  double depth_sigma_m = 0.01;           ///< depth jitter
  double depth_scale_sigma = 0.06;       ///< relative velocity error of one crossing
  double false_detections_per_m2 = 0.15;
  void validate() const;  ///< throws ConfigError
};

/// Sparse apex points of `scene` (class and instance of the object each came from; false
/// detections have class 0 and instance -1; confidence 1).
std::vector<io::LabelledPoint> synthesizeSparseApexes(const sim::Scene& scene,
                                                      const SparseSynthesisOptions& options,
                                                      Rng& rng);

/// One example: its scene, sparse input and dense ground truth (object surfaces 2 cm apart).
struct CompletionExample {
  std::string name;
  sim::Scene scene;
  std::vector<io::LabelledPoint> sparse, dense;
};

/// The example of one seed (random scene of `objects` objects on `extent`, sparse cloud, dense).
struct CompletionExampleOptions {
  int min_objects = 2, max_objects = 8;
  Eigen::Vector3d extent_m = Eigen::Vector3d(4.0, 4.0, 1.5);
  std::string soil;  ///< empty: drawn per scene
  SparseSynthesisOptions sparse;
  void validate() const;
};
CompletionExample makeCompletionExample(std::uint64_t seed,
                                        const CompletionExampleOptions& options);

/// Spacing of the dense ground truth's points [m].
inline constexpr double kDenseSpacing_m = 0.02;

/// A data set folder: DIR/completion_set.json (seed, options, examples) and per example
/// DIR/scene_NNNN/{scene.json, sparse.ply, dense.ply}. Staged (core/staged_folder.h): DIR appears
/// whole, replacing an earlier set there; a failure leaves none.
void writeCompletionDataset(const std::filesystem::path& folder, std::uint64_t seed, int count,
                            const CompletionExampleOptions& options);
/// Reads a data set folder, or a single example folder (scene.json, sparse.ply, dense.ply).
/// Throws IoError/FormatError naming the file.
std::vector<CompletionExample> readCompletionDataset(const std::filesystem::path& folder);
/// Several data sets as one, in order. With more than one, each example's name is prefixed by
/// its data set's folder name ("det_sv902/scene_0000"); throws ConfigError if two examples end up
/// with the same name.
std::vector<CompletionExample> readCompletionDatasets(
    const std::vector<std::filesystem::path>& folders);

}  // namespace gprmap::complete
