#pragma once
/// \file
/// A completion data set (complete/sparse_synthesis.h's layout, for `gprmap eval complete`) whose
/// sparse clouds are made the way the method makes them: every line of a simulated survey run
/// through a detector, depths at the survey's velocity (pooled over its lines), each apex placed
/// with its line's poses, (x, y, z) = R_t (0, 0, -d) + P_t, in the scene frame. The dense truth is
/// the survey's own (objects_dense.ply). An apex within `instance_match_m` of an object's surface
/// is that object's, with its class (the object counts as seen); the others are false detections
/// (soil, instance -1), as in the synthetic sets, so that GPRNet can train on these too.
/// With `truth_apexes` the survey's own reflection points at the labelled apexes
/// (apexes_sparse.ply, what a perfect detector would place) stand in for the detector's: the
/// same scenes with and without the detector's errors.

#include <filesystem>

#include "gprmap/detect/detector.h"

namespace gprmap::pipeline {

struct DetectedCompletionOptions {
  detect::DetectorOptions detector;
  bool truth_apexes = false;  ///< the survey's labelled apexes instead of a detector's
  double instance_match_m = 0.1;
  void validate() const;  ///< throws ConfigError
};

struct DetectedCompletionSummary {
  int scenes = 0, lines = 0, apexes = 0;
  int silent_lines = 0;  ///< lines whose every sample is zero: no apexes (not with truth apexes)
  int matched = 0;       ///< apexes within instance_match_m of an object's surface
};

/// Reads `surveys` (a data set of `gprmap dataset make`, dataset.json, or one survey folder,
/// manifest.json) and writes OUTPUT/scene_NNNN/{scene.json, sparse.ply, dense.ply} and
/// OUTPUT/completion_set.json, staged (core/staged_folder.h): OUTPUT appears whole, replacing an
/// earlier set there. Throws IoError or
/// FormatError naming the file for anything missing or malformed, before writing anything.
DetectedCompletionSummary writeDetectedCompletionDataset(const std::filesystem::path& surveys,
                                                         const std::filesystem::path& output,
                                                         const DetectedCompletionOptions& options);

}  // namespace gprmap::pipeline
